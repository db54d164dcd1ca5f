#pragma once
// Named sub-regions of the valve scene for the error metrics, from the resolved
// scene's dimensions (the comparator reads them from scene.resolved.toml):
//   fluid         every point;
//   chamber       the sinus caps, |y| > Z inside the chamber circle;
//   near_leaflet  within one leaflet thickness of either leaflet's surface
//                 (distance to the leaflet's centre segment < 1.5 t);
//   channel       the straight channel outside the chamber, |x - x_c| > sqrt(R^2 - Z^2);
//   station_*     profile stations, the cells a vertical line crosses (centroid within
//                 half a cell width, sqrt(area)/2, of it): upstream (one half-width
//                 before the chamber), leaflet_tip, chamber_centre, downstream (one
//                 half-width after the chamber).
// The chamber is centred at x_c = Lx / 2; leaflet k is rooted at
// (x_c - sqrt(R^2 - Z^2), +-(Z - t/2)) and points downstream, turned towards the
// axis by the opening angle (geometry/valve_geometry.cpp, which the comparator
// does not link: the formulas are restated here and tested on the same points).
#include <string>
#include <vector>

#include "compare/readers.hpp"

namespace dmhs::compare {

struct Region {
  std::string name;
  std::vector<char> mask;
};

/// The regions above on the cells (x, y, area); only "fluid" for a plain channel.
std::vector<Region> valve_regions(const ParticleRunInfo& info, const std::vector<double>& x,
                                  const std::vector<double>& y, const std::vector<double>& area);

/// x of the profile stations [m], in the order above.
std::vector<std::pair<std::string, double>> valve_stations(const ParticleRunInfo& info);

}  // namespace dmhs::compare
