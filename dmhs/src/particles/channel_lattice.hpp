#pragma once
#include <functional>

#include "particles/particle_set.hpp"
#include "scene/resolved_scene.hpp"

namespace dmhs {

/// Square lattice of fluid particles at x = (i + 1/2) dx, y = -Z + (j + 1/2) dx, and
/// wall layers continuing the lattice beyond y = -Z and y = +Z, so that the wall line
/// lies half a spacing outside the last fluid row (the generalized wall condition's
/// convention). `initial_u(y)` gives the initial x-velocity of the fluid.
ParticleSet make_channel_lattice(const ResolvedScene& rs, const std::function<double(double)>& initial_u);

}  // namespace dmhs
