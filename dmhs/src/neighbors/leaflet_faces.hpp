#pragma once
// Thin leaflets have fluid on every side, so one ghost state per leaflet particle
// cannot serve them all: fluid below a leaflet must not feel the pressure
// extrapolated from the fluid above it. Every leaflet site therefore carries one
// particle per face (upper, lower, tip cap, root cap), and a fluid particle sees a
// leaflet only through the face nearest to it: the face of the region it lies in,
// in the leaflet's own frame (a along the centre line from the root, s across):
//   a > L: tip cap;  a < 0: root cap;  otherwise upper (s >= 0) or lower (s < 0).
// Each fluid particle thus sees every leaflet site exactly once, through one copy,
// and each copy extrapolates its ghost state only from the fluid of its face.
//
// A rigid leaflet's centre line is one straight segment. A flexible leaflet's is
// the polyline of its bead chain (membrane/leaflet_coupling.hpp), updated as the
// leaflet bends; "nearest face" is then taken from the nearest segment: beyond the
// last segment's end the tip, before the first segment's start the root, otherwise
// the side of the nearest segment (left of root-to-tip: upper). A flexible leaflet
// may be thinner than the kernel support, so fluid on one side could see fluid on
// the other through it: with `cut_through` set, two fluid particles whose joining
// segment crosses the centre line are not neighbours (neighbors/neighbor_list.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace dmhs {

enum class LeafletFace : int { upper = 0, lower = 1, tip = 2, root = 3 };

struct LeafletFrame {
  double x0 = 0, y0 = 0;  // root of the centre segment [m]
  double ex = 1, ey = 0;  // unit vector from root to tip
  double length = 0;      // centre-segment length L [m]
  // Curved centre line (flexible leaflets): points from the root (first) to the tip
  // (last), x unwrapped (continuous along the line); empty for a straight leaflet.
  std::vector<double> px, py;
  bool cut_through = false;  // fluid-fluid pairs across the centre line are cut
  // Bounding box of the centre line [m] (curved lines; set by set_centre_line).
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  // The chord from the first point to the last (unit vector cx, cy, length chord [m])
  // and the band half-width around it that holds the whole line [m]: every point of
  // the line is within `band` of the chord segment (the distance to a segment is
  // convex, so its largest value on a polyline is at a vertex), hence a point at
  // distance D from the chord is at least D - band from the line.
  double cx = 1, cy = 0, chord = 0, band = 0;

  /// Make the frame curved with the given centre line (at least two points).
  void set_centre_line(std::vector<double> x, std::vector<double> y) {
    px = std::move(x);
    py = std::move(y);
    xmin = *std::min_element(px.begin(), px.end());
    xmax = *std::max_element(px.begin(), px.end());
    ymin = *std::min_element(py.begin(), py.end());
    ymax = *std::max_element(py.begin(), py.end());
    chord = std::hypot(px.back() - px[0], py.back() - py[0]);
    cx = chord > 0 ? (px.back() - px[0]) / chord : 1.0;
    cy = chord > 0 ? (py.back() - py[0]) / chord : 0.0;
    band = 0;
    for (std::size_t k = 0; k < px.size(); ++k) band = std::max(band, distance_to_chord(px[k], py[k]));
  }
  /// Distance from (x, y) (x unwrapped next to the line) to the chord segment [m].
  double distance_to_chord(double x, double y) const {
    const double qx = x - px[0], qy = y - py[0];
    const double a = std::clamp(qx * cx + qy * cy, 0.0, chord);
    return std::hypot(qx - a * cx, qy - a * cy);
  }
};

/// A straight (rigid) leaflet's frame.
inline LeafletFrame straight_leaflet_frame(double x0, double y0, double ex, double ey, double length,
                                           bool cut_through = true) {
  LeafletFrame f;
  f.x0 = x0;
  f.y0 = y0;
  f.ex = ex;
  f.ey = ey;
  f.length = length;
  f.cut_through = cut_through;
  return f;
}

/// Face code stored per particle (ParticleSet::face): 0 for anything that is not a
/// leaflet copy, else 1 + 4 k + face for leaflet k.
inline double leaflet_face_code(int leaflet, LeafletFace f) { return 1.0 + 4.0 * leaflet + static_cast<int>(f); }

/// x - x_ref under the periodic minimum image.
inline double periodic_dx(double x, double x_ref, double period) {
  double dx = x - x_ref;
  if (dx > 0.5 * period) dx -= period;
  else if (dx < -0.5 * period) dx += period;
  return dx;
}

