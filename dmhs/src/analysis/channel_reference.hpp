#pragma once
// The exact channel solution that matches a scene's forcing and initial state:
//   constant g,   from rest    -> Poiseuille start-up series (Morris et al. 1997)
//   constant g,   developed    -> steady Poiseuille
//   sinusoidal,   from rest    -> oscillatory start-up eigenfunction series
//   sinusoidal,   developed    -> periodic plane Womersley flow
//   flux control, developed    -> steady Poiseuille at the target flux (initial state only)
#include <functional>
#include <optional>
#include <string>

#include "scene/resolved_scene.hpp"

namespace dmhs {

struct ChannelReference {
  std::string name;
  std::function<double(double y, double t)> velocity;  // u(y, t) [m/s]
  std::function<double(double t)> wall_shear_rate;      // du/dy at y = -Z [1/s]
};

/// The exact solution of the scene, if one exists for its forcing and initial state.
std::optional<ChannelReference> channel_reference(const ResolvedScene& rs);

/// Initial velocity profile u(y) of the scene: zero at rest, else the developed solution at t = 0.
std::function<double(double)> initial_profile(const ResolvedScene& rs);

}  // namespace dmhs
