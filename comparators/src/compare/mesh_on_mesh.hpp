#pragma once
// One OpenFOAM case against a finer case of the same scene (a mesh level against the
// reference level of a speed-against-accuracy sweep), both averaged over the same
// window [t0, t1]:
//  * the coarse side is its own cell values (what the solver computes), time-averaged
//    over its written times in the window, at its cell centroids;
//  * the fine side is its time-averaged velocity at its mesh points (OpenFOAM's own
//    cell-to-point interpolation, which puts the boundary values on the walls),
//    interpolated linearly within its cells (vtkProbeFilter) at the coarse centroids
//    in the fine mesh's mid-plane: a transfer error O(h_fine^2), below the coarse
//    level's own O(h_coarse^2) by (h_fine / h_coarse)^2;
//  * the norms (metrics.hpp) are area-weighted over the coarse cells, so that, like
//    the particle comparison on the reference's cells, they approximate integrals
//    over the fluid region. Coarse centroids outside the fine mesh (a curved wall
//    drawn with other facets) are skipped and counted.
#include <filesystem>

#include "compare/metrics.hpp"

namespace dmhs::compare {

struct MeshOnMesh {
  ErrorNorms speed, u, v;       // |u|, u_x, u_y of the coarse case against the fine one
  std::size_t coarse_samples = 0, fine_samples = 0;  // written times used on each side
  std::size_t cells = 0, cells_outside = 0;          // coarse cells, and those outside the fine mesh
};

/// Throws std::runtime_error naming the file or the mismatch (no sample in the window,
/// different periodic lengths, missing point velocity).
MeshOnMesh compare_mesh_on_mesh(const std::filesystem::path& coarse_case, const std::filesystem::path& fine_case,
                                double t0, double t1);

}  // namespace dmhs::compare