/// Nearest point of a curved centre line to (x, y) (already unwrapped next to the
/// line): segment index, unclamped parameter t along it (0 at its start, 1 at its
/// end), squared distance to the clamped nearest point, and the side (cross product
/// of the segment direction and the offset; >= 0: left).
struct CentreLinePoint {
  std::size_t segment = 0;
  double t = 0, distance2 = std::numeric_limits<double>::infinity(), side = 0;
};

inline CentreLinePoint nearest_on_centre_line(const LeafletFrame& f, double x, double y) {
  // The first segment (in order from the root) of the smallest squared distance, in
  // two passes over blocks of segments: the distances alone (a loop without a branch,
  // which the compiler vectorises, divisions included), then the first smallest; t and
  // the side of that segment only. The same arithmetic per segment as one pass that
  // keeps the best as it goes, so the same answer bit for bit, in about half the time
  // with AVX-512 (a 40-segment line: 90 -> 50 ns per point).
  CentreLinePoint best;
  const std::size_t segments = f.px.size() - 1;
  const double* const px = f.px.data();
  const double* const py = f.py.data();
  constexpr std::size_t kBlock = 64;
  double d2[kBlock];
  for (std::size_t k0 = 0; k0 < segments; k0 += kBlock) {
    const std::size_t m = std::min(kBlock, segments - k0);
    for (std::size_t q = 0; q < m; ++q) {
      const std::size_t k = k0 + q;
      const double sx = px[k + 1] - px[k], sy = py[k + 1] - py[k];
      const double qx = x - px[k], qy = y - py[k];
      const double t = (qx * sx + qy * sy) / (sx * sx + sy * sy);
      const double tc = std::min(std::max(t, 0.0), 1.0);
      const double rx = qx - tc * sx, ry = qy - tc * sy;
      d2[q] = rx * rx + ry * ry;
    }
    for (std::size_t q = 0; q < m; ++q)
      if (d2[q] < best.distance2) {
        best.distance2 = d2[q];
        best.segment = k0 + q;
      }
  }
  if (best.distance2 < std::numeric_limits<double>::infinity()) {
    const std::size_t k = best.segment;
    const double sx = px[k + 1] - px[k], sy = py[k + 1] - py[k];
    const double qx = x - px[k], qy = y - py[k];
    best.t = (qx * sx + qy * sy) / (sx * sx + sy * sy);
    best.side = sx * qy - sy * qx;
  }
  // Nearest to an inner vertex (the end of one segment, the start of the next): the
  // side from the vertex's own tangent, the mean of the two segment directions (either
  // segment alone gives the wrong side for points on the outside of a kink).
  const std::size_t last = f.px.size() - 2;
  std::size_t v = f.px.size();  // the vertex, if any
  if (best.t >= 1 && best.segment < last) v = best.segment + 1;
  else if (best.t <= 0 && best.segment > 0) v = best.segment;
  if (v < f.px.size()) {
    const double ax = f.px[v] - f.px[v - 1], ay = f.py[v] - f.py[v - 1];
    const double bx = f.px[v + 1] - f.px[v], by = f.py[v + 1] - f.py[v];
    const double la = std::hypot(ax, ay), lb = std::hypot(bx, by);
    const double tx = ax / la + bx / lb, ty = ay / la + by / lb;
    best.side = tx * (y - f.py[v]) - ty * (x - f.px[v]);
  }
  return best;
}

/// The face of a curved centre line `frame` that its nearest point c belongs to.
inline LeafletFace face_at(const LeafletFrame& frame, const CentreLinePoint& c) {
  if (c.segment + 2 == frame.px.size() && c.t > 1) return LeafletFace::tip;
  if (c.segment == 0 && c.t < 0) return LeafletFace::root;
  return c.side >= 0 ? LeafletFace::upper : LeafletFace::lower;
}

