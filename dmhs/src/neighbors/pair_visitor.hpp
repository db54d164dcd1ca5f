#pragma once
// The one pair loop of the solver: visit the listed neighbours j of particle i that
// lie inside the support, f(j, dx, dy, r2) with (dx, dy) = r_i - r_j under the
// periodic minimum image along x and r2 = dx^2 + dy^2 < rc2 (with the row entry k
// too where a term keeps per-pair values). Inlined into each term's own loop, so
// there is no call per pair.
#include <cstdint>

#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"

namespace dmhs {

/// Visit the entries k in [first, last) of particle i's row (NeighborList::begin /
/// ahead_end / wall_end / end), j = neighbor(i, k): inside(k, j, dx, dy, r2) where j
/// lies inside the support, (dx, dy) = r_i - r_j (periodic minimum image along x),
/// r2 = dx^2 + dy^2 < rc2; outside(k) for an entry in the list's skin only. The
/// entry index lets a term keep a per-pair value for a later sweep of the same list
/// and positions (continuity's diffusion stages).
template <class Inside, class Outside>
inline void for_each_entry_in_segment(const ParticleSet& ps, const NeighborList& nl, std::size_t i,
                                      std::uint32_t first, std::uint32_t last, double rc2, Inside&& inside,
                                      Outside&& outside) {
  const double* x = ps.x.data();
  const double* y = ps.y.data();
  const double L = nl.length(), halfL = 0.5 * L;
  const double xi = x[i], yi = y[i];
  nl.for_each_entry(i, first, last, [&](std::uint32_t k, std::uint32_t j) {
    double dx = xi - x[j];
    if (dx > halfL) dx -= L;
    else if (dx < -halfL) dx += L;
    const double dy = yi - y[j];
    const double r2 = dx * dx + dy * dy;
    if (r2 < rc2) inside(k, j, dx, dy, r2);
    else outside(k);
  });
}

/// The same without the entry index: f(j, dx, dy, r2) for the neighbours inside the
/// support.
template <class F>
inline void for_each_in_segment(const ParticleSet& ps, const NeighborList& nl, std::size_t i, std::uint32_t first,
                                std::uint32_t last, double rc2, F&& f) {
  for_each_entry_in_segment(
      ps, nl, i, first, last, rc2,
      [&](std::uint32_t, std::uint32_t j, double dx, double dy, double r2) { f(j, dx, dy, r2); },
      [](std::uint32_t) {});
}

/// Every listed neighbour of i inside the support: the whole row. A fluid particle's
/// row is whole only on a list with full rows (walls' rows always are).
template <class F>
inline void for_each_in_support(const ParticleSet& ps, const NeighborList& nl, std::size_t i, double rc2, F&& f) {
  if (!nl.full_rows() && ps.phase[i] == Phase::fluid) half_row_misuse(i);
  for_each_in_segment(ps, nl, i, nl.begin(i), nl.end(i), rc2, static_cast<F&&>(f));
}

}  // namespace dmhs
