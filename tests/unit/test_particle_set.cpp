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

TEST(ParticleSet, SkinTestWithSinglePrecisionPositionsStillCatchesTheLimitingMove) {
  // Positions far from the origin (x ~ 10 m) make the float rounding of the stored
  // positions large (up to 2^-24 x 10 m = 6e-7 m, 6 % of the skin here). One particle
  // moves by m relative to the other, so 2 max_k |d_k - s| = m: every move beyond the
  // skin must trigger a rebuild (a test on the rounded positions without the rounding
  // margin misses some of those just over it), and a move of half the skin never.
  const double skin = 1e-5, radius = 0.05;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> at(0.0, 1e-3), over(1.0, 1.1), under(0.0, 0.5);
  for (int trial = 0; trial < 400; ++trial) {
    ParticleSet ps;
    ps.resize(2);
    ps.x = {10.0 + at(rng), 10.0 + at(rng)};
    ps.y = {0.5 + at(rng), 0.5};
    NeighborList nl(20.0, 0.4, 0.6, radius, skin);
    nl.build(ps);
    ASSERT_FALSE(nl.needs_rebuild(ps));
    const double x1 = ps.x[1];
    const bool beyond = trial % 2 == 0;
    const double m = (beyond ? over(rng) : under(rng)) * skin;
    ps.x[1] = x1 + m;
    EXPECT_EQ(nl.needs_rebuild(ps), beyond) << "relative move " << m / skin << " skin, trial " << trial;
  }
}
