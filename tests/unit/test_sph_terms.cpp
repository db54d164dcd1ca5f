// Unit checks of individual SPH terms against what their equations promise:
// the quadratic no-slip wall extension is exact for a parabolic profile, the mean
// pressure gauge removes only the uniform level, and the transport-velocity
// background force vanishes on a uniform lattice and repels a displaced particle
// (and gives the same forces fused into the momentum sweep); summation density keeps
// full neighbour rows and sums the whole lattice neighbourhood.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "integrator/simulation.hpp"
#include "physics/physics_term.hpp"
#include "scene/scene_error.hpp"
#include "scene/scene_reader.hpp"
#include "sph/with_kernel.hpp"

using namespace dmhs;

namespace {
ResolvedScene scene(const std::vector<std::string>& sets = {}) {
  return resolve(read_scene_file(std::string(DMHS_SCENES) + "/poiseuille.toml", sets));
}
}  // namespace

TEST(GeneralizedWall, QuadraticExtensionIsExactForTheSteadyPoiseuilleProfile) {
  // u(y) = U (1 - y^2/Z^2) with U = g Z^2 / (2 nu) has u_nn = -g/nu at both walls, the
  // curvature the extension assumes; the ghost velocity of every wall particle must
  // then be the parabola continued into the wall, u(y_w) (negative there).
  const ResolvedScene rs = scene();
  const double Z = rs.scene.channel.half_width, U = rs.derived.g0 * Z * Z / (2.0 * rs.derived.nu);
  auto u = [&](double y) { return U * (1.0 - y * y / (Z * Z)); };
  // The forces are evaluated at t = 0 with g = g0 (constant forcing).
  const Simulation sim(rs, u);
  const ParticleSet& ps = sim.particles();
  int walls = 0;
  for (std::size_t w = 0; w < ps.size(); ++w) {
    // Wall particles with no fluid inside their support interact with nothing.
    if (ps.phase[w] != Phase::wall || ps.wall_depth(w) + 0.5 * rs.derived.dx >= rs.derived.support) continue;
    ++walls;
    EXPECT_NEAR(ps.ux[w], u(ps.y[w]), 1e-9 * U) << "wall particle at y = " << ps.y[w];
    EXPECT_NEAR(ps.uy[w], 0.0, 1e-12 * U);
  }
  EXPECT_GT(walls, 0);
}

TEST(GeneralizedWall, AdamiExtrapolationIsOnlyFirstOrderNearTheWall) {
  // The contrast that motivates the quadratic extension: the Shepard ghost velocity is
  // minus the mean velocity of the fluid around the wall particle, which for the
  // deeper wall layers is far from the continued profile.
  const ResolvedScene rs = scene({"numerics.wall_velocity=\"adami\""});
  const double Z = rs.scene.channel.half_width, U = rs.derived.g0 * Z * Z / (2.0 * rs.derived.nu);
  auto u = [&](double y) { return U * (1.0 - y * y / (Z * Z)); };
  const Simulation sim(rs, u);
  const ParticleSet& ps = sim.particles();
  double worst = 0;
  for (std::size_t w = 0; w < ps.size(); ++w)
    if (ps.phase[w] == Phase::wall) worst = std::max(worst, std::abs(ps.ux[w] - u(ps.y[w])));
  // The second wall layer (depth 1.5 dx) sees only the first fluid row (0.5 dx):
  // ghost -u(0.5 dx) instead of u(-1.5 dx) ~ -3 u(0.5 dx), an error of ~2 u(0.5 dx).
  const double first_row = u(-Z + 0.5 * rs.derived.dx);
  EXPECT_GT(worst, 1.0 * first_row);
}

TEST(TaitEos, MeanGaugeRemovesOnlyTheUniformLevel) {
  const ResolvedScene rs = scene();
  Simulation sim(rs, [](double) { return 0.0; });
  ParticleSet ps = sim.particles();
  const double rho0 = rs.scene.fluid.density;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid) ps.rho[i] = rho0 * (1.001 + 0.002 * std::sin(ps.y[i] * 1e3));
  const StepContext ctx{0, rs.derived.dt, 0, 0, sim.neighbors()};
  auto eos = builtin_terms().create("tait_eos", rs);
  eos->apply(ps, ctx);
  ParticleSet abs = ps;
  builtin_terms().create("tait_eos", scene({"numerics.pressure_gauge=\"absolute\""}))->apply(abs, ctx);
  double sum = 0, n = 0, offset = 0;
  bool first = true;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::fluid) continue;
    sum += ps.p[i];
    n += 1;
    if (first) offset = abs.p[i] - ps.p[i], first = false;
    EXPECT_NEAR(abs.p[i] - ps.p[i], offset, 1e-9 * std::abs(offset));  // same shift everywhere
  }
  EXPECT_GT(offset, 0.0);  // the compressed fluid had a positive absolute level
  EXPECT_NEAR(sum / n, 0.0, 1e-9 * offset);
}

