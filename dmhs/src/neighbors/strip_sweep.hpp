#pragma once
// The half sweep of the hot pair terms: every fluid-fluid pair visited once, by its
// handler (neighbors/neighbor_list.hpp), which writes to both particles (Newton's
// third law: half the kernel evaluations of a full sweep). Races are excluded by
// the strips: a particle of strip s handles only pairs within strip s and with strip
// s + 1, so all even strips run at once, then all odd ones. Each strip is visited by
// one thread in its fixed order, so every particle's sums are accumulated in the
// same order for any thread count (results do not depend on it).
#include <cstdint>

#include "core/thread_share.hpp"
#include "neighbors/neighbor_list.hpp"
#include "neighbors/pair_visitor.hpp"

namespace dmhs {

/// The calling thread's share of a colour's particles in sweep_strips, as twice the
/// positions [first2, last2) (so that a strip's middle, half a particle, is exact).
struct StripShare {
  std::uint64_t first2, last2;
};
inline StripShare strip_share(const NeighborList& nl, int colour) {
  const ThreadRank rank = thread_rank();
  const std::uint64_t t = rank.t, T = rank.T;
  std::uint64_t total = 0;
  for (int s = colour; s < nl.strips(); s += 2) total += nl.strip_last(s) - nl.strip_first(s);
  // The last thread's share ends past every middle (2 total + 1 > any 2 before + size).
  return {2 * total * t / T, t + 1 == T ? 2 * total + 1 : 2 * total * (t + 1) / T};
}

/// f(i) for every particle, strip by strip: even strips in parallel, then odd ones
/// (one strip: serially). Each thread takes one contiguous run of a colour's strips,
/// the runs cut at equal shares of the colour's particles (a strip goes to the thread
/// whose share holds its middle particle): the strips differ in size (the valve's
/// chamber and leaflets make some columns far fuller), so equal numbers of strips
/// left the first thread 6-10 % more to do in every sweep. Which thread sweeps a strip
/// does not change what it computes (see above).
template <class F>
inline void sweep_strips(const NeighborList& nl, F&& f) {
  const int S = nl.strips();
  if (S == 1) {
    for (std::uint32_t k = nl.strip_first(0); k < nl.strip_last(0); ++k) f(nl.cell_item(k));
    return;
  }
  for (int colour = 0; colour < 2; ++colour) {
#pragma omp parallel
    {
      const StripShare share = strip_share(nl, colour);
      std::uint64_t before = 0;  // particles of this colour's strips before strip s
      for (int s = colour; s < S; s += 2) {
        const std::uint64_t size = nl.strip_last(s) - nl.strip_first(s);
        const std::uint64_t middle = 2 * before + size;  // twice the middle's position
        before += size;
        if (middle < share.first2 || middle >= share.last2) continue;
        for (std::uint32_t k = nl.strip_first(s); k < nl.strip_last(s); ++k) f(nl.cell_item(k));
      }
    }
  }
}

}  // namespace dmhs
