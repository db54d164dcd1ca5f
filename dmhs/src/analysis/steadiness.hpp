#pragma once
// Statistical steadiness of a time series. For every monitored signal s(t) compare
// the means over the two consecutive windows W1 = [t - 2w, t - w] and W2 = [t - w, t]:
//   change  = |<s>_2 - <s>_1|,
//   noise   = sqrt(SE_1^2 + SE_2^2),  SE_j = std(batch means of W_j) / sqrt(B),
// with B = 8 equal batches per window (batch means; correlated batches make SE too
// small, so the test errs on the strict side). A signal passes when its change is
//   either small:           change <= tol |<s>_2|,
//   or not significant:     change <= z noise,  z = 2 (about 95 % for a normal mean),
// and the flow is statistically steady at t once every signal has passed at every
// sample of the last window [t - w, t] (persistence: with the significance clause a
// single pass can be luck, a noisy drift passes now and then). The second
// clause is what makes a fluctuating signal (a recirculating vortex that wanders)
// testable at all: its window means only settle to 1 % over windows hundreds of
// correlation times long; a drift is still caught, since a trend a over a window
// gives change a w against a noise of only 0.153 a w from the trend itself (ratio 6.5).
// Periodic shedding passes once w spans several shedding periods.
#include <optional>
#include <vector>

namespace dmhs {

inline constexpr int kSteadinessBatches = 8;
inline constexpr double kSteadinessZ = 2.0;

/// Mean and batch-means standard error of s over [a, b] (trapezoidal means of
/// `batches` equal sub-intervals), from samples (t, s), t increasing.
struct WindowStatistics {
  double mean = 0;
  double standard_error = 0;
};
WindowStatistics window_statistics(const std::vector<double>& t, const std::vector<double>& s, double a, double b,
                                   int batches = kSteadinessBatches);

/// The two-window comparison of one signal at one time.
struct WindowChange {
  double relative = 0;      // |<s>_2 - <s>_1| / |<s>_2|
  double significance = 0;  // |<s>_2 - <s>_1| / sqrt(SE_1^2 + SE_2^2) (infinite when SE = 0 and the means differ)
  bool passes(double tol) const { return relative <= tol || significance <= kSteadinessZ; }
};

/// Two-window changes of every signal at sample k. `scales` (one per signal, or
/// empty): the relative change is |<s>_2 - <s>_1| / max(|<s>_2|, scale) -- for a
/// signal whose mean may be near zero (a transverse probe velocity), the scale it is
/// judged against (the flow's velocity scale); 0 = its own mean.
std::vector<WindowChange> window_changes_at(const std::vector<double>& t,
                                            const std::vector<std::vector<double>>& signals, double window,
                                            std::size_t k, const std::vector<double>& scales = {});

struct SteadinessResult {
  double time = 0;                    // first time the test passed [s]
  std::vector<WindowChange> changes;  // per signal at that time
};

/// True if every signal passes at sample k.
bool all_pass(const std::vector<WindowChange>& changes, double tol);

/// First sample time t_k >= t_min + 3w at which every signal has passed at every
/// sample since t_k - w, scanning the samples (t, signals) in order; nullopt if never.
std::optional<SteadinessResult> first_steady_time(const std::vector<double>& t,
                                                  const std::vector<std::vector<double>>& signals, double window,
                                                  double tol, double t_min = 0.0,
                                                  const std::vector<double>& scales = {});

/// Signals sampled at their own times (times[j], signals[j]) as means over equal bins
/// [t0 + k h, t0 + (k + 1) h] within [t0, t1] (cut to where every signal has
/// samples), on one grid of bin centres: a long per-time-step series made short for
/// first_steady_time, whose window means it keeps (up to the bins cut at a window's
/// ends). Cost O(samples + bins log samples).
struct BinnedSeries {
  std::vector<double> t;
  std::vector<std::vector<double>> signals;
};
BinnedSeries uniform_bin_means(const std::vector<std::vector<double>>& times,
                               const std::vector<std::vector<double>>& signals, double t0, double t1, double h);

}  // namespace dmhs
