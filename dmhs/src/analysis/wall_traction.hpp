#pragma once
// Wall shear stress measured as the traction the fluid exerts on the wall
// particles: the x-force of every fluid-wall pair (the same discrete operator the
// fluid feels, with the opposite sign) summed over each wall and divided by the
// wall length (with the same pair normalisation). With the sign convention of mu du/dy at the lower wall, it is
// positive for forward flow on both walls.
#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"
#include "scene/resolved_scene.hpp"

namespace dmhs {

struct WallTraction {
  double lower = 0;  // x-force per unit length on the wall at y = -Z [Pa]
  double upper = 0;  // x-force per unit length on the wall at y = +Z [Pa]
  double total_force = 0;  // x-force on all walls per unit depth [N/m]
  double mean() const { return 0.5 * (lower + upper); }
};

WallTraction wall_traction(const ResolvedScene& rs, const ParticleSet& ps, const NeighborList& nl);

}  // namespace dmhs
