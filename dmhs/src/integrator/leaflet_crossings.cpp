#include "integrator/leaflet_crossings.hpp"

#include "core/thread_share.hpp"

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
    // Farther than reach from the line for certain (LeafletFrame::band, squared: no
    // hypot; the margin keeps every particle the full scan would find within reach):
    // most of the particles inside the bounding box of an inclined leaflet.
    if (!may_reach_centre_line(f, ux, y, reach, period)) return p;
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

long long LeafletCrossings::update(const ParticleSet& ps, const std::vector<LeafletFrame>& frames, double t,
                                   const NeighborList* cells) {
  const std::size_t n = ps.size();
  const std::uint32_t now = ++updates_, previous = now - 1;
  side_.resize(frames.size());
  const double reach = std::sqrt(reach2_);
  long long found = 0;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const LeafletFrame& f = frames[k];
    // The particles to look at: those the cells show may be within reach of the
    // frame's box, else all.
    ranges_.clear();
    const CentreLineBox box = centre_line_box(f);  // widened by the reach below
    if (!cells || !cells->sorted_for(ps) ||
        !cells->fluid_ranges_in_box(box.x0 - reach, box.x1 + reach, box.y0 - reach, box.y1 + reach, ranges_)) {
      ranges_.clear();
      ranges_.emplace_back(0, static_cast<std::uint32_t>(n));
    }
    std::size_t count = 0;
    for (const auto& r : ranges_) count += r.second - r.first;
    auto& side = side_[k];
    long long found_k = 0;
    std::size_t first_at = n;
#pragma omp parallel reduction(+ : found_k) reduction(min : first_at)
    {
      // Each thread takes an equal contiguous share of the listed particles (positions
      // [begin, end) of the ranges laid end to end); the table grows to the largest id
      // any thread meets before any thread uses it.
      const ThreadShare share = thread_share(count);
      std::int32_t max_id = -1;
      auto for_share = [&](auto&& visit) {
        std::size_t at = 0;
        for (const auto& r : ranges_) {
          const std::size_t size = r.second - r.first;
          const std::size_t lo = std::max(share.begin, at), hi = std::min(share.end, at + size);
          for (std::size_t q = lo; q < hi; ++q) visit(r.first + (q - at));
          at += size;
          if (at >= share.end) break;
        }
      };
      for_share([&](std::size_t i) {
        if (ps.phase[i] == Phase::fluid) max_id = std::max(max_id, ps.id[i]);
      });
#pragma omp critical(dmhs_leaflet_crossings)
      if (side.size() < static_cast<std::size_t>(max_id) + 1) side.resize(static_cast<std::size_t>(max_id) + 1);
#pragma omp barrier
      for_share([&](std::size_t i) {
        if (ps.phase[i] != Phase::fluid) return;
        const LeafletPlace place = place_of(f, ps.x[i], ps.y[i], period_, reach);
        const double d2 = place.distance2;
        if (d2 > reach2_) return;  // far: its entry ages (see the header)
        Side& entry = side[static_cast<std::size_t>(ps.id[i])];
        const std::int8_t s = entry.update == previous ? entry.face : std::int8_t{-1};  // (new entries: -1)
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
        entry.face = inside ? s : face;  // inside the plate it keeps the side it came from
        entry.update = now;
      });
    }
    if (found_k && !first_) first_ = LeafletCrossing{ps.id[first_at], static_cast<int>(k), ps.x[first_at], ps.y[first_at], t};
    found += found_k;
  }
  total_ += found;
  return found;
}

}  // namespace dmhs
