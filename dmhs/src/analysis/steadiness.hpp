#pragma once
// Statistical steadiness of a time series: the flow is taken as statistically
// steady at time t once, for every monitored signal s(t), the means over the two
// consecutive windows [t - 2w, t - w] and [t - w, t] differ by at most tol times the
// magnitude of the later mean:
//   |<s>_2 - <s>_1| <= tol |<s>_2|.
// Periodic shedding passes once w spans several shedding periods; a drifting flow
// does not.
#include <optional>
#include <vector>

namespace dmhs {

struct SteadinessResult {
  double time = 0;                  // first time the test passed [s]
  std::vector<double> relative_change;  // |<s>_2 - <s>_1| / |<s>_2| per signal at that time
};

/// Relative changes |<s>_2 - <s>_1| / |<s>_2| of every signal at sample k.
std::vector<double> relative_changes_at(const std::vector<double>& t, const std::vector<std::vector<double>>& signals,
                                        double window, std::size_t k);

/// First sample time t_k >= t_min + 2w at which the test passes, scanning the
/// samples (t, signals) in order; nullopt if it never does.
std::optional<SteadinessResult> first_steady_time(const std::vector<double>& t,
                                                  const std::vector<std::vector<double>>& signals, double window,
                                                  double tol, double t_min = 0.0);

}  // namespace dmhs
