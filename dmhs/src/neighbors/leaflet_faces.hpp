#pragma once
// Thin leaflets have fluid on every side, so one ghost state per leaflet particle
// cannot serve them all: fluid below a leaflet must not feel the pressure
// extrapolated from the fluid above it. Every leaflet site therefore carries one
// particle per face (upper, lower, tip cap, root cap), and a fluid particle sees a
// leaflet only through the face nearest to it: the face of the region it lies in,
// in the leaflet's own frame (a along the centre segment from the root, s across):
//   a > L: tip cap;  a < 0: root cap;  otherwise upper (s >= 0) or lower (s < 0).
// Each fluid particle thus sees every leaflet site exactly once, through one copy,
// and each copy extrapolates its ghost state only from the fluid of its face.
#include <cmath>
#include <vector>

namespace dmhs {

enum class LeafletFace : int { upper = 0, lower = 1, tip = 2, root = 3 };

struct LeafletFrame {
  double x0 = 0, y0 = 0;  // root of the centre segment [m]
  double ex = 1, ey = 0;  // unit vector from root to tip
  double length = 0;      // centre-segment length L [m]
};

/// Face code stored per particle (ParticleSet::face): 0 for anything that is not a
/// leaflet copy, else 1 + 4 k + face for leaflet k.
inline double leaflet_face_code(int leaflet, LeafletFace f) { return 1.0 + 4.0 * leaflet + static_cast<int>(f); }

/// The face of `frame` nearest to the point (x, y); `period` is the periodic length
/// along x (minimum image).
inline LeafletFace nearest_leaflet_face(const LeafletFrame& frame, double x, double y, double period) {
  double dx = x - frame.x0;
  if (dx > 0.5 * period) dx -= period;
  else if (dx < -0.5 * period) dx += period;
  const double dy = y - frame.y0;
  const double a = dx * frame.ex + dy * frame.ey, s = -dx * frame.ey + dy * frame.ex;
  if (a > frame.length) return LeafletFace::tip;
  if (a < 0) return LeafletFace::root;
  return s >= 0 ? LeafletFace::upper : LeafletFace::lower;
}

/// True if a fluid particle at (x, y) sees the leaflet copy with face code `code`.
inline bool sees_leaflet_copy(const std::vector<LeafletFrame>& frames, double code, double x, double y,
                              double period) {
  const int c = static_cast<int>(code) - 1;
  return static_cast<int>(nearest_leaflet_face(frames[static_cast<std::size_t>(c / 4)], x, y, period)) == c % 4;
}

}  // namespace dmhs
