#pragma once
// Least-squares fit of  s(t) = C + D t + A sin(w t) + B cos(w t)  to samples, to
// measure the amplitude sqrt(A^2 + B^2) and phase atan2(B, A) of an oscillation
// (s = C + D t + amp sin(w t + phase)) on top of a slow drift.
#include <vector>

namespace dmhs {

struct HarmonicFit {
  double mean = 0, drift = 0, amplitude = 0, phase = 0;  // phase [rad]
};

HarmonicFit fit_harmonic(const std::vector<double>& t, const std::vector<double>& s, double omega);

/// a - b wrapped to (-pi, pi].
double phase_difference(double a, double b);

}  // namespace dmhs
