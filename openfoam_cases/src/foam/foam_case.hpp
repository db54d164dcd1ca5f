#pragma once
// `dmhs foam generate` and `dmhs foam run`: an OpenFOAM case made from the very scene
// the particle run reads (same resolved periodic length, geometry, fluid, forcing and
// initial state), meshed with gmsh from the shared boundary loop, run with pimpleFoam.
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "foam/gmsh_geo.hpp"
#include "scene/resolved_scene.hpp"

namespace dmhs::foam {

/// Cell sizes of mesh level L (each level halves every size):
///   h_core = Z / (6 2^L), h_wall = h_core / 3 within Z / 3 of the walls and leaflets,
///   h_tip = h_core / 6 within 2 t of the leaflet tips.
MeshSizes mesh_sizes(const ResolvedScene& rs, int level);

struct GenerateOptions {
  std::filesystem::path out;
  std::optional<int> level;        // overrides foam.level
  std::optional<double> end_time;  // overrides foam.end_time / run.end_time [s]
  bool overwrite = false;
  // Start from the last written time of another case of the same scene and
  // boundary set-up (a coarser level, mapped with mapFields) instead of the scene's
  // initial state: for steady references at fine levels, where settling from the
  // scene's start would take hours. Transient comparisons need the scene's start.
  std::optional<std::filesystem::path> initial_from;
};

/// Writes the complete case into opt.out (mesh through gmsh + gmshToFoam, checkMesh,
/// dictionaries, initial fields, dmhs_case.json). Throws std::runtime_error naming
/// the failing step (and its log) or the unsupported scene setting.
nlohmann::json generate_case(const ResolvedScene& rs, const GenerateOptions& opt);

struct RunCaseOptions {
  std::filesystem::path dir;
  int np = 1;  // > 1: decomposePar + mpirun -np K
  // Only redo the post-processing of a finished run (VTK conversion when missing,
  // shear stress, statistics, steadiness) from its log and postProcessing files.
  bool post_only = false;
  // > 0: continue the run (one averaging window at a time, the time average restarting
  // at each continuation) until the average began after the flow was statistically
  // steady by the particle side's test, at most to this time [s].
  double until_steady = 0;
};

/// Runs pimpleFoam on a generated case (and continues it with until_steady) and
/// converts the results to VTK. The log is
/// checked for a crash, NaN, diverging residuals and Courant numbers above the
/// limit; a failed run keeps the case, writes FAILED (the cause) and status.json
/// {"status": "failed", "cause": ...}. Returns the status object.
nlohmann::json run_case(const RunCaseOptions& opt);

}  // namespace dmhs::foam
