#include "compare/regions.hpp"

#include <algorithm>
#include <cmath>

namespace dmhs::compare {

std::vector<std::pair<std::string, double>> valve_stations(const ParticleRunInfo& info) {
  if (!info.valve) return {};
  const double Z = info.half_width, R = info.chamber_radius, xc = 0.5 * info.length, a = std::sqrt(R * R - Z * Z);
  return {{"upstream", xc - a - Z},
          {"leaflet_tip", xc - a + info.leaflet_length * std::cos(info.opening_angle)},
          {"chamber_centre", xc},
          {"downstream", xc + a + Z}};
}

std::vector<Region> valve_regions(const ParticleRunInfo& info, const std::vector<double>& x,
                                  const std::vector<double>& y, const std::vector<double>& area) {
  const std::size_t n = x.size();
  std::vector<Region> r{{"fluid", std::vector<char>(n, 1)}};
  if (!info.valve) return r;
  const double Z = info.half_width, R = info.chamber_radius, t = info.leaflet_thickness;
  const double xc = 0.5 * info.length, a = std::sqrt(R * R - Z * Z);
  Region chamber{"chamber", std::vector<char>(n, 0)}, band{"near_leaflet", std::vector<char>(n, 0)},
      channel{"channel", std::vector<char>(n, 0)};
  for (std::size_t i = 0; i < n; ++i) {
    chamber.mask[i] = std::abs(y[i]) > Z && std::hypot(x[i] - xc, y[i]) < R;
    channel.mask[i] = std::abs(x[i] - xc) > a;
    for (const double side : {1.0, -1.0}) {
      const double rx = xc - a, ry = side * (Z - 0.5 * t);
      const double ex = std::cos(info.opening_angle), ey = -side * std::sin(info.opening_angle);
      const double s = std::clamp((x[i] - rx) * ex + (y[i] - ry) * ey, 0.0, info.leaflet_length);
      if (std::hypot(x[i] - rx - s * ex, y[i] - ry - s * ey) < 1.5 * t) band.mask[i] = 1;
    }
  }
  r.push_back(std::move(chamber));
  r.push_back(std::move(band));
  r.push_back(std::move(channel));
  for (const auto& [name, xs] : valve_stations(info)) {
    Region st{"station_" + name, std::vector<char>(n, 0)};
    for (std::size_t i = 0; i < n; ++i) st.mask[i] = std::abs(x[i] - xs) < 0.5 * std::sqrt(area[i]);
    r.push_back(std::move(st));
  }
  return r;
}

}  // namespace dmhs::compare
