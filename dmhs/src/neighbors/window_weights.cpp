#include "neighbors/window_weights.hpp"

#include <cstdlib>
#include <new>

namespace dmhs {

void WindowWeights::FreeAligned::operator()(double* p) const { std::free(p); }

void WindowWeights::lay_out(const ParticleSet& ps, const NeighborList& nl) {
  fresh_ = false;
  const std::size_t n = ps.size();
  if (laid_out_for_ == nl.builds() && laid_out_n_ == n) return;
  // octets of a window [first, last): ceil((last - first) / 8), the sweeps' trip count
  auto octets_in = [](std::uint32_t first, std::uint32_t last) { return (last - first + 7u) / 8u; };
  octet_begin_.resize(n + 1);
  std::uint32_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    octet_begin_[i] = k;
    if (ps.phase[i] != Phase::fluid) continue;
    k += octets_in(static_cast<std::uint32_t>(i) + 1, nl.window_same_end(i)) +
         octets_in(nl.window_next_begin(i), nl.window_next_end(i));
  }
  octet_begin_[n] = k;
  octets_ = k;
  if (octets_ > capacity_) {
    // 1/16 more than asked, so that the buffers seldom grow as the windows do.
    capacity_ = octets_ + octets_ / 16;
    weights_.reset();
    masks_.reset();
    void* w = std::aligned_alloc(64, 64 * capacity_);  // (a size that is a multiple of the alignment)
    if (!w) throw std::bad_alloc();
    weights_.reset(static_cast<double*>(w));
    masks_.reset(new std::uint8_t[capacity_]);
  }
  laid_out_for_ = nl.builds();
  laid_out_n_ = n;
}

}  // namespace dmhs
