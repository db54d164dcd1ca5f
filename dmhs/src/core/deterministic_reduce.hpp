#pragma once
// Reductions whose result does not depend on the number of threads: the index
// range is cut into fixed chunks, chunk sums are computed in parallel and added
// in chunk order.
#include <cstddef>
#include <vector>

namespace dmhs {

template <class F>
double deterministic_sum(std::size_t n, F&& f) {
  constexpr std::size_t chunk = 1024;
  const std::size_t nc = (n + chunk - 1) / chunk;
  std::vector<double> part(nc, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < nc; ++c) {
    double s = 0;
    const std::size_t end = (c + 1) * chunk < n ? (c + 1) * chunk : n;
    for (std::size_t i = c * chunk; i < end; ++i) s += f(i);
    part[c] = s;
  }
  double s = 0;
  for (double v : part) s += v;
  return s;
}

}  // namespace dmhs
