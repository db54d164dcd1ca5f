#include "run/finished_run.hpp"

#include <fmt/format.h>

#include <fstream>
#include <map>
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

namespace {
// "section.key" -> value text of a resolved scene's lines "key = value" (as written by
// resolved_scene_toml: one key per line under [section] headers), [derived] left out.
std::map<std::string, std::string> input_values(const std::string& toml) {
  std::map<std::string, std::string> v;
  std::istringstream in(toml);
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    const auto eq = line.find(" = ");
    if (eq == std::string::npos || section == "derived") continue;
    v[section + "." + line.substr(0, eq)] = line.substr(eq + 3);
  }
  return v;
}
}  // namespace

std::string scene_differences(const fs::path& dir, const ResolvedScene& rs, int most) {
  if (!fs::exists(dir / "scene.resolved.toml")) return "";
  const auto run = input_values(read_text_file(dir / "scene.resolved.toml"));
  const auto here = input_values(resolved_scene_toml(rs));
  // A number as its shortest exact form (the file writes 17 digits: 0.10000000000000001 -> 0.1).
  auto shown = [](const std::string& v) {
    std::size_t used = 0;
    try {
      const double d = std::stod(v, &used);
      if (used == v.size()) return fmt::format("{}", d);
    } catch (const std::exception&) {
    }
    return v;
  };
  std::string out;
  int count = 0;
  auto add = [&](const std::string& key, const std::string& now, const std::string& then) {
    if (count++ < most)
      out += fmt::format("{}{} = {} (the run's: {})", out.empty() ? "" : "; ", key, shown(now), shown(then));
  };
  for (const auto& [key, value] : here) {
    const auto it = run.find(key);
    if (it == run.end()) add(key, value, "not set");
    else if (it->second != value) add(key, value, it->second);
  }
  for (const auto& [key, value] : run)
    if (!here.count(key)) add(key, "not set", value);
  if (count > most) out += fmt::format("; and {} more", count - most);
  return out;
}

}  // namespace dmhs
