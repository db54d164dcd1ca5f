// The exact channel solutions checked against each other and against the PDE
//   u_t = g(t) + nu u_yy, u(+-Z) = 0.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "exact/channel_exact.hpp"

using namespace dmhs::exact;

namespace {
const ChannelFluid kMorris{5e-4, 1e-6};
const ChannelFluid kBlood{0.0125, 0.0035 / 1056.0};
}  // namespace

TEST(ExactSolutions, PoiseuilleStartupStartsAtRestAndReachesSteady) {
  const double g = 1e-4;
  const PoiseuilleStartup s(kMorris, g);
  const SteadyPoiseuille p(kMorris, g);
  const double umax = p.centreline_velocity();
  for (double y : {-4.9e-4, -2e-4, 0.0, 3e-4}) {
    // Series truncation at t = 0 converges as 1/N^2 in sup norm; 400 terms -> ~1e-6.
    EXPECT_NEAR(s.velocity(y, 0.0), 0.0, 1e-5 * umax);
    EXPECT_NEAR(s.velocity(y, 20.0), p.velocity(y), 1e-12 * umax);
  }
  EXPECT_NEAR(s.wall_shear_rate(20.0), p.wall_shear_rate(), 1e-10 * p.wall_shear_rate());
  EXPECT_NEAR(p.wall_shear_rate(), g * 5e-4 / 1e-6, 1e-12);
}

TEST(ExactSolutions, PoiseuilleStartupSatisfiesPde) {
  const double g = 1e-4, t = 0.3, y = 1e-4, ht = 1e-4, hy = 1e-6;
  const PoiseuilleStartup s(kMorris, g);
  const double ut = (s.velocity(y, t + ht) - s.velocity(y, t - ht)) / (2 * ht);
  const double uyy = (s.velocity(y + hy, t) - 2 * s.velocity(y, t) + s.velocity(y - hy, t)) / (hy * hy);
  EXPECT_NEAR(ut, g + kMorris.nu * uyy, 1e-4 * g);
}

TEST(ExactSolutions, WomersleyPeriodicSatisfiesPdeAndWalls) {
  const double omega = 2 * std::numbers::pi, g0 = 5.65;
  const WomersleyPeriodic w(kBlood, g0, omega);
  EXPECT_NEAR(w.velocity(kBlood.half_width, 0.3), 0.0, 1e-12);
  EXPECT_NEAR(w.velocity(-kBlood.half_width, 0.7), 0.0, 1e-12);
  const double t = 0.37, ht = 1e-5, hy = 1e-5;
  for (double y : {-0.012, -0.011, 0.0}) {
    const double ut = (w.velocity(y, t + ht) - w.velocity(y, t - ht)) / (2 * ht);
    const double uyy = (w.velocity(y + hy, t) - 2 * w.velocity(y, t) + w.velocity(y - hy, t)) / (hy * hy);
    EXPECT_NEAR(ut, g0 * std::sin(omega * t) + kBlood.nu * uyy, 1e-4 * g0) << y;
  }
  // Wall shear rate against a one-sided difference at the wall.
  const double Z = kBlood.half_width, e = 1e-7;
  const double fd = (-3 * w.velocity(-Z, t) + 4 * w.velocity(-Z + e, t) - w.velocity(-Z + 2 * e, t)) / (2 * e);
  EXPECT_NEAR(w.wall_shear_rate(t), fd, 1e-5 * std::abs(fd) + 1e-6);
  // Plug core at alpha = 17: centreline amplitude g0/omega |1 - 1/cosh(kZ)|, with
  // |1/cosh(kZ)| ~ 2 exp(-alpha/sqrt 2) = 1.05e-5.
  const double alpha = w.womersley_number();
  EXPECT_NEAR(std::abs(w.complex_amplitude(0.0)) / (g0 / omega), 1.0, 2.0 * std::exp(-alpha / std::sqrt(2.0)) * 1.1);
}

TEST(ExactSolutions, WomersleyStartupTendsToPeriodicState) {
  // The transient decays as exp(-nu (pi/2Z)^2 t), time constant 19 s for blood: by
  // t = 600 s it is e^-31; the full series (4000 terms, truncation ~1e-9) must then
  // equal the closed-form periodic solution.
  const double omega = 2 * std::numbers::pi, g0 = 5.65;
  const WomersleyStartup s(kBlood, g0, omega, 0.3);
  const WomersleyPeriodic p(kBlood, g0, omega, 0.3);
  for (double t : {600.1, 600.45, 600.8})
    for (double y : {-0.0124, -0.01, -0.002, 0.0, 0.007}) EXPECT_NEAR(s.velocity(y, t), p.velocity(y, t), 1e-7) << t;
  for (double t : {600.1, 600.45}) EXPECT_NEAR(s.wall_shear_rate(t), p.wall_shear_rate(t), 1e-6 * std::abs(p.wall_shear_rate(600.2)));
}

TEST(ExactSolutions, WomersleyStartupFromRest) {
  const double omega = 2 * std::numbers::pi, g0 = 5.65;
  const WomersleyStartup s(kBlood, g0, omega);
  for (double y : {-0.012, 0.0, 0.005}) EXPECT_NEAR(s.velocity(y, 0.0), 0.0, 1e-6);
  // Early core: du/dt = g0 sin(wt) -> u = g0/w (1 - cos wt) while viscosity is negligible.
  EXPECT_NEAR(s.velocity(0.0, 0.5), 2 * g0 / omega, 2e-3 * g0 / omega);
  // Wall shear rate from the split series against a difference of the full series.
  const double Z = kBlood.half_width, e = 2e-7, t = 0.4;
  const double fd = (-3 * s.velocity(-Z, t) + 4 * s.velocity(-Z + e, t) - s.velocity(-Z + 2 * e, t)) / (2 * e);
  EXPECT_NEAR(s.wall_shear_rate(t), fd, 2e-3 * std::abs(fd));
}
