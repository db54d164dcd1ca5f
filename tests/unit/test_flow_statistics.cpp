// Statistical steadiness test and the fixed-point (Eulerian) sampler used by the
// valve runs' time averages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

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
  EXPECT_NEAR(r->time, 1.5, 1e-9);  // two full windows exist at 1 s, then the test holds for one window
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
  // It first passes at t* (the smooth drift is always significant, so only the size
  // clause can pass it) and holds from then on: steady at t* + w.
  EXPECT_GT(rel(r->time - w - 0.002), tol);
  EXPECT_LE(rel(r->time - w), tol * (1 + 1e-6));
  EXPECT_FALSE(first_steady_time(t, {s}, w, 1e-9).has_value());
}

TEST(Steadiness, BatchMeansStandardErrorOfWhiteNoiseIsSigmaOverRootN) {
  // Independent N(0, sigma^2) samples: the window mean has standard error sigma / sqrt(n)
  // and the 8-batch estimate of it scatters by ~1 / sqrt(2 * 7) = 27 % (chi, 7 dof);
  // averaged over 200 windows the ratio is 1 within 3 * 0.27 / sqrt(200) ~ 6 %.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.3);
  const int n = 4001;  // samples per window, dt = 1 ms
  double ratio = 0;
  for (int rep = 0; rep < 200; ++rep) {
    std::vector<double> t, s;
    for (int k = 0; k < n; ++k) {
      t.push_back(1e-3 * k);
      s.push_back(1.0 + noise(rng));
    }
    ratio += window_statistics(t, s, 0.0, t.back()).standard_error / (0.3 / std::sqrt(n - 1.0));
  }
  // The trapezoidal mean weights the two end samples by half: negligible at n = 4001.
  EXPECT_NEAR(ratio / 200, 1.0, 0.06);
}

TEST(Steadiness, FluctuatingStationarySignalPassesAndANoisyDriftDoesNot) {
  // A stationary AR(1) signal (correlation time 50 ms, 10 % fluctuation) around 1 never
  // settles to a 0.1 % change between 1 s windows, but its change is not significant:
  // the test passes (and holds for a window) within a few windows. The same signal with
  // a drift of 20 %/s -- a change between windows of 0.2 against sqrt(2) times the
  // standard error of a 1 s window mean, 0.1 sqrt(2 tc / w) = 0.032, i.e. 4.5 -- is
  // never steady.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double dt = 1e-3, tc = 0.05, phi = std::exp(-dt / tc), amp = 0.1;
  std::vector<double> t, still, drift;
  double x = 0;
  for (int k = 0; k <= 10000; ++k) {
    x = phi * x + std::sqrt(1 - phi * phi) * gauss(rng);
    t.push_back(k * dt);
    still.push_back(1.0 + amp * x);
    drift.push_back(1.0 + 0.2 * t.back() + amp * x);
  }
  const auto r = first_steady_time(t, {still}, 1.0, 1e-3);
  ASSERT_TRUE(r.has_value());
  EXPECT_GE(r->time, 3.0);  // two windows to compare, then one to hold
  EXPECT_LT(r->time, 6.0);
  EXPECT_GT(r->changes[0].relative, 1e-3);  // passed on significance, not on size
  EXPECT_FALSE(first_steady_time(t, {drift}, 1.0, 1e-3).has_value());
  // A smooth drift with no noise at all: the batch spread inside the windows comes from
  // the trend itself. Batch means of a ramp a t deviate by (a w / 8)(i - 3.5), so
  // SE = (a w / 8) sqrt(42 / (7 * 8)) and change / (sqrt 2 SE) = 8 / (sqrt 2 sqrt(0.75)) = 6.53.
  std::vector<double> ramp;
  for (double tt : t) ramp.push_back(1.0 + 0.05 * tt);
  const auto c = window_changes_at(t, {ramp}, 1.0, t.size() - 1);
  EXPECT_NEAR(c[0].significance, 8.0 / (std::sqrt(2.0) * std::sqrt(0.75)), 0.01);
}

TEST(Steadiness, ASignalNearZeroIsJudgedAgainstItsScale) {
  // A transverse velocity creeping at 1e-4 m/s per s about zero: its window means
  // change by 1e-4 m/s, 10 % of its own mean of ~1e-3 m/s and noise-free (infinitely
  // significant), so judged against itself it is never steady; against a 1 m/s flow
  // scale the change is 1e-4 of it, well inside a 1 % tolerance.
  std::vector<double> t, s;
  for (int k = 0; k <= 1000; ++k) {
    t.push_back(0.01 * k);
    s.push_back(1e-4 * t.back());
  }
  EXPECT_FALSE(first_steady_time(t, {s}, 1.0, 0.01).has_value());
  const auto r = first_steady_time(t, {s}, 1.0, 0.01, 0.0, {1.0});
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->time, 3.0, 0.011);  // two windows, then one window of persistence
  EXPECT_NEAR(r->changes[0].relative, 1e-4, 1e-6);
}

