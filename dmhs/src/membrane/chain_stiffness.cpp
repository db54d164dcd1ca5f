#include "membrane/chain_stiffness.hpp"

#include <cmath>
#include <stdexcept>

namespace dmhs::membrane {

BeamSection section_of(const ChainStiffness& k, double spacing) {
  return {2.0 * k.k_bond * spacing, 2.0 * k.k_hinge * spacing};
}

ChainStiffness stiffness_of(const BeamSection& s, double spacing) {
  if (!(spacing > 0)) throw std::invalid_argument("chain spacing must be positive");
  return {s.EA / (2.0 * spacing), s.EI / (2.0 * spacing)};
}

BeamSection plate_section(double E, double d, double nu) {
  if (!(nu > -1.0 && nu < 0.5)) throw std::invalid_argument("Poisson's ratio must lie in (-1, 0.5)");
  const double Ep = E / (1.0 - nu * nu);
  return {Ep * d, Ep * d * d * d / 12.0};
}

PlateEquivalent plate_of(const ChainStiffness& k, double spacing) {
  if (!(k.k_bond > 0) || !(k.k_hinge >= 0)) throw std::invalid_argument("chain stiffness must be positive");
  const double d = std::sqrt(12.0 * k.k_hinge / k.k_bond);
  return {d, d > 0 ? 2.0 * k.k_bond * spacing / d : 0.0};
}

}  // namespace dmhs::membrane
