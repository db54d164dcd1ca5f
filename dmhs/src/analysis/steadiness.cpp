#include "analysis/steadiness.hpp"

#include <cmath>

namespace dmhs {

namespace {
/// Trapezoidal mean of s over [a, b] from samples (t, s), t increasing.
double window_mean(const std::vector<double>& t, const std::vector<double>& s, double a, double b) {
  double integral = 0, span = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double t0 = std::max(t[k - 1], a), t1 = std::min(t[k], b);
    if (t1 <= t0) continue;
    const double dt = t[k] - t[k - 1];
    auto at = [&](double x) { return s[k - 1] + (s[k] - s[k - 1]) * (x - t[k - 1]) / dt; };
    integral += 0.5 * (at(t0) + at(t1)) * (t1 - t0);
    span += t1 - t0;
  }
  return span > 0 ? integral / span : 0.0;
}
}  // namespace

std::vector<double> relative_changes_at(const std::vector<double>& t, const std::vector<std::vector<double>>& signals,
                                        double window, std::size_t k) {
  std::vector<double> rel;
  for (const auto& s : signals) {
    const double m1 = window_mean(t, s, t[k] - 2 * window, t[k] - window);
    const double m2 = window_mean(t, s, t[k] - window, t[k]);
    rel.push_back(m2 != 0 ? std::abs(m2 - m1) / std::abs(m2) : (m1 == 0 ? 0.0 : 1e300));
  }
  return rel;
}

std::optional<SteadinessResult> first_steady_time(const std::vector<double>& t,
                                                  const std::vector<std::vector<double>>& signals, double window,
                                                  double tol, double t_min) {
  if (t.size() < 3 || !(window > 0)) return std::nullopt;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t_min + 2 * window - 1e-12) continue;
    SteadinessResult r{t[k], relative_changes_at(t, signals, window, k)};
    bool ok = true;
    for (double rel : r.relative_change) ok = ok && rel <= tol;
    if (ok) return r;
  }
  return std::nullopt;
}

}  // namespace dmhs
