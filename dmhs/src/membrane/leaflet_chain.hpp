#pragma once
// The chain of a valve leaflet from the resolved scene: clamped at the centre of the
// leaflet's root face, pointing to its tip (geometry/valve_geometry.hpp), with the
// bead spacing and stiffness of scene.derived.membrane.
#include "membrane/mass_spring_chain.hpp"
#include "scene/resolved_scene.hpp"

namespace dmhs::membrane {

/// Leaflet k (0 upper, 1 lower); throws SceneError unless membrane.model = "mass_spring".
ClampedChainSpec leaflet_chain_spec(const ResolvedScene& rs, int k);

}  // namespace dmhs::membrane
