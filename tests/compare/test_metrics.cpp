// Error norms on synthetic fields with known errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "compare/metrics.hpp"

using namespace dmhs::compare;

namespace {
struct Grid {
  std::vector<double> x, y, w, b;
  std::vector<char> mask;
};
Grid grid() {
  Grid g;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) {
      g.x.push_back(i);
      g.y.push_back(j);
      g.w.push_back(1.0 + 0.1 * i);  // unequal areas
      g.b.push_back(1.0 + 0.01 * i * j);
      g.mask.push_back(1);
    }
  return g;
}
}  // namespace

TEST(Metrics, UniformRelativeErrorGivesThatRelativeL2) {
  const Grid g = grid();
  std::vector<double> a = g.b;
  for (double& v : a) v *= 1.03;
  const auto e = error_norms(a, g.b, g.w, g.mask, g.x, g.y);
  EXPECT_NEAR(e.rel_l2, 0.03, 1e-14);
  EXPECT_NEAR(e.rel_max, 0.03, 1e-14);  // the largest |b| carries the largest error
  EXPECT_EQ(e.points, 100u);
}

TEST(Metrics, OnePerturbedPointGivesItsMaxLocationAndAreaWeightedL2) {
  const Grid g = grid();
  std::vector<double> a = g.b;
  const std::size_t k = 7 * 10 + 3;  // x = 7, y = 3
  a[k] += 0.5;
  const auto e = error_norms(a, g.b, g.w, g.mask, g.x, g.y);
  EXPECT_DOUBLE_EQ(e.max_abs, 0.5);
  EXPECT_EQ(e.x_of_max, 7);
  EXPECT_EQ(e.y_of_max, 3);
  double den = 0;
  for (std::size_t i = 0; i < g.b.size(); ++i) den += g.w[i] * g.b[i] * g.b[i];
  EXPECT_NEAR(e.rel_l2, std::sqrt(g.w[k] * 0.25 / den), 1e-14);
}

TEST(Metrics, UncoveredPointsAreSkippedAndCountedMaskedPointsIgnored) {
  Grid g = grid();
  std::vector<double> a = g.b;
  a[5] = std::numeric_limits<double>::quiet_NaN();
  a[6] = 100;  // outside the mask: must not count
  g.mask[6] = 0;
  const auto e = error_norms(a, g.b, g.w, g.mask, g.x, g.y);
  EXPECT_EQ(e.points, 98u);
  EXPECT_EQ(e.skipped, 1u);
  EXPECT_EQ(e.max_abs, 0.0);
}
