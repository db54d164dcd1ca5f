#pragma once
// Run a resolved scene to its end time: snapshots, probes, exact-solution errors,
// stability guard, progress, checkpoints. With an empty output directory nothing
// is written (library use and unit tests).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "integrator/stability_guard.hpp"
#include "io/probe_table.hpp"
#include "scene/resolved_scene.hpp"

namespace dmhs {

struct RunOptions {
  std::filesystem::path out_dir;  // empty: write nothing
  bool quiet = true;
  bool resume = false;            // continue from out_dir/checkpoint.bin
  int threads = 0;                // 0: scene's run.threads, then the OpenMP default
  double stop_at = 1e300;         // stop at the first step boundary at or after this time [s], checkpointed
};

struct RunResult {
  bool ok = true;
  std::optional<Diagnosis> failure;
  nlohmann::json metrics;
  ProbeTable probes;
};

RunResult run_scene(const ResolvedScene& rs, const RunOptions& opt);

}  // namespace dmhs
