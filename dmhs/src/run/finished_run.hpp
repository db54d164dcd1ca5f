#pragma once
// Whether an output directory already holds a finished run of a resolved scene, so
// that studies (similarity sets, stability maps) reuse it instead of running again.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "scene/resolved_scene.hpp"

namespace dmhs {

/// Whole file as text ("" when it cannot be read).
std::string read_text_file(const std::filesystem::path& f);

/// dir's metrics.json when dir/scene.resolved.toml is rs as written by this dmhs and
/// the run's status is one of `accepted` (e.g. {"ok"}, or {"ok", "failed"} for a
/// study that keeps failures); nullopt otherwise.
std::optional<nlohmann::json> finished_run_metrics(const std::filesystem::path& dir, const ResolvedScene& rs,
                                                   std::initializer_list<const char*> accepted);

/// True when dir holds a checkpoint of the same resolved scene (a run to resume).
bool resumable_run(const std::filesystem::path& dir, const ResolvedScene& rs);

/// Where rs differs from the resolved scene of the run in dir, in words: up to
/// `most` input keys "section.key = <rs's value> (the run's: <its value>)", the
/// [derived] section left out (it follows from the inputs); "" when dir has no
/// scene.resolved.toml or only derived values differ.
std::string scene_differences(const std::filesystem::path& dir, const ResolvedScene& rs, int most = 4);

}  // namespace dmhs
