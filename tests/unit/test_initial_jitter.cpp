// initial.position_jitter: a seeded imperfection of the start positions that
// breaks the valve set-up's mirror symmetry y -> -y, reproducibly, and leaves a
// valid set-up (no fluid inside a solid after the relaxation).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "geometry/domain_shape.hpp"
#include "particles/initial_particles.hpp"
#include "particles/valve_particles.hpp"
#include "scene/resolved_scene.hpp"
#include "scene/scene_reader.hpp"

using namespace dmhs;

namespace {

ResolvedScene scene(double jitter, int seed) {
  return resolve(read_scene_file(std::string(DMHS_SCENES) + "/valve_hard.toml",
                                 {"resolution.particles_across=25", "valve.leaflet_thickness=0.002",
                                  "initial.position_jitter=" + std::to_string(jitter),
                                  "run.seed=" + std::to_string(seed), "numerics.relaxation_steps=100",
                                  "numerics.density_relaxation_steps=50"}));
}

ParticleSet start(const ResolvedScene& rs) {
  const DomainShape shape(rs);
  return make_initial_particles(rs, shape, [](double) { return 0.0; });
}

// The largest distance from a fluid particle's mirror image (x, -y) to the nearest fluid particle [m].
double mirror_mismatch(const ParticleSet& ps) {
  std::vector<std::size_t> fluid;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid) fluid.push_back(i);
  double worst = 0;
  for (std::size_t i : fluid) {
    double best = 1e300;
    for (std::size_t j : fluid) best = std::min(best, std::hypot(ps.x[j] - ps.x[i], ps.y[j] + ps.y[i]));
    worst = std::max(worst, best);
  }
  return worst;
}

}  // namespace

TEST(InitialJitter, IsSeededAndKeepsClearOfTheSolids) {
  const ResolvedScene rs = scene(0.25, 1);
  const DomainShape shape(rs);
  const double dx = rs.derived.dx;
  const ParticleSet lattice = make_valve_particles(*shape.valve(), dx, rs.derived.wall_layers, rs.derived.support, 1056.0);
  ParticleSet a = lattice, a2 = lattice, b = lattice;
  jitter_fluid_positions(a, shape, 0.25 * dx, 1, dx);
  jitter_fluid_positions(a2, shape, 0.25 * dx, 1, dx);
  jitter_fluid_positions(b, shape, 0.25 * dx, 2, dx);
  double same = 0, other = 0, moved = 0;
  int kept = 0, fluid = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    same = std::max(same, std::abs(a.x[i] - a2.x[i]) + std::abs(a.y[i] - a2.y[i]));
    other = std::max(other, std::abs(a.x[i] - b.x[i]) + std::abs(a.y[i] - b.y[i]));
    if (lattice.phase[i] != Phase::fluid) {
      EXPECT_EQ(a.x[i], lattice.x[i]);  // walls and leaflets stay
      continue;
    }
    ++fluid;
    const double dxi = std::abs(shape.wrap_x(a.x[i] - lattice.x[i] + 0.5 * rs.derived.length) - 0.5 * rs.derived.length),
                 dyi = std::abs(a.y[i] - lattice.y[i]);
    EXPECT_LE(std::max(dxi, dyi), 0.25 * dx * (1 + 1e-12));
    moved = std::max(moved, std::max(dxi, dyi));
    kept += dxi == 0 && dyi == 0;
    const auto q0 = shape.valve()->query(lattice.x[i], lattice.y[i]), q = shape.valve()->query(a.x[i], a.y[i]);
    EXPECT_GE(q.distance, std::min(q0.distance, 0.5 * dx) * (1 - 1e-12));
  }
  EXPECT_EQ(same, 0.0);
  EXPECT_GT(other, 0.1 * dx);
  EXPECT_GT(moved, 0.2 * dx);
  EXPECT_LT(kept, fluid / 5);  // most particles move (the refused moves are next to a solid)
}

TEST(InitialJitter, BreaksTheMirrorSymmetryOfTheRelaxedSetUp) {
  const ParticleSet plain = start(scene(0.0, 1)), jittered = start(scene(0.1, 1));
  const double dx = 0.025 / 25;
  // Without jitter the relaxed set-up is mirror symmetric to round-off; with it it is not.
  EXPECT_LT(mirror_mismatch(plain), 1e-9 * dx);
  EXPECT_GT(mirror_mismatch(jittered), 0.01 * dx);
}
