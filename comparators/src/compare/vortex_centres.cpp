#include "compare/vortex_centres.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace dmhs::compare {

namespace {

double segment_distance(double x, double y, double ax, double ay, double ex, double ey, double len) {
  const double s = std::clamp((x - ax) * ex + (y - ay) * ey, 0.0, len);
  return std::hypot(x - ax - s * ex, y - ay - s * ey);
}

}  // namespace

nlohmann::json vortex_centres(const ParticleRunInfo& info, const Samples& cells, const std::vector<double>& pu,
                              const std::vector<double>& pv, const std::vector<double>& mu,
                              const std::vector<double>& mv) {
  std::vector<double> pmag(pu.size()), mmag(mu.size());
  for (std::size_t i = 0; i < pu.size(); ++i) pmag[i] = std::hypot(pu[i], pv[i]), mmag[i] = std::hypot(mu[i], mv[i]);
  if (!info.valve) return nullptr;
  const double Z = info.half_width, R = info.chamber_radius, t = info.leaflet_thickness;
  const double xc = 0.5 * info.length, a = std::sqrt(R * R - Z * Z);
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, side] : {std::pair<const char*, double>{"upper", 1.0}, {"lower", -1.0}}) {
    const double rx = xc - a, ry = side * (Z - 0.5 * t);
    const double ex = std::cos(info.opening_angle), ey = -side * std::sin(info.opening_angle);
    auto interior = [&](std::size_t i) {
      const double x = cells.x[i], y = cells.y[i];
      return side * y > Z + t && std::hypot(x - xc, y) < R - t &&
             segment_distance(x, y, rx, ry, ex, ey, info.leaflet_length) > 1.5 * t;
    };
    // Candidate centres in the cap; ring cells also in the channel next to it (a
    // vortex sitting a leaflet thickness above the channel line turns partly in the
    // channel's shear layer).
    std::vector<std::size_t> cap, near;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (side * cells.y[i] > Z && std::hypot(cells.x[i] - xc, cells.y[i]) < R) cap.push_back(i);
      if (side * cells.y[i] > Z - 8 * t && std::abs(cells.x[i] - xc) < R + 8 * t) near.push_back(i);
    }
    struct Best {
      std::size_t cell;
      double swirl;
    };
    auto centre = [&](const std::vector<double>& vx, const std::vector<double>& vy, const std::vector<double>& mag) {
      Best best{cells.size(), 0.0};
      for (const std::size_t c : cap) {
        if (!interior(c) || std::isnan(mag[c])) continue;
        // Rings r0 < r < 2 r0 (r0 = t, 2t, 4t: a compact forming vortex or the large,
        // sheared recirculation of the steady cap) in four quadrants: mean tangential
        // velocity and mean speed of each.
        for (const double r0 : {t, 2 * t, 4 * t}) {
          double wq[4] = {0, 0, 0, 0}, uq[4] = {0, 0, 0, 0};
          int nq[4] = {0, 0, 0, 0};
          for (const std::size_t k : near) {
            const double dx = cells.x[k] - cells.x[c], dy = cells.y[k] - cells.y[c], r = std::hypot(dx, dy);
            if (r <= r0 || r >= 2 * r0 || std::isnan(mag[k])) continue;
            const int q = (dx >= 0 ? 0 : 1) + (dy >= 0 ? 0 : 2);
            wq[q] += (dx * vy[k] - dy * vx[k]) / r;
            uq[q] += mag[k];
            ++nq[q];
          }
          double score = 1e300, sign = 0, ring_speed = 0;
          bool rotating = true;
          for (int q = 0; q < 4 && rotating; ++q) {
            if (nq[q] < 2) {
              rotating = false;
              break;
            }
            const double w = wq[q] / nq[q], u = uq[q] / nq[q];
            if (sign == 0) sign = w > 0 ? 1 : -1;
            rotating = w * sign > 0.7 * u;  // every quadrant turns the same way, mostly tangentially
            score = std::min(score, std::abs(w));
            ring_speed += 0.25 * u;
          }
          if (rotating && mag[c] < 0.5 * ring_speed && score > std::abs(best.swirl)) best = {c, sign * score};
        }
      }
      return best;
    };
    const Best bp = centre(pu, pv, pmag), bm = centre(mu, mv, mmag);
    if (bp.cell == cells.size() || bm.cell == cells.size()) {
      out[name] = nullptr;
      continue;
    }
    out[name] = {{"particles_m", {cells.x[bp.cell], cells.y[bp.cell]}},
                 {"particles_swirl_m_per_s", bp.swirl},
                 {"mesh_m", {cells.x[bm.cell], cells.y[bm.cell]}},
                 {"mesh_swirl_m_per_s", bm.swirl},
                 {"distance_m", std::hypot(cells.x[bp.cell] - cells.x[bm.cell], cells.y[bp.cell] - cells.y[bm.cell])}};
  }
  return out;
}

}  // namespace dmhs::compare
