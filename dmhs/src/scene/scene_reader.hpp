#pragma once
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace toml {
inline namespace v3 {
class table;
}
}  // namespace toml

namespace dmhs {

/// Parse a scene file, apply `section.key=value` overrides, and validate every key.
/// Throws SceneError naming the key and its allowed range on any problem.
Scene read_scene_file(const std::string& path, const std::vector<std::string>& overrides = {});
Scene read_scene_string(const std::string& text, const std::vector<std::string>& overrides = {},
                        const std::string& source_name = "<string>");

/// Apply one `section.key=value` override to a parsed table (value parsed as TOML,
/// falling back to a string).
void apply_override(toml::table& root, const std::string& assignment);

}  // namespace dmhs
