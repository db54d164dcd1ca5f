#include "scene/valve_spec.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dmhs {

void check_valve_spec(const ValveSpec& s) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("valve geometry: " + what); };
  const double Z = s.half_width, R = s.chamber_radius;
  if (!(Z > 0)) bad("geometry.half_width must be > 0");
  if (!(R > Z))
    bad(fmt::format("valve.chamber_radius = {:g} m must exceed geometry.half_width = {:g} m (the chamber must bulge "
                    "out of the channel); allowed ({:g}, 10] m",
                    R, Z, Z));
  if (!(s.length >= 2 * (R + Z)))
    bad(fmt::format("geometry.length = {:g} m: allowed >= 2 (valve.chamber_radius + geometry.half_width) = {:g} m, so "
                    "that a periodic image of the chamber is never the nearest wall",
                    s.length, 2 * (R + Z)));
  if (!(s.leaflet_thickness > 0 && s.leaflet_thickness < Z))
    bad(fmt::format("valve.leaflet_thickness = {:g} m: allowed (0, {:g}) m (below geometry.half_width)",
                    s.leaflet_thickness, Z));
  if (!(s.leaflet_length > 0)) bad(fmt::format("valve.leaflet_length = {:g} m: allowed > 0", s.leaflet_length));
  if (!(std::abs(s.opening_angle) <= 0.5 * std::numbers::pi))
    bad(fmt::format("valve.opening_angle = {:g} degrees: allowed [-90, 90] degrees",
                    s.opening_angle * 180 / std::numbers::pi));
  // Leaflet centre segments: root at the upstream junction (x_c - a, +-(Z - t/2)).
  const double h = 0.5 * s.leaflet_thickness, a = std::sqrt(R * R - Z * Z);
  const double tip_dx = -a + s.leaflet_length * std::cos(s.opening_angle);  // relative to the chamber centre
  const double tip_y = (Z - h) - s.leaflet_length * std::sin(s.opening_angle);  // upper leaflet
  if (std::hypot(tip_dx, tip_y) > R - h)
    bad(fmt::format("the leaflet tips must lie inside the chamber: valve.leaflet_length = {:g} m is too long for "
                    "valve.opening_angle = {:g} degrees",
                    s.leaflet_length, s.opening_angle * 180 / std::numbers::pi));
  if (tip_y - h < h) bad("valve.opening_angle closes the leaflets onto each other");
  if (!(s.root_fillet_radius >= 0 && s.root_fillet_radius <= 0.25 * (R - Z)))
    bad(fmt::format("valve.root_fillet_radius = {:g} m: allowed [0, {:g}] m (a quarter of chamber_radius - "
                    "half_width)",
                    s.root_fillet_radius, 0.25 * (R - Z)));
  if (s.root_fillet_radius > 0) {
    const double xf = std::sqrt((R - s.root_fillet_radius) * (R - s.root_fillet_radius) -
                                (Z + s.root_fillet_radius) * (Z + s.root_fillet_radius));
    if (a - xf > s.leaflet_length * std::cos(s.opening_angle))
      bad("valve.root_fillet_radius: the fillet reaches beyond the leaflet; allowed a smaller radius");
  }
}

}  // namespace dmhs