TEST(VolumeHold, RestoresTheFluidVolumeAndKeepsTheDensityRatios) {
  // A fluid whose continuity density has drifted 0.7 % low with a spatial ripple: the
  // hold must bring sum m/rho back to M/rho0 (to round-off) with one factor for all.
  const ResolvedScene rs = scene({"numerics.pressure_gauge=\"absolute\""});
  ASSERT_TRUE(rs.derived.hold_volume) << "continuity with the absolute gauge holds the volume by default";
  Simulation sim(rs, [](double) { return 0.0; });
  ParticleSet ps = sim.particles();
  const double rho0 = rs.scene.fluid.density;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid) ps.rho[i] = rho0 * (0.993 + 0.002 * std::sin(ps.y[i] * 1e4 + ps.x[i] * 3e3));
  const ParticleSet before = ps;
  const StepContext ctx{0, rs.derived.dt, 0, 0, sim.neighbors()};
  builtin_terms().create("volume_hold", rs)->apply(ps, ctx);
  double volume = 0, mass = 0, ratio = 0;
  bool first = true;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::fluid) {
      EXPECT_EQ(ps.rho[i], before.rho[i]) << "wall densities are not the fluid's";
      continue;
    }
    volume += ps.m[i] / ps.rho[i];
    mass += ps.m[i];
    if (first) ratio = ps.rho[i] / before.rho[i], first = false;
    EXPECT_NEAR(ps.rho[i] / before.rho[i], ratio, 1e-14);  // one factor for every particle
  }
  EXPECT_NEAR(ratio, 1.0 / 0.993, 2e-3);  // the drift undone (the ripple averages to ~0)
  EXPECT_NEAR(volume, mass / rho0, 1e-13 * volume);
}

TEST(VolumeHold, IsOffWithTheMeanGaugeAndRefusedWithSummationDensity) {
  EXPECT_FALSE(scene().derived.hold_volume);
  EXPECT_TRUE(scene({"numerics.hold_volume=true"}).derived.hold_volume);
  EXPECT_FALSE(scene({"numerics.pressure_gauge=\"absolute\"", "numerics.hold_volume=false"}).derived.hold_volume);
  try {
    scene({"numerics.density=\"summation\"", "numerics.hold_volume=true"});
    FAIL() << "hold_volume with summation density must be refused";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("numerics.hold_volume"), std::string::npos) << e.what();
  }
}

TEST(TransportVelocity, BackgroundForceVanishesOnTheLatticeAndRepelsADisplacedParticle) {
  const ResolvedScene rs = scene({"numerics.transport_velocity=1"});
  Simulation sim(rs, [](double) { return 0.0; });
  ParticleSet& ps = sim.particles();
  const double pb = rs.derived.transport_pressure, dx = rs.derived.dx, rho0 = rs.scene.fluid.density;
  // Scale of b for a particle displaced by a whole spacing: p_b / (rho0 dx).
  const double scale = pb / (rho0 * dx);
  double worst = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid) worst = std::max(worst, std::hypot(ps.bx[i], ps.by[i]));
  EXPECT_LT(worst, 1e-10 * scale);  // uniform lattice, walls included

  // Move one particle in the middle of the channel 0.2 dx towards +x and re-evaluate.
  std::size_t k = ps.size();
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid && std::abs(ps.y[i]) < dx) k = i;
  ASSERT_LT(k, ps.size());
  ps.x[k] += 0.2 * dx;
  const double ymax = rs.scene.channel.half_width + (rs.derived.wall_layers + 1) * dx;
  NeighborList nl(rs.derived.length, -ymax, ymax, rs.derived.support, rs.derived.skin);
  nl.build(ps);
  const StepContext ctx{0, rs.derived.dt, 0, 0, nl};
  builtin_terms().create("transport_velocity", rs)->apply(ps, ctx);
  EXPECT_LT(ps.bx[k], -1e-3 * scale);                // pushed back towards its lattice site
  EXPECT_NEAR(ps.by[k], 0.0, 1e-9 * std::abs(ps.bx[k]));  // by symmetry
}

