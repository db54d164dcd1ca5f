// Statistical steadiness test and the fixed-point (Eulerian) sampler used by the
// valve runs' time averages.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/point_sampler.hpp"
#include "analysis/steadiness.hpp"

using namespace dmhs;

TEST(Steadiness, PeriodicSignalIsSteadyOnceTwoWindowsSpanWholePeriods) {
  // s(t) = 1 + 0.5 sin(2 pi t / T), T = 0.1 s: window means over whole periods are 1.
  std::vector<double> t, s;
  for (int k = 0; k <= 4000; ++k) {
    t.push_back(1e-3 * k);
    s.push_back(1.0 + 0.5 * std::sin(2 * std::numbers::pi * t.back() / 0.1));
  }
  const auto r = first_steady_time(t, {s}, 0.5, 1e-3);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->time, 1.0, 1e-9);  // the first time two full windows exist
}

TEST(Steadiness, DriftingSignalIsNotSteadyUntilTheDriftIsBelowTolerance) {
  // s(t) = 2 - exp(-t / tau): consecutive window means of width w differ by
  //   exp(-t/tau) (e^{w/tau} - 1)^2 tau / w ... below 1 % of s only after t* (computed here).
  const double tau = 1.0, w = 0.5, tol = 0.01;
  std::vector<double> t, s;
  for (int k = 0; k <= 10000; ++k) {
    t.push_back(1e-3 * k);
    s.push_back(2.0 - std::exp(-t.back() / tau));
  }
  const auto r = first_steady_time(t, {s}, w, tol);
  ASSERT_TRUE(r.has_value());
  // Exact window means of exp(-t/tau) over [t-2w, t-w] and [t-w, t]:
  auto mean_exp = [&](double a, double b) { return tau * (std::exp(-a / tau) - std::exp(-b / tau)) / (b - a); };
  auto rel = [&](double tt) {
    const double m1 = 2 - mean_exp(tt - 2 * w, tt - w), m2 = 2 - mean_exp(tt - w, tt);
    return std::abs(m2 - m1) / m2;
  };
  EXPECT_GT(rel(r->time - 0.002), tol);
  EXPECT_LE(rel(r->time), tol * (1 + 1e-6));
  EXPECT_FALSE(first_steady_time(t, {s}, w, 1e-9).has_value());
}

TEST(PointSampler, ShepardInterpolationIsExactForLinearFieldsInsideALattice) {
  // Fluid particles on a square lattice with u = 2 + 3x - y, p = 5 y: at lattice sites
  // and cell centres away from the edges the symmetric kernel sum reproduces linear
  // fields exactly.
  const double dx = 0.001, L = 0.02;
  ParticleSet ps;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) {
      const std::size_t k = ps.size();
      ps.resize(k + 1);
      ps.x[k] = (i + 0.5) * dx;
      ps.y[k] = (j + 0.5) * dx;
      ps.m[k] = 1000 * dx * dx;
      ps.rho[k] = 1000;
      ps.vx[k] = 2 + 3 * ps.x[k] - ps.y[k];
      ps.p[k] = 5 * ps.y[k];
      ps.phase[k] = Phase::fluid;
    }
  // Sample at lattice sites and cell centres away from the edges (y edges; x is periodic,
  // so stay away from x = 0 too, where the periodic image breaks linearity).
  const PointSampler s({0.0095, 0.010, 0.0087}, {0.0095, 0.010, 0.0111}, L, 2.6 * dx);
  const auto f = s.sample(ps);
  for (std::size_t k = 0; k < 3; ++k) {
    const double x = s.x()[k], y = s.y()[k];
    // Exact (to round-off) at the symmetric points; elsewhere Shepard is only
    // zeroth-order consistent: the error is |grad f| times the offset of the
    // kernel-weighted centroid, a small fraction of dx (bounded here by dx/50).
    const double tol = k < 2 ? 1e-12 : dx / 50;
    EXPECT_NEAR(f.u[k], 2 + 3 * x - y, 3.2 * tol) << k;
    EXPECT_NEAR(f.p[k], 5 * y, 5 * tol) << k;
    EXPECT_NEAR(f.weight[k], 1.0, 0.02);  // partition of unity to the kernel's lattice error
  }
}
