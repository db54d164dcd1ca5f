#pragma once
// Stability maps (issue 8): where the particle method fails, and why.
//
// A map takes one scene and varies one or two of its numbers (any `--set` key:
// numerics.dt_factor, numerics.mach, resolution.particles_across,
// forcing.mean_velocity, membrane.flexural_rigidity, ...) over a grid. Every grid
// point is run with numerics.beyond_limits = true, so that the scene check lets the
// time step and the Mach number past their limits and the run itself shows what
// happens there. Each point is classified:
//   accurate    ran through, error <= the map's threshold;
//   inaccurate  ran through, error above it;
//   failed      stopped by the stability guard; the failure mode (leaflet blow-up,
//               density blow-up, wall penetration, NaN, fluid crossing a leaflet)
//               and the kind of likely cause come from its diagnosis;
//   refused     the scene check refused the point before anything ran (e.g. too
//               few particles across a leaflet); the message says which field.
// The error is
//   exact       the scene's exact-solution profile error (max relative L2 over the
//               reference times; channel scenes with [reference] exact = true);
//   reference   the leaflet tips' RMS distance over the run, over L, from the run at
//               the same x and the first y value (e.g. y = dt_factor from small to
//               large: a time-step convergence error); the reference point itself
//               is accurate by definition only when it ran through.
//   mesh        the relative L2 error of the velocity magnitude, averaged over the
//               map's window [t0, t1], against one point of an OpenFOAM map of the
//               manifest (`reference` = its name, `reference_x` = its x value,
//               default the last: the finest mesh level): a particle point through
//               the comparator (`dmhs compare`, window mode, first-order MLS onto the
//               reference's cells; written to the point's comparison/), a coarser
//               mesh level through compare/mesh_on_mesh.hpp (on its own cells). For
//               scenes without an exact solution (the fixed valve); the reference
//               point itself is left unmeasured.
//
// A map with solver = "openfoam" runs the scene's OpenFOAM case instead (e.g. over
// foam.max_courant with foam.fixed_time_step, foam.level and the velocity): the
// runner comes from the caller (the command line links the OpenFOAM side, this
// library does not); failed means diverged there, with the log's cause.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scene/resolved_scene.hpp"

namespace dmhs::stability {

struct MapAxis {
  std::string key;    // scene key, e.g. "numerics.dt_factor"
  std::string label;  // axis label with unit
  std::vector<double> values;
  bool integer = false;  // written as integers (resolution.particles_across)
};

struct MapSpec {
  std::string name, title, note;
  std::filesystem::path scene;     // absolute
  std::vector<std::string> sets;   // applied to every point before the axes
  MapAxis x;
  std::optional<MapAxis> y;
  std::string accuracy;            // "exact", "reference" or "mesh"
  // accuracy "mesh": the OpenFOAM map and x value of the reference case, and the
  // averaging window [s]
  std::string reference_map;
  double reference_x = 0;
  double window_t0 = 0, window_t1 = 0;
  double threshold = 0;            // error above this is "inaccurate"
  std::string solver = "dmhs";     // "dmhs" or "openfoam"
  std::string family;              // maps of one scene family (sweeps: both methods); default the name
  bool beyond_limits = true;       // particle points run with numerics.beyond_limits (sweeps: false)
};

struct MapManifest {
  std::vector<MapSpec> maps;
};

/// Reads a stability manifest (e.g. reference_cases/stability/stability.toml); errors
/// name the map and the key.
MapManifest read_map_manifest(const std::filesystem::path& file);

struct MapPoint {
  std::string map, name;
  double x = 0, y = 0;
  bool has_y = false;
  std::string outcome;   // accurate, inaccurate, failed, refused
  std::string mode;      // failure mode (failed) or ""
  std::string cause_tag; // kind of likely cause (failed) or ""
  std::string detail;    // diagnosis or refusal message
  double error = -1;     // < 0: not measured
  double failed_at_s = -1;
  double simulated_s = 0, wall_s = 0, dt_over_limit = 0, mach = 0;
  double courant_max = -1;  // OpenFOAM: the largest Courant number in the log
  double h = 0;             // resolution: particle spacing dx, or OpenFOAM core cell size [m]
  double cost = 0;          // particle-steps, or OpenFOAM cell-steps
  long long particles = 0;
  int chain_substeps = 0;
  bool reused = false;
};



/// Runs one OpenFOAM point of a map into dir (or reuses it) and fills the point's
/// outcome ("ran" or "failed" with mode and cause), error (when exact_error: against
/// the scene's exact solution), courant_max, wall_s, particles (cells), reused.
using FoamPointRunner =
    std::function<void(const ResolvedScene&, const std::filesystem::path& dir, MapPoint&, bool exact_error)>;

/// Accuracy "mesh": the relative L2 error of |u| of the finished point in point_dir
/// (a particle run, or an OpenFOAM case when foam_point) against the OpenFOAM case
/// reference_dir, both averaged over [t0, t1]. Throws std::runtime_error with the
/// reason it could not be measured.
using MeshErrorFn = std::function<double(const std::filesystem::path& point_dir, bool foam_point,
                                         const std::filesystem::path& reference_dir, double t0, double t1)>;

struct MapOptions {
  std::filesystem::path manifest, out;
  std::vector<std::string> only;  // map names; empty = all
  int threads = 0;
  bool quiet = false;
  FoamPointRunner foam;  // needed by maps with solver = "openfoam"
  MeshErrorFn mesh_error;  // needed by maps with accuracy = "mesh"
};

/// Runs (or reuses: same resolved scene, finished or failed) every point of the
/// selected maps into out/runs/MAP/POINT and classifies it.
std::vector<MapPoint> run_maps(const MapOptions& opt, const MapManifest& m);

/// All points and, per map, the counts per outcome and failure mode and a summary
/// in words (where the method fails, and the diagnoses' causes).
nlohmann::json maps_json(const std::vector<MapPoint>& points, const MapManifest& m);

}  // namespace dmhs::stability
