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

/// body(j, in, dx, dy, r2) for each octet [j, j + 8) of fluid particle i's windows
/// that holds a pair (in: its lanes; lanes past a window's end are never in).
template <class Body>
inline void for_each_window_octet(const ParticleSet& ps, const NeighborList& nl, std::uint32_t i, double rc2,
                                  Body&& body) {
  using namespace simd;
  const double* x = ps.x.data();
  const double* y = ps.y.data();
  const auto* phase = reinterpret_cast<const std::uint8_t*>(ps.phase.data());
  constexpr auto fluid = static_cast<std::uint8_t>(Phase::fluid);
  const double length = nl.length();
  const D8 xi(x[i]), yi(y[i]), L(length), half_L(0.5 * length), minus_half_L(-0.5 * length), support2(rc2);
  auto run = [&](std::uint32_t j0, std::uint32_t j1) {
    for (std::uint32_t j = j0; j < j1; j += 8) {
      const Mask8 lanes = first_lanes(j1 - j);
      D8 dx = xi - load(lanes, x + j);
      dx = sub_where(greater(dx, half_L), dx, L);
      dx = add_where(less(dx, minus_half_L), dx, L);
      const D8 dy = yi - load(lanes, y + j);
      const D8 r2 = dx * dx + dy * dy;
      const Mask8 in = static_cast<Mask8>(bytes_equal(lanes, phase + j, fluid) & less(r2, support2));
      if (in) body(j, in, dx, dy, r2);
    }
  };
  run(i + 1, nl.window_same_end(i));
  run(nl.window_next_begin(i), nl.window_next_end(i));
}

/// f(j, dx, dy, r2) for every fluid particle j inside the support that fluid particle i
/// handles: through its windows when the list has them (the rows may then hold no fluid
/// pairs), else through the first segment of its row. One scalar loop, for the
/// consumers outside the hot terms (outputs, counts).
template <class F>
inline void for_each_handled_fluid(const ParticleSet& ps, const NeighborList& nl, std::uint32_t i, double rc2, F&& f) {
  if (!nl.has_windows()) {
    for_each_in_segment(ps, nl, i, nl.begin(i), nl.ahead_end(i), rc2, f);
    return;
  }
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
