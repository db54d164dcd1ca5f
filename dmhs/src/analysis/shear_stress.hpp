#pragma once
// Shear stress field tau = mu sqrt(2 S:S), S = (grad v + grad v^T)/2, from the
// kernel-gradient corrected SPH velocity gradient
//   grad v_i = [sum_j V_j (v_j - v_i) (x) grad_i W_ij] B_i^{-1},
//   B_i = sum_j V_j (r_j - r_i) (x) grad_i W_ij,
// which is exact for linear velocity fields. Wall particles enter with their ghost
// velocity, so the gradient stays first-order consistent up to the wall.
#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"
#include "scene/resolved_scene.hpp"

namespace dmhs {

/// Fill ps.tau for fluid particles (walls get 0).
void compute_shear_stress(const ResolvedScene& rs, ParticleSet& ps, const NeighborList& nl);

}  // namespace dmhs
