#pragma once
// Error norms of a test field a against a reference field b on the same points,
// area-weighted (weights w_i, e.g. mesh cell areas), over the points of a mask:
//
//   rel L2   = sqrt( sum w_i (a_i - b_i)^2 / sum w_i b_i^2 )
//   max      = max |a_i - b_i|,   rel max = max |a_i - b_i| / max |b_i|
//
// Points where a or b is NaN (not covered by the interpolation) are skipped and
// counted, so coverage is reported beside every norm.
#include <nlohmann/json.hpp>
#include <vector>

namespace dmhs::compare {

struct ErrorNorms {
  double rel_l2 = 0, max_abs = 0, rel_max = 0;
  double reference_rms = 0;  // sqrt(sum w b^2 / sum w)
  double x_of_max = 0, y_of_max = 0;
  std::size_t points = 0, skipped = 0;  // in the mask: compared, and skipped as not covered
};

ErrorNorms error_norms(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& w,
                       const std::vector<char>& mask, const std::vector<double>& x, const std::vector<double>& y);

/// As JSON, with `unit` the unit of the field (for max_abs and reference_rms).
nlohmann::json to_json(const ErrorNorms& e, const std::string& unit);

}  // namespace dmhs::compare
