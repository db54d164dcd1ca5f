#pragma once
// `dmhs geometry`: the scene's boundary curves (for the mesh generator and for
// plots) and a picture of the particle set-up, written into one directory:
//   boundary_curves.json  curves as point lists [m] (read by openfoam_cases/)
//   boundary_curves.vtp   the same polylines for ParaView
//   setup_particles.vtp   the initial particle set (after the set-up relaxation)
//   setup.svg             picture: fluid, wall and leaflet particles over the curves
//   setup.json            particle counts and the lattice quality next to curved walls
#include <filesystem>

#include "scene/resolved_scene.hpp"

namespace dmhs {

void export_geometry(const ResolvedScene& rs, const std::filesystem::path& dir);

}  // namespace dmhs
