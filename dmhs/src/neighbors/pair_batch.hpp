#pragma once
// Batched pair loops: the in-support neighbours of one particle, gathered from a row
// segment into small contiguous arrays, so that a term's pair arithmetic (sqrt,
// kernel, normalisation, the pair terms) runs as a plain loop over the batch that
// the compiler vectorises, and only the sums onto the particles stay scalar.
//
// A term that uses it works in three phases per batch:
//   1. gather (here): j, the periodic offset (dx, dy) = r_i - r_j and r2, for the
//      listed neighbours inside the support (r2 < rc2), in row order;
//   2. compute: one loop over the batch writing each pair's contributions into
//      local arrays (no sums across pairs: vectorisable, and each pair's
//      arithmetic is exactly that of the scalar loop);
//   3. accumulate: the contributions added onto i and j in row order.
// So every sum is formed in the same order and from the same operands as the
// scalar for_each_in_segment loop (neighbors/pair_visitor.hpp): the results are the
// same bit for bit (with floating-point contraction off, see CMakeLists.txt).
#include <cstdint>

#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"

namespace dmhs {

/// Up to `capacity` in-support pairs (i, j) of one particle, in row order. The
/// arrays are filled up to padded() (a multiple of `lanes`) with harmless entries
/// (j = i, offset 0, r2 = rc2), so that a compute loop can run over whole vectors
/// and skip the scalar remainder; only [0, size) is accumulated.
struct PairBatch {
  static constexpr int capacity = 32;
  static constexpr int lanes = 8;  // doubles per AVX-512 register
  int size = 0;
  int padded() const { return (size + lanes - 1) / lanes * lanes; }
  alignas(64) std::uint32_t j[capacity + lanes];
  alignas(64) double dx[capacity + lanes];
  alignas(64) double dy[capacity + lanes];
  alignas(64) double r2[capacity + lanes];
};

/// f(batch) for successive batches of the in-support neighbours of particle i in
/// [first, last) of its row (see for_each_in_segment for the offsets).
template <class F>
inline void for_each_batch_in_segment(const ParticleSet& ps, const NeighborList& nl, std::size_t i,
                                      std::uint32_t first, std::uint32_t last, double rc2, PairBatch& b, F&& f) {
  const std::uint32_t* nbr = nl.neighbors().data();
  const double* x = ps.x.data();
  const double* y = ps.y.data();
  const double L = nl.length(), halfL = 0.5 * L;
  const double xi = x[i], yi = y[i];
  for (std::uint32_t k0 = first; k0 < last; k0 += PairBatch::capacity) {
    const std::uint32_t k1 = last - k0 < PairBatch::capacity ? last : k0 + PairBatch::capacity;
    int c = 0;
    for (std::uint32_t k = k0; k < k1; ++k) {
      // Every listed pair is written; the slot is kept (c advances) only inside the support.
      const std::uint32_t j = nbr[k];
      double dx = xi - x[j];
      if (dx > halfL) dx -= L;
      else if (dx < -halfL) dx += L;
      const double dy = yi - y[j];
      const double r2 = dx * dx + dy * dy;
      b.j[c] = j;
      b.dx[c] = dx;
      b.dy[c] = dy;
      b.r2[c] = r2;
      c += r2 < rc2 ? 1 : 0;
    }
    b.size = c;
    for (int p = c; p < b.padded(); ++p) {
      b.j[p] = static_cast<std::uint32_t>(i);
      b.dx[p] = b.dy[p] = 0.0;
      b.r2[p] = rc2;
    }
    if (c > 0) f(static_cast<const PairBatch&>(b));
  }
}

}  // namespace dmhs
