#pragma once
// Reductions whose result does not depend on the number of threads: the index
// range is cut into fixed chunks, chunk sums are computed in parallel and added
// in chunk order.
#include <array>
#include <cstddef>
#include <vector>

namespace dmhs {

/// K sums in one pass: f(i) returns the K terms of index i (std::array<double, K>);
/// each sum is accumulated exactly as deterministic_sum accumulates it alone.
template <std::size_t K, class F>
std::array<double, K> deterministic_sums(std::size_t n, F&& f) {
  constexpr std::size_t chunk = 1024;
  const std::size_t nc = (n + chunk - 1) / chunk;
  std::vector<std::array<double, K>> part(nc);
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < nc; ++c) {
    std::array<double, K> s{};
    const std::size_t end = (c + 1) * chunk < n ? (c + 1) * chunk : n;
    for (std::size_t i = c * chunk; i < end; ++i) {
      const std::array<double, K> t = f(i);
      for (std::size_t k = 0; k < K; ++k) s[k] += t[k];
    }
    part[c] = s;
  }
  std::array<double, K> s{};
  for (const auto& v : part)
    for (std::size_t k = 0; k < K; ++k) s[k] += v[k];
  return s;
}

template <class F>
double deterministic_sum(std::size_t n, F&& f) {
  return deterministic_sums<1>(n, [&](std::size_t i) { return std::array<double, 1>{f(i)}; })[0];
}

}  // namespace dmhs
