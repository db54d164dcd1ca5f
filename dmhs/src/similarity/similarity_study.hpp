#pragma once
// The N_R similarity experiment (reference_cases/similarity/similarity.toml): a
// set of flexible-valve scenes in groups of equal N_R reached by different
// routes, run at one resolution level over the start-up and the analysed
// cycles, and compared in normalised form (trajectory_distance.hpp): the RMS
// distance between tip trajectories within each N_R group against the distance
// between groups, the effect of Lambda at equal N_R (route "Lambda"), and a
// factor 10 in N_R at equal Re. The result is what the runs show; the verdict
// states it with the numbers it rests on.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "similarity/trajectory_distance.hpp"

namespace dmhs::similarity {

struct StudyRun {
  std::string name, group, route;
  std::filesystem::path scene;  // absolute
};

struct StudyManifest {
  double startup_cycles = 1, cycles = 2;
  std::vector<std::pair<std::string, std::vector<std::string>>> levels;  // name -> --set overrides
  std::vector<StudyRun> runs;
  const std::vector<std::string>& level_sets(const std::string& level) const;  // throws naming the known levels
};

/// Reads DIR/similarity.toml; errors name the key.
StudyManifest read_manifest(const std::filesystem::path& dir);

struct StudyOptions {
  std::filesystem::path dir, out;
  std::string level = "coarse";
  std::vector<std::string> only;          // run names; empty = all
  std::optional<double> startup_cycles;   // override the manifest's
  std::optional<double> cycles;
  int threads = 0;
  bool quiet = false;
};

/// One member's outcome: its groups, and its normalised motion if it ran through.
struct StudyMember {
  StudyRun run;
  double reynolds = 0, n_f = 0, n_r = 0, lambda = 0, womersley = 0;
  std::string status;  // "ok", "reused", or the failure's diagnosis
  double wall_seconds = 0;
  std::optional<NormalisedMotion> motion;
};

/// Runs (or reuses: same resolved scene, finished) every selected run into
/// out/runs/NAME and returns the members; a run stopped by the stability guard is
/// kept with its diagnosis and left out of the comparison.
std::vector<StudyMember> run_study(const StudyOptions& opt, const StudyManifest& m);

/// The comparison: distance matrices, within/between statistics, Lambda and
/// factor-10 effects, the verdict. JSON, units in the keys.
nlohmann::json analyse_study(const std::vector<StudyMember>& members, const StudyOptions& opt,
                             const StudyManifest& m);

/// Normalised series of all members as CSV (name, group, route, tau, ...).
std::string motion_csv(const std::vector<StudyMember>& members);

}  // namespace dmhs::similarity
