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

struct ThreadShare {
  std::size_t begin, end;
};

inline ThreadShare thread_share(std::size_t n) {
#ifdef _OPENMP
  const std::size_t T = static_cast<std::size_t>(omp_get_num_threads());
  const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
#else
  const std::size_t T = 1, t = 0;
#endif
  return {n * t / T, n * (t + 1) / T};
}

}  // namespace dmhs
