#include "analysis/steadiness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dmhs {

namespace {
/// Trapezoidal mean of s over [a, b] from samples (t, s), t increasing.
double window_mean(const std::vector<double>& t, const std::vector<double>& s, double a, double b) {
  double integral = 0, span = 0;
  // From the last sample at or before a (the samples before it do not overlap [a, b]).
  std::size_t first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), a) - t.begin());
  for (std::size_t k = std::max<std::size_t>(first, 1); k < t.size() && t[k - 1] < b; ++k) {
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

WindowStatistics window_statistics(const std::vector<double>& t, const std::vector<double>& s, double a, double b,
                                   int batches) {
  WindowStatistics w;
  w.mean = window_mean(t, s, a, b);
  if (batches < 2) return w;
  // Batch means: the equal-width batches average to the window mean.
  double sum2 = 0;
  for (int i = 0; i < batches; ++i) {
    const double m = window_mean(t, s, a + (b - a) * i / batches, a + (b - a) * (i + 1) / batches);
    sum2 += (m - w.mean) * (m - w.mean);
  }
  w.standard_error = std::sqrt(sum2 / (batches - 1) / batches);
  return w;
}

std::vector<WindowChange> window_changes_at(const std::vector<double>& t,
                                            const std::vector<std::vector<double>>& signals, double window,
                                            std::size_t k, const std::vector<double>& scales) {
  std::vector<WindowChange> out;
  for (std::size_t j = 0; j < signals.size(); ++j) {
    const auto& s = signals[j];
    const auto w1 = window_statistics(t, s, t[k] - 2 * window, t[k] - window);
    const auto w2 = window_statistics(t, s, t[k] - window, t[k]);
    const double change = std::abs(w2.mean - w1.mean);
    const double noise = std::hypot(w1.standard_error, w2.standard_error);
    WindowChange c;
    const double ref = std::max(std::abs(w2.mean), j < scales.size() ? scales[j] : 0.0);
    c.relative = ref != 0 ? change / ref : (change == 0 ? 0.0 : 1e300);
    c.significance = noise > 0 ? change / noise : (change == 0 ? 0.0 : std::numeric_limits<double>::infinity());
    out.push_back(c);
  }
  return out;
}

bool all_pass(const std::vector<WindowChange>& changes, double tol) {
  for (const auto& c : changes)
    if (!c.passes(tol)) return false;
  return true;
}

std::optional<SteadinessResult> first_steady_time(const std::vector<double>& t,
                                                  const std::vector<std::vector<double>>& signals, double window,
                                                  double tol, double t_min, const std::vector<double>& scales) {
  if (t.size() < 3 || !(window > 0)) return std::nullopt;
  double passing_since = -1;  // first sample of the current run of passes
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t_min + 2 * window - 1e-12) continue;
    SteadinessResult r{t[k], window_changes_at(t, signals, window, k, scales)};
    if (!all_pass(r.changes, tol)) {
      passing_since = -1;
      continue;
    }
    if (passing_since < 0) passing_since = t[k];
    if (t[k] - passing_since >= window - 1e-12) return r;
  }
  return std::nullopt;
}

BinnedSeries uniform_bin_means(const std::vector<std::vector<double>>& times,
                               const std::vector<std::vector<double>>& signals, double t0, double t1, double h) {
  BinnedSeries out;
  if (!(h > 0) || times.size() != signals.size() || times.empty()) return out;
  for (const auto& t : times) {
    if (t.size() < 2) return out;
    t0 = std::max(t0, t.front());
    t1 = std::min(t1, t.back());
  }
  const auto bins = static_cast<std::size_t>(std::floor((t1 - t0) / h + 1e-9));
  out.signals.assign(signals.size(), {});
  for (std::size_t k = 0; k < bins; ++k) {
    const double a = t0 + static_cast<double>(k) * h, b = a + h;
    out.t.push_back(0.5 * (a + b));
    for (std::size_t j = 0; j < signals.size(); ++j) out.signals[j].push_back(window_mean(times[j], signals[j], a, b));
  }
  return out;
}

}  // namespace dmhs
