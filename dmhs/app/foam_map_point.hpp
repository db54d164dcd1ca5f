#pragma once
// One OpenFOAM point of a stability map (stability/stability_map.hpp): generate the
// scene's case, run pimpleFoam, and (accuracy "exact") measure the velocity field at
// the scene's reference times against the exact channel solution. Lives with the command line, which links both
// the particle library and the OpenFOAM side.
#include "stability/stability_map.hpp"

namespace dmhs::app {

/// The runner `dmhs stability` hands to run_maps.
void run_foam_map_point(const ResolvedScene& rs, const std::filesystem::path& dir, stability::MapPoint& p,
                        bool exact_error);

/// Accuracy "mesh" of a map point (stability::MeshErrorFn): a particle run through the
/// comparator (window mode, MLS; comparison/ in the run's folder), an OpenFOAM case
/// through compare_mesh_on_mesh; the relative L2 error of |u| over the fluid.
double mesh_map_point_error(const std::filesystem::path& point_dir, bool foam_point,
                            const std::filesystem::path& reference_dir, double t0, double t1);

}  // namespace dmhs::app
