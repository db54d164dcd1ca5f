// The particle set's storage: the wall table stays with its wall particles through
// re-sorting, fluid particles carry no wall fields, and the skin test of the
// neighbour list (single-precision positions) still catches the smallest move that
// invalidates the list.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"

using namespace dmhs;

namespace {
/// n particles in [0, 1) x [0, 1), every third a wall with fields made from its id.
ParticleSet mixed_set(std::size_t n) {
  ParticleSet ps;
  ps.resize(n);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    ps.x[i] = u(rng);
    ps.y[i] = u(rng);
    ps.id[i] = static_cast<std::int32_t>(i);
    ps.vx[i] = 10.0 * static_cast<double>(i);
    if (i % 3 == 0) {
      ps.phase[i] = Phase::wall;
      const double a = static_cast<double>(i);
      ps.set_wall_fields(i, std::cos(0.1 * a), std::sin(0.1 * a), 1e-4 * a, i % 2 ? 5.0 : 0.0);
    }
  }
  return ps;
}
}  // namespace

TEST(ParticleSet, WallFieldsFollowTheirParticlesThroughAPermutation) {
  const std::size_t n = 300;
  ParticleSet ps = mixed_set(n);
  EXPECT_EQ(ps.wall.size(), n / 3);
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), std::mt19937(11));
  ps.permute(order);
  EXPECT_EQ(ps.wall.size(), n / 3);  // the table is not copied or grown by sorting
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(ps.id[k]);
    const double a = static_cast<double>(i);
    EXPECT_EQ(ps.vx[k], 10.0 * a);
    if (i % 3 == 0) {
      ASSERT_EQ(ps.phase[k], Phase::wall);
      EXPECT_EQ(ps.wall_nx(k), std::cos(0.1 * a));
      EXPECT_EQ(ps.wall_ny(k), std::sin(0.1 * a));
      EXPECT_EQ(ps.wall_depth(k), 1e-4 * a);
      EXPECT_EQ(ps.face(k), i % 2 ? 5.0 : 0.0);
    } else {
      EXPECT_EQ(ps.phase[k], Phase::fluid);
      EXPECT_EQ(ps.wall_slot[k], -1);
      EXPECT_EQ(ps.face(k), 0.0);
    }
  }
  // Setting the fields again overwrites the particle's entry instead of adding one.
  const std::size_t w = static_cast<std::size_t>(std::find(ps.phase.begin(), ps.phase.end(), Phase::wall) - ps.phase.begin());
  ps.set_wall_fields(w, 0.0, 1.0, 2e-4, 9.0);
  EXPECT_EQ(ps.wall.size(), n / 3);
  EXPECT_EQ(ps.face(w), 9.0);
}

// The skin test keeps no position per fluid particle: it bounds the fluid's
// displacements by the drifts it is told (neighbors/neighbor_list.cpp). Many small
// drifts with random velocities, far from the origin (x ~ 10 m, where rounding is
// largest): whenever the test keeps the list, no pair's distance has changed by the
// skin or more; and it keeps the list while the bound allows -- here, a flow whose
// velocities lie within h of the centre told keeps it for skin / (2 h) of time.
TEST(ParticleSet, SkinTestFromTheDriftsKeepsTheListOnlyWhilePairsMovedLessThanTheSkin) {
  const double skin = 1e-5, radius = 0.05, dt = 1e-3;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> at(0.0, 1e-3), unit(-1.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    ParticleSet ps;
    ps.resize(8);
    for (std::size_t k = 0; k < ps.size(); ++k) {
      ps.x[k] = 10.0 + at(rng);
      ps.y[k] = 0.5 + at(rng);
    }
    NeighborList nl(20.0, 0.4, 0.6, radius, skin);
    nl.build(ps);
    const std::vector<double> x0 = ps.x, y0 = ps.y;
    const double cx = 1e-3 * unit(rng), spread = 2e-4 * (1.5 + unit(rng));  // bulk velocity and spread [m/s]
    double h_max = 0;
    int kept_steps = 0;
    for (int step = 0; step < 400; ++step) {
      double r = 0;  // the velocities' largest distance from the centre (cx, 0)
      for (std::size_t k = 0; k < ps.size(); ++k) {
        const double tx = cx + spread * unit(rng), ty = spread * unit(rng);
        ps.x[k] += dt * tx;
        ps.y[k] += dt * ty;
        r = std::max(r, std::hypot(tx - cx, ty));
      }
      nl.add_fluid_drift(dt, cx, 0.0, r);
      h_max = std::max(h_max, r);
      double worst = 0;  // largest change of a pair distance so far
      for (std::size_t i = 0; i < ps.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
          worst = std::max(worst, std::abs(std::hypot(ps.x[i] - ps.x[j], ps.y[i] - ps.y[j]) -
                                            std::hypot(x0[i] - x0[j], y0[i] - y0[j])));
      if (nl.needs_rebuild(ps)) break;
      ASSERT_LT(worst, skin) << "trial " << trial << ", step " << step << ": list kept after a pair moved the skin";
      ++kept_steps;
    }
    // Kept at least as long as the largest box allows: 2 R = 2 (steps dt h) <= skin.
    EXPECT_GE(kept_steps + 1, static_cast<int>(std::floor(skin / (2.0 * dt * h_max))) - 1) << "trial " << trial;
    EXPECT_LT(kept_steps, 400) << "trial " << trial << ": the drifts should have forced a rebuild";
  }
}
