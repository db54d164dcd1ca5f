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
  // Leaflet centre segments: the outer face starts at the upstream junction
  // (x_c - a, +-Z), root centre (x_c - a - h sin theta, +-(Z - h cos theta)).
  const double h = 0.5 * s.leaflet_thickness, a = std::sqrt(R * R - Z * Z);
  const double tip_dx = -a - h * std::sin(s.opening_angle) +
                        s.leaflet_length * std::cos(s.opening_angle);  // relative to the chamber centre
  const double tip_y = (Z - h * std::cos(s.opening_angle)) - s.leaflet_length * std::sin(s.opening_angle);  // upper
  if (std::hypot(tip_dx, tip_y) > R - h)
    bad(fmt::format("the leaflet tips must lie inside the chamber: valve.leaflet_length = {:g} m is too long for "
                    "valve.opening_angle = {:g} degrees",
                    s.leaflet_length, s.opening_angle * 180 / std::numbers::pi));
  if (tip_y - h < h) bad("valve.opening_angle closes the leaflets onto each other");
  if (!(s.root_fillet_radius >= 0 && s.root_fillet_radius <= 0.25 * (R - Z)))
    bad(fmt::format("valve.root_fillet_radius = {:g} m: allowed [0, {:g}] m (a quarter of chamber_radius - "
                    "half_width)",
                    s.root_fillet_radius, 0.25 * (R - Z)));
  // The fillet fills the acute corner (54 degrees in the paper's valve) between a
  // leaflet lying along the wall and the chamber arc; it is built tangent to the
  // wall line, so it fits only that leaflet. An inclined leaflet (theta > 0) opens
  // that corner by theta (90 degrees at theta = 35.5 for the paper's valve).
  if (s.root_fillet_radius > 0 && s.opening_angle != 0)
    bad(fmt::format("valve.root_fillet_radius = {:g} m with valve.opening_angle = {:g} degrees: the fillet fits only "
                    "leaflets along the wall (opening_angle = 0); allowed root_fillet_radius = 0 here",
                    s.root_fillet_radius, s.opening_angle * 180 / std::numbers::pi));
  if (s.root_fillet_radius > 0) {
    const double xf = std::sqrt((R - s.root_fillet_radius) * (R - s.root_fillet_radius) -
                                (Z + s.root_fillet_radius) * (Z + s.root_fillet_radius));
    if (a - xf > s.leaflet_length * std::cos(s.opening_angle))
      bad("valve.root_fillet_radius: the fillet reaches beyond the leaflet; allowed a smaller radius");
  }
}

}  // namespace dmhs