TEST(TransportVelocity, FusedIntoTheMomentumSweepGivesTheSameForcesBitForBit) {
  // sph_fluid_transport = sph_fluid + transport_velocity in one neighbour sweep: on a
  // disordered arrangement (every fluid particle displaced) the accelerations a and b
  // must equal those of the two separate terms exactly.
  const ResolvedScene rs = scene({"numerics.transport_velocity=1"});
  Simulation sim(rs, [](double y) { return 1e-3 * (1 - y * y / 1e-6); });
  ParticleSet ps = sim.particles();
  const double dx = rs.derived.dx;
  std::uint64_t s = 99;
  auto uniform = [&]() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) * 0x1.0p-53 - 0.5;
  };
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid) {
      ps.x[i] += 0.2 * dx * uniform();
      ps.y[i] += 0.2 * dx * uniform();
      ps.p[i] = 10.0 * uniform();
    }
  const double ymax = rs.scene.channel.half_width + (rs.derived.wall_layers + 1) * dx;
  NeighborList nl(rs.derived.length, -ymax, ymax, rs.derived.support, rs.derived.skin);
  nl.build(ps);
  const StepContext ctx{0, rs.derived.dt, 0, 0, nl};
  auto zero = [](ParticleSet& q) {
    std::fill(q.ax.begin(), q.ax.end(), 0.0);
    std::fill(q.ay.begin(), q.ay.end(), 0.0);
    std::fill(q.bx.begin(), q.bx.end(), 0.0);
    std::fill(q.by.begin(), q.by.end(), 0.0);
  };
  ParticleSet separate = ps, fused = ps;
  zero(separate);
  zero(fused);
  const TermRegistry terms = builtin_terms();
  terms.create("sph_fluid", rs)->apply(separate, ctx);
  terms.create("transport_velocity", rs)->apply(separate, ctx);
  terms.create("sph_fluid_transport", rs)->apply(fused, ctx);
  double largest_b = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    EXPECT_EQ(fused.ax[i], separate.ax[i]);
    EXPECT_EQ(fused.ay[i], separate.ay[i]);
    EXPECT_EQ(fused.bx[i], separate.bx[i]);
    EXPECT_EQ(fused.by[i], separate.by[i]);
    largest_b = std::max(largest_b, std::abs(separate.bx[i]));
  }
  EXPECT_GT(largest_b, 0.0);  // the comparison is not between zeros
  EXPECT_EQ(terms_for(rs)[3], "sph_fluid_transport");
}

// Rows of the simulation's neighbour list: half (each fluid pair once) unless a term
// sums a fluid particle's whole neighbourhood from its own side. Summation density is
// such a term: on the initial square lattice, away from the walls, it must give
// exactly rho_i = m sum_k W(|k| dx) over the lattice offsets k inside the support,
// the particle itself included -- which only a full row can.
TEST(NeighborRows, SummationDensityKeepsFullRowsAndSumsTheWholeNeighbourhood) {
  const Simulation continuity(scene(), [](double) { return 0.0; });
  EXPECT_FALSE(continuity.neighbors().full_rows());
  const ResolvedScene rs = scene({"numerics.density=\"summation\""});
  const Simulation sim(rs, [](double) { return 0.0; });
  ASSERT_TRUE(sim.neighbors().full_rows());
  const double dx = rs.derived.dx, rc = rs.derived.support, Z = rs.scene.channel.half_width;
  const double lattice_sum = with_kernel(rs.scene.numerics.kernel, rc, [&](auto k) {
    double s = 0;
    const int n = static_cast<int>(std::ceil(rc / dx));
    for (int a = -n; a <= n; ++a)
      for (int b = -n; b <= n; ++b) {
        const double r = std::hypot(a, b) * dx;
        if (r < rc) s += k.W(r);
      }
    return s;
  });
  const ParticleSet& ps = sim.particles();
  int interior = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::fluid || std::abs(ps.y[i]) > Z - 1.5 * rc) continue;
    ++interior;
    ASSERT_NEAR(ps.rho[i], ps.m[i] * lattice_sum, 1e-12 * ps.rho[i]) << "particle at y = " << ps.y[i];
  }
  EXPECT_GT(interior, 10);
}