/// The face of `frame` nearest to the point (x, y); `period` is the periodic length
/// along x (minimum image).
inline LeafletFace nearest_leaflet_face(const LeafletFrame& frame, double x, double y, double period) {
  if (!frame.px.empty()) {
    const double ux = frame.px[0] + periodic_dx(x, frame.px[0], period);
    return face_at(frame, nearest_on_centre_line(frame, ux, y));
  }
  const double dx = periodic_dx(x, frame.x0, period);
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

/// Bounding box [x0, x1] x [y0, y1] of a frame's centre line (the polyline's, x as the
/// frame has it: unwrapped along the line; or the straight centre segment's) [m].
struct CentreLineBox {
  double x0, x1, y0, y1;
};
inline CentreLineBox centre_line_box(const LeafletFrame& f) {
  if (!f.px.empty()) return {f.xmin, f.xmax, f.ymin, f.ymax};
  const double tx = f.x0 + f.length * f.ex, ty = f.y0 + f.length * f.ey;
  return {std::min(f.x0, tx), std::max(f.x0, tx), std::min(f.y0, ty), std::max(f.y0, ty)};
}

/// False only if the point (x, y) is farther than `reach` from every point of the
/// centre line of `frame` (x under the periodic minimum image): then no segment from
/// it shorter than `reach` crosses the line (a crossing point lies on the segment and
/// on the line). Curved lines: the line lies within `band` of its chord segment, so a
/// point farther than band + reach from the chord is out of reach. The test is
/// conservative (it may say true for a point just out of reach).
inline bool may_reach_centre_line(const LeafletFrame& f, double x, double y, double reach, double period) {
  const bool curved = !f.px.empty();
  const double rx = curved ? f.px[0] : f.x0, ry = curved ? f.py[0] : f.y0;
  const double ux = curved ? f.cx : f.ex, uy = curved ? f.cy : f.ey, len = curved ? f.chord : f.length;
  const double qx = periodic_dx(x, rx, period), qy = y - ry;
  const double a = std::clamp(qx * ux + qy * uy, 0.0, len);
  const double mx = qx - a * ux, my = qy - a * uy;
  const double r = ((curved ? f.band : 0.0) + reach) * (1.0 + 1e-9) + 1e-12;
  return mx * mx + my * my <= r * r;
}

/// True if the segment from (xa, ya) to (xb, yb) (xb unwrapped next to xa) crosses
/// the centre line of `frame` (the polyline, or the straight centre segment).
inline bool crosses_centre_line(const LeafletFrame& f, double xa, double ya, double xb, double yb, double period) {
  const bool curved = !f.px.empty();
  const double rx = curved ? f.px[0] : f.x0;
  const double ux = rx + periodic_dx(xa, rx, period);
  xb += ux - xa;
  xa = ux;
  const auto [bx0, bx1, by0, by1] = centre_line_box(f);
  const double lox = std::min(xa, xb), hix = std::max(xa, xb), loy = std::min(ya, yb), hiy = std::max(ya, yb);
  if (hix < bx0 || lox > bx1 || hiy < by0 || loy > by1) return false;
  const double dx = xb - xa, dy = yb - ya;
  if (curved) {
    // The line lies within `band` of its chord segment (LeafletFrame), the segment from a
    // to b within |ab|/2 of its midpoint m: it cannot cross the line if m is farther than
    // band + |ab|/2 from the chord -- most pairs in the bounding box of an inclined
    // leaflet, which then skip the scan of its segments (the neighbour build's cut test).
    const double qx = 0.5 * (xa + xb) - f.px[0], qy = 0.5 * (ya + yb) - f.py[0];
    const double a = std::clamp(qx * f.cx + qy * f.cy, 0.0, f.chord);
    const double mx = qx - a * f.cx, my = qy - a * f.cy;
    const double reach = (f.band + 0.5 * std::sqrt(dx * dx + dy * dy)) * (1.0 + 1e-9) + 1e-12;
    if (mx * mx + my * my > reach * reach) return false;
  }
  // Solve a + u d = p + v e for u, v in [0, 1] (segment p -> p + e of the centre line);
  // a centre-line segment whose bounding box is apart from the pair's cannot cross it
  // (most of a polyline's segments: no division for them).
  auto crosses = [&](double px, double py, double ex, double ey) {
    if (std::max(px, px + ex) < lox || std::min(px, px + ex) > hix || std::max(py, py + ey) < loy ||
        std::min(py, py + ey) > hiy)
      return false;
    const double den = dx * ey - dy * ex;
    if (den == 0) return false;
    const double qx = px - xa, qy = py - ya;
    const double u = (qx * ey - qy * ex) / den, v = (qx * dy - qy * dx) / den;
    return u >= 0 && u <= 1 && v >= 0 && v <= 1;
  };
  if (!curved) return crosses(f.x0, f.y0, f.length * f.ex, f.length * f.ey);
  for (std::size_t k = 0; k + 1 < f.px.size(); ++k)
    if (crosses(f.px[k], f.py[k], f.px[k + 1] - f.px[k], f.py[k + 1] - f.py[k])) return true;
  return false;
}

}  // namespace dmhs
