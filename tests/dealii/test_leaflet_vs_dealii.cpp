// The leaflet's mass-spring chain against the deal.II continuum reference
// (reference_cases/dealii_leaflet: a clamped plane-strain elastic strip under uniform
// pressure, Q2, refined until the tip deflection converges). The chain has the
// stiffness the material maps to (k_b = E' d / (2 l), k_a = E' d^3 / (24 l), E' =
// E / (1 - nu^2)) and carries the pressure as bead loads q times each bead's share
// of the length; its tip deflection must be the continuum's within 2 % at a small
// load (the requirement; beam theory leaves out shear and the clamp's
// flexibility, (d/L)^2 effects of a few tenths of a per cent here).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>

#include "exact/beam_theory.hpp"
#include "membrane/chain_stiffness.hpp"
#include "membrane/mass_spring_chain.hpp"

using namespace dmhs;
using namespace dmhs::membrane;
namespace fs = std::filesystem;

TEST(LeafletVsDealII, ChainTipDeflectionUnderUniformPressureMatchesTheContinuum) {
  const double L = 0.016, d = 1e-3, E = 1e6, nu = 0.3, q = 1.0;  // q L^4 / (8 EI) = 0.56 % of L
  const fs::path json = fs::temp_directory_path() / ("dmhs_dealii_" + std::to_string(::getpid()) + ".json");
  const std::string cmd = std::string("'") + DMHS_DEALII_LEAFLET + "' --length 0.016 --thickness 1e-3 --modulus 1e6 "
                          "--poisson 0.3 --pressure 1 --levels 5 --json '" + json.string() + "' > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  nlohmann::json fe;
  std::ifstream(json) >> fe;
  fs::remove(json);
  // The continuum reference is converged: the last refinement changed it by < 0.05 %.
  const auto& levels = fe.at("levels");
  const double finest = levels.back().at("tip_deflection_m"), previous = levels[levels.size() - 2].at("tip_deflection_m");
  EXPECT_LT(std::abs(finest - previous), 5e-4 * finest);
  const double reference = fe.at("tip_deflection_extrapolated_m");

  ClampedChainSpec s;
  s.free_beads = 40;
  s.spacing = L / (s.free_beads + 0.5);
  s.mass_per_length = 1056.0 * d;
  s.k = stiffness_of(plate_section(E, d, nu), s.spacing);
  MassSpringChain c = clamped_chain(s);
  const double y0 = c.y.back();
  // Bead loads: q times the bead's share of the length (one spacing, half at the
  // tip), downward like the continuum's traction on its upper face.
  const ExternalForces pressure = [&](MassSpringChain& ch) {
    for (std::size_t j = 2; j < ch.size(); ++j) ch.fy[j] -= q * s.spacing * (j + 1 == ch.size() ? 0.5 : 1.0);
  };
  ASSERT_TRUE(solve_static(c, pressure, 1e-7 * q * s.spacing).converged);
  const double chain = y0 - c.y.back();
  EXPECT_NEAR(chain / reference, 1.0, 0.02);
  const double eb = exact::cantilever_uniform_load_deflection(q, L, plate_section(E, d, nu).EI);
  std::printf("tip deflection: chain %.6e m, deal.II %.6e m (extrapolated; finest %.6e), Euler-Bernoulli %.6e m; "
              "chain / deal.II - 1 = %.3g\n", chain, reference, finest, eb, chain / reference - 1.0);
}
