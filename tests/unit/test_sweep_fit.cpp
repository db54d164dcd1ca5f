// Speed-against-accuracy fits (stability/sweep_fit.hpp) on exact power laws: the
// fitted order and cost exponent are the ones the data were made with, the target
// resolution inverts e = C h^p exactly, and the Pareto front keeps exactly the
// points no other point beats in both wall time and error.
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/format.h>

#include "stability/sweep_fit.hpp"

namespace st = dmhs::stability;

namespace {

st::MapPoint point(const std::string& map, double h, double error, double wall) {
  st::MapPoint p;
  p.map = map;
  p.name = fmt::format("{}-{:g}", map, h);
  p.h = h;
  p.error = error;
  p.wall_s = wall;
  p.cost = 10 * wall;
  p.outcome = "accurate";
  return p;
}

st::MapSpec spec(std::string name, std::string solver) {
  st::MapSpec s;
  s.family = std::string(1, 'f');
  s.name = std::move(name);
  s.solver = std::move(solver);
  return s;
}

st::MapManifest two_methods() {
  st::MapManifest m;
  m.maps.push_back(spec("particles", "dmhs"));
  m.maps.push_back(spec("mesh", "openfoam"));
  return m;
}

}  // namespace

TEST(SweepFit, PowerLawFitRecoversExponentAndCoefficient) {
  std::vector<double> x, y;
  for (double h : {1e-3, 5e-4, 2.5e-4, 1.25e-4}) {
    x.push_back(h);
    y.push_back(3.0 * std::pow(h, 1.7));
  }
  const auto f = st::fit_power_law(x, y);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->exponent, 1.7, 1e-12);
  EXPECT_NEAR(f->coefficient / 3.0, 1.0, 1e-10);
  EXPECT_NEAR(f->r2, 1.0, 1e-12);
  EXPECT_EQ(f->points, 4);
  // One distinct abscissa, or non-positive values only: no fit.
  EXPECT_FALSE(st::fit_power_law({1e-3, 1e-3}, {1.0, 2.0}));
  EXPECT_FALSE(st::fit_power_law({1e-3, 0.0}, {1.0, 2.0}));
}

TEST(SweepFit, TargetResolutionInvertsTheFitAndRanksByExpectedWallTime) {
  // particles: e = 2 h^2, W = 1e-6 h^-3;  mesh: e = 0.5 h^1, W = 1e-3 h^-2; cost = 10 W
  // (a constant throughput, so the cost route gives the same expected wall time).
  std::vector<st::MapPoint> pts;
  for (double h : {4e-3, 2e-3, 1e-3}) {
    pts.push_back(point("particles", h, 2 * h * h, 1e-6 / (h * h * h)));
    pts.push_back(point("mesh", h, 0.5 * h, 1e-3 / (h * h)));
  }
  const auto m = two_methods();
  const auto fits = st::fit_methods(pts, m);
  ASSERT_EQ(fits.size(), 2u);
  EXPECT_NEAR(fits[0].error.exponent, 2.0, 1e-10);
  EXPECT_NEAR(fits[1].error.exponent, 1.0, 1e-10);
  EXPECT_NEAR(fits[0].wall.exponent, -3.0, 1e-10);
  const double E = 2e-6;  // particles: h = sqrt(E/2) = 1e-3; mesh: h = E/0.5 = 4e-6
  const auto choice = st::target_resolution(fits, "f", E);
  ASSERT_EQ(choice.size(), 2u);
  EXPECT_EQ(choice[0].map, "particles");  // 1e-6 / 1e-9 = 1000 s against 1e-3 / 1.6e-11 = 6.25e7 s
  EXPECT_NEAR(choice[0].h / 1e-3, 1.0, 1e-9);
  EXPECT_NEAR(choice[0].expected_wall_s / 1000.0, 1.0, 1e-9);
  EXPECT_FALSE(choice[0].extrapolated);
  EXPECT_NEAR(choice[1].h / 4e-6, 1.0, 1e-9);
  EXPECT_TRUE(choice[1].extrapolated);
  EXPECT_TRUE(st::target_resolution(fits, "other family", E).empty());
}

TEST(SweepFit, ParetoFrontKeepsOnlyUndominatedPoints) {
  const auto m = two_methods();
  std::vector<st::MapPoint> pts = {point("particles", 1, 0.10, 1.0), point("particles", 2, 0.05, 4.0),
                                   point("mesh", 1, 0.08, 2.0), point("mesh", 2, 0.06, 5.0),  // beaten by (4 s, 0.05)
                                   point("mesh", 3, 0.01, 9.0)};
  pts.push_back(point("particles", 3, 0.2, 0.5));
  pts.back().outcome = "failed";  // a failed point is never on the front
  const auto front = st::pareto_front(pts, "f", m);
  std::vector<std::size_t> want = {0, 1, 2, 4};
  EXPECT_EQ(front, want);
}
