// The walls' viscous force on the fluid (analysis/wall_viscous_force.hpp), from which
// the comparator builds the traction route of the wall shear stress. For the exact
// steady Poiseuille profile the quadratic ghost velocities continue the parabola into
// the walls, so every fluid particle's support is that of the full parabola and the
// normalised Morris Laplacian is exact for it (sph/moment_tensor.hpp): the fluid-fluid
// pairs cancel in the sum, and the walls' viscous force on the fluid of each half
// balances that half's body force, i.e. the traction per wall length is rho g Z, the
// exact wall shear stress, to round-off. It is also the wall particles' own traction
// (analysis/wall_traction.hpp) with the opposite sign, pair for pair.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/wall_traction.hpp"
#include "analysis/wall_viscous_force.hpp"
#include "integrator/simulation.hpp"
#include "scene/scene_reader.hpp"

using namespace dmhs;

TEST(WallViscousForce, GivesTheExactWallShearStressOfThePoiseuilleProfile) {
  const ResolvedScene rs = resolve(read_scene_file(std::string(DMHS_SCENES) + "/poiseuille.toml", {}));
  const double Z = rs.scene.channel.half_width, U = rs.derived.g0 * Z * Z / (2.0 * rs.derived.nu);
  const Simulation sim(rs, [&](double y) { return U * (1.0 - y * y / (Z * Z)); });
  const ParticleSet& ps = sim.particles();
  const std::vector<double> f = wall_viscous_force(rs, ps, sim.neighbors());
  ASSERT_EQ(f.size(), 2 * ps.size());
  double lower = 0, upper = 0, fy = 0;
  int touched = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::fluid) {
      EXPECT_EQ(f[2 * i], 0.0);
      continue;
    }
    (ps.y[i] < 0 ? lower : upper) += f[2 * i];
    fy += f[2 * i + 1];
    if (f[2 * i] != 0.0) ++touched;
    // only fluid within a support of a wall feels it
    if (Z - std::abs(ps.y[i]) > rs.derived.support) {
      EXPECT_EQ(f[2 * i], 0.0);
    }
  }
  EXPECT_GT(touched, 0);
  const double L = rs.scene.channel.length, tau_exact = rs.scene.fluid.density * rs.derived.g0 * Z;
  // the wall's traction is minus the force on the fluid; forward flow: positive
  EXPECT_NEAR(-lower / L, tau_exact, 1e-9 * tau_exact);
  EXPECT_NEAR(-upper / L, tau_exact, 1e-9 * tau_exact);
  EXPECT_NEAR(fy / L, 0.0, 1e-9 * tau_exact);
  const WallTraction wt = wall_traction(rs, ps, sim.neighbors());
  EXPECT_NEAR(wt.lower, -lower / L, 1e-12 * tau_exact);
  EXPECT_NEAR(wt.upper, -upper / L, 1e-12 * tau_exact);
}
