#pragma once
// Binary checkpoint of a run: particle state, time, controller state, output
// bookkeeping and recorded series, so `dmhs run --resume` continues where the
// run stopped. Written atomically; tied to the resolved scene by a fingerprint.
#include <array>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "particles/particle_set.hpp"

namespace dmhs {

struct CheckpointData {
  std::string scene_fingerprint;
  double time = 0;
  long long step = 0;
  std::array<double, 2> forcing_state{};
  long long next_snapshot = 0, next_reference = 0;
  double next_probe_time = 0, next_checkpoint_time = 0;
  std::vector<std::string> probe_columns;
  std::vector<std::vector<double>> probe_rows;
  std::vector<std::pair<double, std::string>> pvd_entries;
  std::string records_json;  // serialized per-time reference records
  ParticleSet particles;
  std::vector<double> leaflet_state;  // flexible leaflets' beads (membrane/leaflet_coupling.hpp); empty otherwise
};

void write_checkpoint(const std::filesystem::path& path, const CheckpointData& c);
CheckpointData read_checkpoint(const std::filesystem::path& path);

}  // namespace dmhs
