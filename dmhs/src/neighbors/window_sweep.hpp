#pragma once
// The window sweep of a fluid particle's handled pairs (neighbors/neighbor_list.hpp,
// FLUID WINDOWS): the candidates j of particle i's two windows, eight consecutive
// particles at a time, with their separations (dx, dy) = r_i - r_j (periodic minimum
// image along x) and r2 = dx^2 + dy^2, and the lanes that are pairs of the term: fluid
// particles inside the support. A pair term's body loads its j operands for the eight
// lanes at once (core/simd_d8.hpp) and writes the j side back the same way; an octet
// without a pair is skipped. The lanes of one octet are distinct particles, so the
// j-side writes of a body never collide, and the strips of strip_sweep.hpp keep the
// threads apart as for the rows.
#include <cstdint>

#include "core/simd_d8.hpp"
#include "neighbors/neighbor_list.hpp"
#include "neighbors/pair_visitor.hpp"
#include "particles/particle_set.hpp"

namespace dmhs {

/// The two windows of fluid particle i and the geometry of their octets, for a pair
/// term's own loop (written out in the term, so that its sums stay in registers; the
/// term adds the pairs of i's first row segment too, NeighborList CUT PAIRS):
///   const WindowOctets win(ps, nl, i, rc2);
///   for (int w = 0; w < 2; ++w)
///     for (std::uint32_t j = win.first(w); j < win.last(w); j += 8) {
///       simd::Mask8 in; simd::D8 dx, dy, r2;
///       if (!win.octet(j, win.last(w), in, dx, dy, r2)) continue;  // no pair here
///       ...
///     }
// (Both members always inlined: out of line, in a loop whose body is short -- the
// diffusion stages' -- the call costs as much as the octet's arithmetic.)
class WindowOctets {
 public:
  [[gnu::always_inline]] WindowOctets(const ParticleSet& ps, const NeighborList& nl, std::uint32_t i, double rc2)
      : x_(ps.x.data()),
        y_(ps.y.data()),
        phase_(reinterpret_cast<const std::uint8_t*>(ps.phase.data())),
        xi_(ps.x[i]),
        yi_(ps.y[i]),
        L_(nl.length()),
        half_L_(0.5 * nl.length()),
        minus_half_L_(-0.5 * nl.length()),
        support2_(rc2),
        first_{i + 1, nl.window_next_begin(i)},
        last_{nl.window_same_end(i), nl.window_next_end(i)} {}
  std::uint32_t first(int w) const { return first_[w]; }
  std::uint32_t last(int w) const { return last_[w]; }
  /// The octet [j, j + 8) of a window that ends at `last`: (dx, dy) = r_i - r_j
  /// (periodic minimum image along x), r2 = dx^2 + dy^2, and in = the lanes that are
  /// fluid particles inside the support (lanes past `last` never are); false if none.
  [[gnu::always_inline]] bool octet(std::uint32_t j, std::uint32_t last, simd::Mask8& in, simd::D8& dx, simd::D8& dy, simd::D8& r2) const {
    using namespace simd;
    const Mask8 lanes = offsets(j, last, dx, dy, r2);
    in = static_cast<Mask8>(bytes_equal(lanes, phase_ + j, static_cast<std::uint8_t>(Phase::fluid)) & less(r2, support2_));
    return in != 0;
  }
  /// The same (dx, dy) and r2 without the pair test (a sweep that knows the octet's
  /// pairs: neighbors/window_weights.hpp); returns the lanes inside the window.
  [[gnu::always_inline]] simd::Mask8 offsets(std::uint32_t j, std::uint32_t last, simd::D8& dx, simd::D8& dy, simd::D8& r2) const {
    using namespace simd;
    const Mask8 lanes = first_lanes(last - j);
    dx = xi_ - load(lanes, x_ + j);
    dx = sub_where(greater(dx, half_L_), dx, L_);
    dx = add_where(less(dx, minus_half_L_), dx, L_);
    dy = yi_ - load(lanes, y_ + j);
    r2 = dx * dx + dy * dy;
    return lanes;
  }

 private:
  const double* x_;
  const double* y_;
  const std::uint8_t* phase_;
  simd::D8 xi_, yi_, L_, half_L_, minus_half_L_, support2_;
  std::uint32_t first_[2], last_[2];
};

/// f(j, dx, dy, r2) for every fluid particle j inside the support that fluid particle i
/// handles: through its windows when the list has them, and through the first segment of
/// its row (all of them without windows; with windows, the pairs of a particle next to a
/// cutting leaflet, NeighborList CUT PAIRS). One scalar loop, for the consumers outside
/// the hot terms (outputs, counts).
template <class F>
inline void for_each_handled_fluid(const ParticleSet& ps, const NeighborList& nl, std::uint32_t i, double rc2, F&& f) {
  if (!nl.has_windows()) {
    for_each_in_segment(ps, nl, i, nl.begin(i), nl.ahead_end(i), rc2, f);
    return;
  }
  for_each_in_segment(ps, nl, i, nl.begin(i), nl.window_row_end(i), rc2, f);
  const double L = nl.length(), half_L = 0.5 * L;
  auto run = [&](std::uint32_t j0, std::uint32_t j1) {
    for (std::uint32_t j = j0; j < j1; ++j) {
      if (ps.phase[j] != Phase::fluid) continue;
      double dx = ps.x[i] - ps.x[j];
      if (dx > half_L) dx -= L;
      else if (dx < -half_L) dx += L;
      const double dy = ps.y[i] - ps.y[j];
      const double r2 = dx * dx + dy * dy;
      if (r2 < rc2) f(j, dx, dy, r2);
    }
  };
  run(i + 1, nl.window_same_end(i));
  run(nl.window_next_begin(i), nl.window_next_end(i));
}

}  // namespace dmhs
