#pragma once
// The calling thread's contiguous share of n equal items inside a parallel region:
// [n t / T, n (t + 1) / T) for thread t of T (the whole range outside one, or without
// OpenMP). Contiguous shares keep each thread on its own stretch of memory; the callers
// choose the items (particles, walls) so that equal counts mean about equal work.
#include <cstddef>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace dmhs {

/// The calling thread t of the team of T (0 of 1 outside a parallel region).
struct ThreadRank {
  std::size_t t, T;
};
inline ThreadRank thread_rank() {
#ifdef _OPENMP
  return {static_cast<std::size_t>(omp_get_thread_num()), static_cast<std::size_t>(omp_get_num_threads())};
#else
  return {0, 1};
#endif
}

struct ThreadShare {
  std::size_t begin, end;
};

inline ThreadShare thread_share(std::size_t n) {
  const auto [t, T] = thread_rank();
  return {n * t / T, n * (t + 1) / T};
}

}  // namespace dmhs
