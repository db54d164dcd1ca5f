#pragma once
// Shear stress field tau = mu sqrt(2 S:S), S = (grad v + grad v^T)/2, from the
// kernel-gradient corrected SPH velocity gradient
//   grad v_i = [sum_j V_j (v_j - v_i) (x) grad_i W_ij] B_i^{-1},
//   B_i = sum_j V_j (r_j - r_i) (x) grad_i W_ij,
// which is exact for linear velocity fields. Wall particles enter with their ghost
// velocity, so the gradient stays first-order consistent up to the wall.
#include <vector>

#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"
#include "scene/resolved_scene.hpp"

namespace dmhs {

/// tau [Pa] of every particle (walls get 0), for the outputs: computed when a snapshot
/// or an average needs it, not kept in the particle set.
std::vector<double> shear_stress(const ResolvedScene& rs, const ParticleSet& ps, const NeighborList& nl);

}  // namespace dmhs
