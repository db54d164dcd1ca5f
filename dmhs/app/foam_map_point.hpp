#pragma once
// One OpenFOAM point of a stability map (stability/stability_map.hpp): generate the
// scene's case, run pimpleFoam, and measure the last written velocity field against
// the exact plane-Poiseuille profile. Lives with the command line, which links both
// the particle library and the OpenFOAM side.
#include "stability/stability_map.hpp"

namespace dmhs::app {

/// The runner `dmhs stability` hands to run_maps.
void run_foam_map_point(const ResolvedScene& rs, const std::filesystem::path& dir, stability::MapPoint& p);

}  // namespace dmhs::app
