#pragma once
// One comparison of a particle run against an OpenFOAM case on the mesh's cells:
//  1. time matching: `time` (the snapshot and the written mesh time nearest T, each
//     within the tolerance), `window` (every snapshot and every mesh time in
//     [t0, t1], each side averaged over its own samples), `phase` (every sample at
//     phase phi of a cycle of period P, within the tolerance, over all cycles in
//     [t0, t1]: phase averages of a pulsatile flow) or `steady` (the run's
//     mean_fields.vtp, or its snapshots inside its averaging window, against the
//     case's fieldAverage means);
//  2. the particle fields (velocity, pressure, shear stress) interpolated onto the
//     cell centroids (interpolation.hpp; a cell counts as covered only if it is covered
//     at every sample);
//  3. error norms (metrics.hpp) of |u|, u, v, shear stress and pressure (each side
//     less its own area-weighted mean over the covered cells: the pressure levels are
//     arbitrary on both sides) over the regions of regions.hpp;
//  4. the interpolation error alone: two exact fields sampled at the particle
//     positions and interpolated by both methods onto the same cells;
//  5. the reference's uncertainty from its grid-convergence file, when given.
// Writes comparison.json and comparison.vtu (both fields and their difference on the
// mesh) into `out`, each atomically, only after everything has been computed.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "compare/interpolation.hpp"

namespace dmhs::compare {

struct CompareOptions {
  std::filesystem::path particles, mesh, out;
  enum class Mode { time, window, phase, steady } mode = Mode::window;
  double t0 = 0, t1 = 0;          // window [t0, t1], or the time t0 [s]
  double period = 0, phase = 0;   // mode phase: cycle period [s] and phase in [0, 1)
  double time_tolerance = 1e-3;   // mode time: largest |t_sample - t0| accepted [s]
  Method method = Method::shepard;
  double support = 0;             // interpolation support [m]; 0: the run's kernel support
  std::filesystem::path reference_gci;  // optional grid-convergence JSON of the mesh study
  bool overwrite = false;
  // mode steady: the particle side from the snapshots inside the run's averaging
  // window (metrics.json valve.averaging) instead of mean_fields.vtp, whose means are
  // Shepard-sampled at fixed points during the run (zeroth order: biased next to
  // walls, and interpolated a second time here).
  bool steady_snapshots = false;
};

/// Run the comparison; returns what comparison.json holds. Throws std::runtime_error
/// with the reason (missing file, no sample in the window, mismatched domains).
nlohmann::json run_comparison(const CompareOptions& opt);

}  // namespace dmhs::compare
