#pragma once
// Readers of the files the two solvers write (the comparator never links either):
//  * dmhs run directory: particles.pvd (time -> snapshots/particles_NNNNN.vtp),
//    snapshot point data velocity, density, pressure, shear_stress, mass, phase
//    (only phase 0, the fluid, is kept; weight = mass / density), mean_fields.vtp
//    (time averages at the initial fluid sites; weight dx^2), scene.resolved.toml
//    (spacing, support, periodic length, density, valve dimensions);
//  * OpenFOAM case converted by `dmhs foam run`: dmhs_case.json, VTK/<case>.vtm.series
//    (time -> VTK/<case>_<index>/internal.vtu), cell data U, p (kinematic, times the
//    density on reading), shear_stress [Pa] and the fieldAverage means.
// Errors (missing file, missing array) name the file and what is missing.
#include <filesystem>
#include <string>
#include <vector>

#include "compare/samples.hpp"

namespace dmhs::compare {

struct TimedFile {
  double time = 0;  // [s]
  std::filesystem::path file;
};

/// The particle run's geometry and numerics as resolved (scene.resolved.toml).
struct ParticleRunInfo {
  double dx = 0, support = 0, length = 0, density = 0;  // [m], [m], [m], [kg/m^3]
  bool valve = false;
  double half_width = 0, chamber_radius = 0, leaflet_length = 0, leaflet_thickness = 0;  // [m]
  double opening_angle = 0;  // [rad]
};

ParticleRunInfo read_particle_run_info(const std::filesystem::path& run_dir);

/// Snapshots of a run (particles.pvd), in time order.
std::vector<TimedFile> read_particle_series(const std::filesystem::path& run_dir);

/// Fluid particles of one snapshot: fields "velocity" (2), "pressure", "shear_stress",
/// and "wall_viscous_force" (2, the walls' viscous force on the particle [N/m]) when
/// the snapshot has it.
Samples read_particle_snapshot(const std::filesystem::path& vtp);

/// mean_fields.vtp of a run: fields "velocity" (2, the mean), "pressure", "shear_stress"
/// (means), "velocity_rms" (2); weight dx^2 each.
Samples read_particle_mean_fields(const std::filesystem::path& vtp, double dx);

/// Written times of an OpenFOAM case (VTK/*.vtm.series), in time order, as the
/// internal.vtu of each.
std::vector<TimedFile> read_foam_series(const std::filesystem::path& case_dir);

/// Density and periodic length of an OpenFOAM case (dmhs_case.json).
struct FoamCaseInfo {
  double density = 0, length = 0;
  double average_start = 0;  // start of the fieldAverage window [s]
  int level = -1;
  long long cells = 0;
  std::string boundary;  // "matched" (periodic ends) or "paper" (inlet and outlet)
  double x_min = 0, x_max = 0;  // the mesh's extent along the channel [m]
};
FoamCaseInfo read_foam_case_info(const std::filesystem::path& case_dir);

/// Cells of one internal.vtu (hexahedra and wedges of the one-cell-thick 2D mesh):
/// centroid and area of the cell's x-y polygon; fields "velocity" (2), "pressure" [Pa],
/// "shear_stress" [Pa], and where present "mean_velocity" (2), "mean_pressure",
/// "mean_shear_stress".
Samples read_foam_cells(const std::filesystem::path& vtu, double density);

/// Faces of one boundary patch (internal.vtu's folder / boundary / PATCH.vtp): the
/// face centre in the x-y plane, weight = the face's length in that plane [m], fields
/// "wall_shear_stress" (|wallShearStress| times the density [Pa]) and "normal" (2, the
/// face's unit normal in the x-y plane, sign as written: orient it before use).
Samples read_foam_patch(const std::filesystem::path& vtp, double density);

}  // namespace dmhs::compare
