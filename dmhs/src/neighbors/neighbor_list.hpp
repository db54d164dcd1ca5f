#pragma once
// Verlet neighbour list in compressed-row form, built from a periodic cell grid,
// with a skin so it can be reused for many steps. Fluid particles list every
// neighbour (fluid and wall); wall particles list only fluid neighbours (all the
// wall condition needs). Lists are full (each pair appears from both sides) so
// that each particle accumulates only its own sums: no races, and results that
// do not depend on the number of threads. A leaflet copy and a fluid particle are
// neighbours only if the copy's face is the one nearest to the fluid particle
// (neighbors/leaflet_faces.hpp); two fluid particles on opposite sides of a flexible
// leaflet's centre line are not neighbours (frames with cut_through).
#include <cstdint>
#include <vector>

#include "neighbors/cell_grid.hpp"
#include "neighbors/leaflet_faces.hpp"
#include "particles/particle_set.hpp"

namespace dmhs {

class NeighborList {
 public:
  NeighborList(double length, double y_min, double y_max, double radius, double skin,
               std::vector<LeafletFrame> leaflets = {});

  /// Replace the leaflet frames (flexible leaflets move); used from the next build.
  void set_leaflets(std::vector<LeafletFrame> leaflets);
  const std::vector<LeafletFrame>& leaflets() const { return leaflets_; }

  /// Permutation that sorts particles by cell (stable, so deterministic).
  std::vector<std::uint32_t> cell_order(const ParticleSet& ps) const;
  /// Build the list for the current positions and remember them for the skin test.
  void build(const ParticleSet& ps);
  /// True once some pair's distance may have changed by more than the skin since the
  /// last build (2 max_k |d_k - s| > skin, displacements d_k about their common centre s).
  bool needs_rebuild(const ParticleSet& ps) const;

  std::uint32_t begin(std::size_t i) const { return offsets_[i]; }
  std::uint32_t end(std::size_t i) const { return offsets_[i + 1]; }
  const std::vector<std::uint32_t>& neighbors() const { return nbr_; }
  std::size_t pairs() const { return nbr_.size(); }
  long long builds() const { return builds_; }
  double length() const { return grid_.length; }

 private:
  CellGrid grid_;
  double search_radius_, skin_;
  std::vector<std::uint32_t> offsets_, nbr_, cell_start_, cell_items_, counts_;
  std::vector<double> x0_, y0_;
  std::vector<std::vector<std::uint32_t>> thread_lists_;  // build buffers of threads 1.., kept between builds
  std::vector<LeafletFrame> leaflets_;
  bool cut_through_ = false;  // some frame cuts fluid-fluid pairs
  long long builds_ = 0;
};

}  // namespace dmhs
