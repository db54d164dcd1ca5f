#pragma once
// The kernel weights of the fluid windows' octets (neighbors/window_sweep.hpp), kept
// from the sweep that computes them for the sweeps that follow it over the same
// positions. Within a step the density stage's continuity sweep, the Runge-Kutta-
// Legendre stages of its density diffusion and the force stage's momentum sweep all
// visit the same octets of the same windows at the same positions (nothing moves
// between the drift and the closing kick), and each formed every octet's
//   F0_ij = W'(r_ij) / r_ij   (sqrt, kernel; zero in the lanes that are not pairs)
// and its lane mask again. Here the first sweep leaves them, octet by octet in window
// order, for the others: a diffusion stage then needs neither the positions nor a
// square root, the momentum sweep no square root and no kernel, and both skip an octet
// without a pair before touching its particles. Same values, so the same results bit
// for bit.
//
// Memory: 8 doubles and a mask byte per window octet (~2.3-2.7 octets per fluid
// particle: ~150-175 B per particle) and 4 B per particle of octet offsets. The
// continuity term keeps the weights only where the diffusion stages read them again
// (where they are worth their memory); without stages (issue 8's benchmark channel and
// its 200 B per particle) nothing is allocated.
//
// (No SIMD types here: this header is included by code built with and without the
// SIMD flags; a mask is the byte simd::Mask8 is.)
//
// Validity is the owner's business (integrator/simulation.cpp): it calls expire()
// before a density stage and after a force stage, so that a reader sees fresh() only
// between a writer's sweep and the next move of the particles.
#include <cstdint>
#include <memory>
#include <vector>

#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"

namespace dmhs {

class WindowWeights {
 public:
  /// Lay out the octets of the list's windows (again if the list was rebuilt or the set
  /// changed size since the last layout) and forget any weights held. A writer calls
  /// it, from one thread, before its sweep.
  void lay_out(const ParticleSet& ps, const NeighborList& nl);
  /// The octets of fluid particle i's windows begin at octet first_octet(i): window 0's
  /// ceil((same_end - i - 1) / 8), then window 1's ceil((next_end - next_begin) / 8), in
  /// the order the sweeps visit them (none for other particles).
  std::uint32_t first_octet(std::uint32_t i) const { return octet_begin_[i]; }
  /// Octet k's eight weights F0 (lanes outside its mask are 0) and its lane mask.
  double* weights(std::uint32_t k) { return weights_.get() + 8 * std::size_t{k}; }
  const double* weights(std::uint32_t k) const { return weights_.get() + 8 * std::size_t{k}; }
  std::uint8_t& mask(std::uint32_t k) { return masks_[k]; }
  std::uint8_t mask(std::uint32_t k) const { return masks_[k]; }
  /// The writer's sweep is complete: the weights hold for the list's current build and
  /// the current positions.
  void written() { fresh_ = true; }
  /// The particles (may) have moved.
  void expire() { fresh_ = false; }
  /// Written since the last expire() and for the list's current build.
  bool fresh(const NeighborList& nl) const { return fresh_ && laid_out_for_ == nl.builds(); }
  std::size_t octets() const { return octets_; }

 private:
  std::vector<std::uint32_t> octet_begin_;  // per particle, and the total at the end
  struct FreeAligned {
    void operator()(double* p) const;
  };
  // 8 per octet, each octet one 64-byte line (allocated without initialisation)
  std::unique_ptr<double[], FreeAligned> weights_;
  std::unique_ptr<std::uint8_t[]> masks_;   // 1 per octet (simd::Mask8)
  std::size_t capacity_ = 0, octets_ = 0;   // octets allocated / laid out
  long long laid_out_for_ = -1;             // NeighborList::builds() of the layout
  std::size_t laid_out_n_ = 0;
  bool fresh_ = false;
};

}  // namespace dmhs
