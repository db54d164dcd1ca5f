#pragma once
#include <string>

#include "scene/resolved_scene.hpp"
#include "scene/scene_reader.hpp"

inline dmhs::ResolvedScene load_scene(const std::string& name, const std::vector<std::string>& sets = {}) {
  return dmhs::resolve(dmhs::read_scene_file(std::string(DMHS_SCENES) + "/" + name, sets));
}
