#include "run/finished_run.hpp"

#include <fstream>
#include <sstream>

namespace dmhs {

namespace fs = std::filesystem;

std::string read_text_file(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

namespace {
bool same_scene(const fs::path& dir, const ResolvedScene& rs) {
  return fs::exists(dir / "scene.resolved.toml") && read_text_file(dir / "scene.resolved.toml") == resolved_scene_toml(rs);
}
}  // namespace

std::optional<nlohmann::json> finished_run_metrics(const fs::path& dir, const ResolvedScene& rs,
                                                   std::initializer_list<const char*> accepted) {
  if (!fs::exists(dir / "metrics.json") || !same_scene(dir, rs)) return std::nullopt;
  try {
    auto j = nlohmann::json::parse(read_text_file(dir / "metrics.json"));
    const std::string status = j.value("status", "");
    for (const char* a : accepted)
      if (status == a) return j;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

bool resumable_run(const fs::path& dir, const ResolvedScene& rs) {
  return fs::exists(dir / "checkpoint.bin") && same_scene(dir, rs);
}

}  // namespace dmhs