TEST(Steadiness, BinMeansOfIrregularSamplesKeepTheMeansAndTheSteadyTime) {
  // A linear signal a + b t has bin mean a + b t_centre exactly, whatever the
  // sampling (linear interpolation between samples is exact for it); two signals on
  // different irregular time grids land on one grid, cut to the common span.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(1e-4, 3e-4);
  std::vector<double> t1{0.0}, t2{0.05};
  while (t1.back() < 10) t1.push_back(t1.back() + step(rng));
  while (t2.back() < 9.5) t2.push_back(t2.back() + step(rng));
  std::vector<double> s1, s2;
  for (double t : t1) s1.push_back(2 + 3 * t);
  for (double t : t2) s2.push_back(std::exp(-t));  // decays, then flat to 1e-4 relative
  const double h = 0.05;
  const auto b = uniform_bin_means({t1, t2}, {s1, s2}, 0.0, 10.0, h);
  ASSERT_EQ(b.t.size(), static_cast<std::size_t>(std::floor((9.5 - 0.05) / h + 1e-9)));
  EXPECT_NEAR(b.t.front(), 0.05 + h / 2, 1e-12);
  for (std::size_t k = 0; k < b.t.size(); ++k) {
    EXPECT_NEAR(b.signals[0][k], 2 + 3 * b.t[k], 1e-9);
    // exact bin mean of exp(-t): (e^-a - e^-b) / h; the trapezoid on dt <= 3e-4
    // errs by <= dt^2/12 max|f''| relative.
    const double a = b.t[k] - h / 2, e = (std::exp(-a) - std::exp(-a - h)) / h;
    EXPECT_NEAR(b.signals[1][k], e, 1e-8 * e + 1e-12);
  }
  // The steadiness test on the bins finds the steady time of the samples (to two
  // bins): a ramp that goes flat at t = 4 passes once both windows lie past 4 and
  // has held for one more window.
  std::vector<double> r;
  for (double t : t1) r.push_back(t < 4 ? t : 4.0);
  const auto fine = first_steady_time(t1, {r}, 1.0, 0.01);
  const auto coarse = uniform_bin_means({t1}, {r}, 0.0, 10.0, 1.0 / 64);
  const auto binned = first_steady_time(coarse.t, coarse.signals, 1.0, 0.01);
  ASSERT_TRUE(fine && binned);
  EXPECT_NEAR(binned->time, fine->time, 2.0 / 64);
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

TEST(PointSampler, LinearOrderIsExactForLinearFieldsNextToAWallOnIrregularParticles) {
  // Jittered particles (seeded) over 0 < y < 10 dx, nothing below y = 0 (a wall):
  // at points in the first rows the support is one-sided. The first-order (MLS)
  // sampler reproduces u = 2 + 3x - y, v = 4y, p = 5y + x there to round-off;
  // Shepard, zeroth order, is off by |grad f| times the weighted centroid's offset,
  // a sizeable fraction of dx (it must be, or the test would not see the order).
  const double dx = 0.001, L = 0.02;
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> jit(-0.3 * dx, 0.3 * dx);
  ParticleSet ps;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 20; ++i) {
      const std::size_t k = ps.size();
      ps.resize(k + 1);
      ps.x[k] = (i + 0.5) * dx + jit(gen);
      ps.y[k] = std::max(0.05 * dx, (j + 0.5) * dx + jit(gen));
      ps.m[k] = 1000 * dx * dx;
      ps.rho[k] = 1000 * (1 + 0.2 * jit(gen) / dx);
      ps.vx[k] = 2 + 3 * ps.x[k] - ps.y[k];
      ps.vy[k] = 4 * ps.y[k];
      ps.p[k] = 5 * ps.y[k] + ps.x[k];
      ps.phase[k] = Phase::fluid;
    }
  const std::vector<double> xs{0.0093, 0.0102, 0.0111, 0.0087}, ys{0.0001, 0.0004, 0.0012, 0.0050};
  const PointSampler lin(xs, ys, L, 2.6 * dx, SamplingOrder::linear), shep(xs, ys, L, 2.6 * dx);
  const auto f = lin.sample(ps), g = shep.sample(ps);
  EXPECT_EQ(f.shepard_fallbacks, 0);
  double shepard_worst = 0;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    const double x = xs[k], y = ys[k];
    EXPECT_NEAR(f.u[k], 2 + 3 * x - y, 1e-12) << k;
    EXPECT_NEAR(f.v[k], 4 * y, 1e-12) << k;
    EXPECT_NEAR(f.p[k], 5 * y + x, 1e-12) << k;
    EXPECT_EQ(f.weight[k], g.weight[k]);  // the same kernel sum either way
    shepard_worst = std::max(shepard_worst, std::abs(g.v[k] - 4 * y));
  }
  EXPECT_GT(shepard_worst, 4 * 0.1 * dx);  // next to the wall: centroid offset > dx / 10
  // A support with fluid on one line only cannot fix a gradient across it: Shepard.
  ParticleSet line;
  for (int i = 0; i < 20; ++i) {
    line.resize(static_cast<std::size_t>(i) + 1);
    line.x[i] = (i + 0.5) * dx;
    line.y[i] = 0.5 * dx;
    line.m[i] = 1000 * dx * dx;
    line.rho[i] = 1000;
    line.vx[i] = 1.0;
    line.phase[i] = Phase::fluid;
  }
  const auto h = PointSampler({0.01}, {0.0015}, L, 2.6 * dx, SamplingOrder::linear).sample(line);
  EXPECT_EQ(h.shepard_fallbacks, 1);
  EXPECT_NEAR(h.u[0], 1.0, 1e-12);
}
