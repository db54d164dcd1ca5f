#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/harmonic_fit.hpp"

using namespace dmhs;

TEST(HarmonicFit, RecoversAmplitudePhaseAndDrift) {
  const double w = 2 * std::numbers::pi * 1.3;
  std::vector<double> t, s;
  for (int i = 0; i < 400; ++i) {
    const double ti = 1.0 + i * 0.002;
    t.push_back(ti);
    s.push_back(0.3 - 0.05 * ti + 0.9 * std::sin(w * ti + 0.4));
  }
  const HarmonicFit f = fit_harmonic(t, s, w);
  EXPECT_NEAR(f.amplitude, 0.9, 1e-10);
  EXPECT_NEAR(f.phase, 0.4, 1e-10);
  EXPECT_NEAR(f.drift, -0.05, 1e-10);
  EXPECT_NEAR(f.mean, 0.3, 1e-10);
}

TEST(HarmonicFit, PhaseDifferenceWraps) {
  EXPECT_NEAR(phase_difference(3.1, -3.1), 6.2 - 2 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(phase_difference(0.1, 0.2), -0.1, 1e-12);
}
