#include "similarity/dimensionless_groups.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace dmhs::similarity {

namespace {

void require_positive(double v, const char* what) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(std::string(what) + " must be a positive finite number, got " + std::to_string(v));
}

}  // namespace

Groups groups_of(const GroupInputs& in) {
  require_positive(in.density, "density rho [kg/m^3]");
  require_positive(in.viscosity, "viscosity mu [Pa s]");
  require_positive(in.velocity, "velocity U [m/s]");
  require_positive(in.half_width, "half-width Z [m]");
  if (in.frequency < 0 || !std::isfinite(in.frequency))
    throw std::invalid_argument("frequency f [Hz] must be >= 0, got " + std::to_string(in.frequency));
  if (in.leaflet_length) require_positive(*in.leaflet_length, "leaflet length L [m]");
  if (in.thickness) require_positive(*in.thickness, "thickness d [m]");
  if (in.flexural_rigidity) require_positive(*in.flexural_rigidity, "flexural rigidity F [N m^2]");

  Groups g;
  const double rho = in.density, mu = in.viscosity, Z = in.half_width, f = in.frequency;
  g.reynolds = rho * in.velocity * Z / mu;  // (3)
  if (f > 0) g.womersley = Z * std::sqrt(2.0 * std::numbers::pi * f * rho / mu);
  if (in.leaflet_length) g.aspect = Z / *in.leaflet_length;  // (5)
  if (f > 0 && in.leaflet_length && in.thickness && in.flexural_rigidity) {
    const double L = *in.leaflet_length, d = *in.thickness;
    g.frequency_number = rho * f * f * std::pow(d, 5) / (*in.flexural_rigidity / L);  // (4)
    g.similarity = g.reynolds * *g.frequency_number;                                  // (6)
  }
  return g;
}

}  // namespace dmhs::similarity
