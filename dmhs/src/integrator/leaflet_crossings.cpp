#include "integrator/leaflet_crossings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dmhs {

namespace {

/// Where a particle stands with respect to one leaflet: squared distance from the
/// centre line, nearest face, and (computed on demand) the arc position a of the
/// nearest centre-line point from the root. A curved line is scanned once for all
/// three; points farther than `reach` from its bounding box are rejected first
/// (distance infinity).
struct LeafletPlace {
  double distance2 = std::numeric_limits<double>::infinity();
  LeafletFace face = LeafletFace::upper;
  CentreLinePoint nearest;  // curved lines only
};

LeafletPlace place_of(const LeafletFrame& f, double x, double y, double period, double reach) {
  LeafletPlace p;
  if (!f.px.empty()) {
    const double ux = f.px[0] + periodic_dx(x, f.px[0], period);
    if (ux < f.xmin - reach || ux > f.xmax + reach || y < f.ymin - reach || y > f.ymax + reach) return p;
    // Farther than reach from the line for certain (LeafletFrame::band; the margin
    // keeps every particle the full scan would find within reach): most of the
    // particles inside the bounding box of an inclined leaflet.
    if (f.distance_to_chord(ux, y) - f.band > reach * (1.0 + 1e-9)) return p;
    p.nearest = nearest_on_centre_line(f, ux, y);
    p.distance2 = p.nearest.distance2;
    p.face = face_at(f, p.nearest);
    return p;
  }
  const double dx = periodic_dx(x, f.x0, period), dy = y - f.y0;
  const double a = std::clamp(dx * f.ex + dy * f.ey, 0.0, f.length);
  const double rx = dx - a * f.ex, ry = dy - a * f.ey;
  p.distance2 = rx * rx + ry * ry;
  p.face = nearest_leaflet_face(f, x, y, period);
  return p;
}

/// Arc position a (from the root along the centre line) of the point nearest to (x, y).
double arc_position(const LeafletFrame& f, const LeafletPlace& p, double x, double y, double period) {
  if (f.px.empty()) return periodic_dx(x, f.x0, period) * f.ex + (y - f.y0) * f.ey;
  const CentreLinePoint& c = p.nearest;
  double a = 0;
  for (std::size_t k = 0; k < c.segment; ++k) a += std::hypot(f.px[k + 1] - f.px[k], f.py[k + 1] - f.py[k]);
  const double len = std::hypot(f.px[c.segment + 1] - f.px[c.segment], f.py[c.segment + 1] - f.py[c.segment]);
  return a + std::clamp(c.t, 0.0, 1.0) * len;
}

}  // namespace

long long LeafletCrossings::update(const ParticleSet& ps, const std::vector<LeafletFrame>& frames, double t) {
  std::int32_t max_id = 0;
  const std::size_t count = ps.size();
#pragma omp parallel for schedule(static) reduction(max : max_id)
  for (std::size_t i = 0; i < count; ++i) max_id = std::max(max_id, ps.id[i]);
  side_.resize(frames.size());
  for (auto& s : side_)
    if (s.size() < static_cast<std::size_t>(max_id) + 1) s.resize(static_cast<std::size_t>(max_id) + 1, -1);
  long long found = 0;
  const std::size_t n = ps.size();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const LeafletFrame& f = frames[k];
    auto& side = side_[k];
    const double reach = std::sqrt(reach2_);
    long long found_k = 0;
    std::size_t first_at = n;
    // (Chunks dealt round the threads: the particles near a leaflet, whose place costs
    // a scan of its centre line, lie in one index range of the cell-sorted set.)
#pragma omp parallel for schedule(static, 256) reduction(+ : found_k) reduction(min : first_at)
    for (std::size_t i = 0; i < n; ++i) {
      if (ps.phase[i] != Phase::fluid) continue;
      auto& s = side[static_cast<std::size_t>(ps.id[i])];
      const LeafletPlace place = place_of(f, ps.x[i], ps.y[i], period_, reach);
      const double d2 = place.distance2;
      if (d2 > reach2_) {
        if (s != -1) s = -1;  // (stored only on a change: the table is shared by the threads)
        continue;
      }
      const auto face = static_cast<std::int8_t>(place.face);
      constexpr auto upper = static_cast<std::int8_t>(LeafletFace::upper), lower = static_cast<std::int8_t>(LeafletFace::lower);
      const bool plate = face == upper || face == lower;
      const double d = std::sqrt(d2);
      const bool inside = plate && d < h_;
      // Depth behind the nearest surface: a face (h - d) or the root face (a).
      const bool deep = inside && std::min(h_ - d, arc_position(f, place, ps.x[i], ps.y[i], period_)) > tolerance_;
      const bool through = deep || (!inside && ((s == upper && face == lower) || (s == lower && face == upper)));
      if (through) {
        ++found_k;
        first_at = std::min(first_at, i);
      }
      if (!inside) s = face;
    }
    if (found_k && !first_) first_ = LeafletCrossing{ps.id[first_at], static_cast<int>(k), ps.x[first_at], ps.y[first_at], t};
    found += found_k;
  }
  total_ += found;
  return found;
}

}  // namespace dmhs
