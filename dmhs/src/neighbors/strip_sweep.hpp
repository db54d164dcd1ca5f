#pragma once
// The half sweep of the hot pair terms: every fluid-fluid pair visited once, by its
// handler (neighbors/neighbor_list.hpp), which writes to both particles (Newton's
// third law: half the kernel evaluations of a full sweep). Races are excluded by
// the strips: a particle of strip s handles only pairs within strip s and with strip
// s + 1, so all even strips run at once, then all odd ones. Each strip is visited by
// one thread in its fixed order, so every particle's sums are accumulated in the
// same order for any thread count (results do not depend on it).
#include <cstdint>

#include "neighbors/neighbor_list.hpp"
#include "neighbors/pair_visitor.hpp"

namespace dmhs {

/// f(i) for every particle, strip by strip: even strips in parallel, then odd ones
/// (one strip: serially).
template <class F>
inline void sweep_strips(const NeighborList& nl, F&& f) {
  const int S = nl.strips();
  if (S == 1) {
    for (std::uint32_t k = nl.strip_first(0); k < nl.strip_last(0); ++k) f(nl.cell_item(k));
    return;
  }
  for (int colour = 0; colour < 2; ++colour) {
#pragma omp parallel for schedule(static)
    for (int h = 0; h < S / 2; ++h) {
      const int s = 2 * h + colour;
      for (std::uint32_t k = nl.strip_first(s); k < nl.strip_last(s); ++k) f(nl.cell_item(k));
    }
  }
}

}  // namespace dmhs
