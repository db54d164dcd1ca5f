#include "analysis/harmonic_fit.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

namespace dmhs {

HarmonicFit fit_harmonic(const std::vector<double>& t, const std::vector<double>& s, double omega) {
  const Eigen::Index n = static_cast<Eigen::Index>(t.size());
  if (n < 4) return {};
  const double t0 = t.front();  // centre the drift term for conditioning
  Eigen::MatrixXd A(n, 4);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double ti = t[static_cast<std::size_t>(i)];
    A(i, 0) = 1.0;
    A(i, 1) = ti - t0;
    A(i, 2) = std::sin(omega * ti);
    A(i, 3) = std::cos(omega * ti);
    b(i) = s[static_cast<std::size_t>(i)];
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  HarmonicFit f;
  f.mean = c(0) - c(1) * t0;
  f.drift = c(1);
  f.amplitude = std::hypot(c(2), c(3));
  f.phase = std::atan2(c(3), c(2));
  return f;
}

double phase_difference(double a, double b) {
  double d = std::fmod(a - b, 2 * std::numbers::pi);
  if (d > std::numbers::pi) d -= 2 * std::numbers::pi;
  if (d <= -std::numbers::pi) d += 2 * std::numbers::pi;
  return d;
}

}  // namespace dmhs
