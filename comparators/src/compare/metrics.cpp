#include "compare/metrics.hpp"

#include <cmath>
#include <stdexcept>

namespace dmhs::compare {

ErrorNorms error_norms(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& w,
                       const std::vector<char>& mask, const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = b.size();
  if (a.size() != n || w.size() != n || mask.size() != n || x.size() != n || y.size() != n)
    throw std::runtime_error("error_norms: arrays of different lengths");
  ErrorNorms e;
  double num = 0, den = 0, wsum = 0, bmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!mask[i]) continue;
    if (std::isnan(a[i]) || std::isnan(b[i])) {
      ++e.skipped;
      continue;
    }
    ++e.points;
    const double d = a[i] - b[i];
    num += w[i] * d * d;
    den += w[i] * b[i] * b[i];
    wsum += w[i];
    bmax = std::max(bmax, std::abs(b[i]));
    if (std::abs(d) > e.max_abs) e.max_abs = std::abs(d), e.x_of_max = x[i], e.y_of_max = y[i];
  }
  e.rel_l2 = den > 0 ? std::sqrt(num / den) : (num > 0 ? INFINITY : 0.0);
  e.rel_max = bmax > 0 ? e.max_abs / bmax : (e.max_abs > 0 ? INFINITY : 0.0);
  e.reference_rms = wsum > 0 ? std::sqrt(den / wsum) : 0.0;
  return e;
}

nlohmann::json to_json(const ErrorNorms& e, const std::string& unit) {
  return {{"rel_l2", e.rel_l2},
          {"rel_max", e.rel_max},
          {"max_abs", e.max_abs},
          {"max_abs_unit", unit},
          {"max_at_m", {e.x_of_max, e.y_of_max}},
          {"reference_rms", e.reference_rms},
          {"points", e.points},
          {"skipped_not_covered", e.skipped}};
}

}  // namespace dmhs::compare
