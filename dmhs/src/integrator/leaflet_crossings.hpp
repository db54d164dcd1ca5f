#pragma once
// Watch for fluid particles crossing a leaflet. Every step, each fluid particle
// within one kernel support of a leaflet's centre line is classified by the face
// nearest to it (neighbors/leaflet_faces.hpp: upper, lower, tip, root); a particle
// that goes from the upper to the lower face or back without passing round the tip
// or the root has gone through the leaflet: a crossing. The classification is kept
// per particle identity, so re-sorting does not disturb it; a particle farther than
// a support from the line forgets its side (it can only come back round an end).
// A particle inside the plate (closer to the centre line than the half-thickness h,
// between root and tip) keeps the side it came from: one grazing the root face at
// mid-height flips the sign of s without going anywhere. One more than `tolerance`
// behind its nearest surface (a face, or the root face) has gone into the leaflet,
// which counts as a crossing as well (the stability guard's rule for walls: a
// quarter spacing behind the surface).
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "neighbors/leaflet_faces.hpp"
#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"

namespace dmhs {

struct LeafletCrossing {
  std::int32_t id = 0;   // fluid particle
  int leaflet = 0;
  double x = 0, y = 0;   // where it was found on the other side [m]
  double time = 0;       // [s]
};

class LeafletCrossings {
 public:
  LeafletCrossings(double period, double reach, double half_thickness, double tolerance)
      : period_(period), reach2_(reach * reach), h_(half_thickness), tolerance_(tolerance) {}
  /// Classify every fluid particle against `frames` at time t; returns the number of
  /// new crossings (the first is kept for the diagnosis). With `cells`, a neighbour
  /// list built for ps (sorted by cell, every fluid motion since reported:
  /// NeighborList::fluid_ranges_in_box), only the particles that may lie within reach
  /// of a leaflet's bounding box are looked at -- the same classification, since every
  /// other particle is far (-1) -- instead of the whole set once per leaflet.
  long long update(const ParticleSet& ps, const std::vector<LeafletFrame>& frames, double t,
                   const NeighborList* cells = nullptr);
  long long total() const { return total_; }
  const std::optional<LeafletCrossing>& first() const { return first_; }

 private:
  double period_, reach2_, h_, tolerance_;
  // Per leaflet, per id: the side (LeafletFace) the particle was last classified on and
  // the update that did it. A side counts only when written by the update just before
  // (the particle was within reach then); otherwise it is far (-1). So a particle gone
  // out of reach needs no write (nor a visit): its entry is simply older.
  struct Side {
    std::uint32_t update = 0;
    std::int8_t face = -1;
  };
  std::vector<std::vector<Side>> side_;
  std::uint32_t updates_ = 0;  // updates so far (the first is number 1)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ranges_;  // the index ranges to look at
  long long total_ = 0;
  std::optional<LeafletCrossing> first_;
};

}  // namespace dmhs
