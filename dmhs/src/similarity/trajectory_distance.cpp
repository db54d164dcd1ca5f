#include "similarity/trajectory_distance.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace dmhs::similarity {

namespace {

// Linear interpolation of y(t) at time x (t ascending).
double at(const std::vector<double>& t, const std::vector<double>& y, double x) {
  const auto it = std::lower_bound(t.begin(), t.end(), x);
  if (it == t.begin()) return y.front();
  if (it == t.end()) return y.back();
  const std::size_t j = static_cast<std::size_t>(it - t.begin());
  const double w = (x - t[j - 1]) / (t[j] - t[j - 1]);
  return (1.0 - w) * y[j - 1] + w * y[j];
}

}  // namespace

NormalisedMotion normalised_motion(const ProbeTable& leaflets, const MotionScales& s) {
  if (!(s.leaflet_length > 0 && s.half_width > 0 && s.period > 0 && s.cycles > 0 && s.samples_per_cycle > 1))
    throw std::invalid_argument("normalised_motion: L, Z, T, cycles must be positive");
  const auto t = leaflets.series("time_s");
  const auto ux = leaflets.series("upper_tip_x_m"), uy = leaflets.series("upper_tip_y_m"),
             lx = leaflets.series("lower_tip_x_m"), ly = leaflets.series("lower_tip_y_m"),
             op = leaflets.series("opening_m");
  const double t0 = s.startup_cycles * s.period, t1 = (s.startup_cycles + s.cycles) * s.period;
  if (t.empty() || t.back() < t1 - 1e-9 * s.period)
    throw std::runtime_error(fmt::format("leaflets.csv ends at t = {:.4g} s, before the analysed cycles end at {:.4g} s",
                                         t.empty() ? 0.0 : t.back(), t1));
  NormalisedMotion m;
  const int n = static_cast<int>(std::lround(s.cycles * s.samples_per_cycle));
  const double L = s.leaflet_length, W = 2.0 * s.half_width;
  for (int k = 0; k <= n; ++k) {
    const double tau = s.cycles * k / static_cast<double>(n), time = t0 + tau * s.period;
    m.tau.push_back(tau);
    m.upper_dx.push_back((at(t, ux, time) - ux.front()) / L);
    m.upper_dy.push_back((at(t, uy, time) - uy.front()) / L);
    m.lower_dx.push_back((at(t, lx, time) - lx.front()) / L);
    m.lower_dy.push_back(-(at(t, ly, time) - ly.front()) / L);
    m.opening.push_back(at(t, op, time) / W);
  }
  return m;
}

MotionDistance motion_distance(const NormalisedMotion& a, const NormalisedMotion& b) {
  if (a.tau.size() != b.tau.size()) throw std::invalid_argument("motion_distance: different tau grids");
  double tip = 0, open = 0;
  const std::size_t n = a.tau.size();
  for (std::size_t k = 0; k < n; ++k) {
    const double du = std::pow(a.upper_dx[k] - b.upper_dx[k], 2) + std::pow(a.upper_dy[k] - b.upper_dy[k], 2);
    const double dl = std::pow(a.lower_dx[k] - b.lower_dx[k], 2) + std::pow(a.lower_dy[k] - b.lower_dy[k], 2);
    tip += 0.5 * (du + dl);
    open += std::pow(a.opening[k] - b.opening[k], 2);
  }
  const double count = static_cast<double>(n);
  return {std::sqrt(tip / count), std::sqrt(open / count)};
}

double tip_amplitude(const NormalisedMotion& a) {
  double s = 0;
  const std::size_t n = a.tau.size();
  for (std::size_t k = 0; k < n; ++k)
    s += 0.5 * (a.upper_dx[k] * a.upper_dx[k] + a.upper_dy[k] * a.upper_dy[k] + a.lower_dx[k] * a.lower_dx[k] +
                a.lower_dy[k] * a.lower_dy[k]);
  return n ? std::sqrt(s / static_cast<double>(n)) : 0.0;
}

}  // namespace dmhs::similarity
