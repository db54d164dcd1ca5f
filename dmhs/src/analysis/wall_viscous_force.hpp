#pragma once
// The viscous force the walls (fixed walls and leaflet copies) exert on each fluid
// particle, with the solver's own pair operator (sph/pair_momentum.hpp, Morris term
// with the tensor normalisation; pressure excluded):
//   f_i = m_i sum_{w in walls} (2 mu / rho_i) V_w F_v,iw (u_i - u_w)     [N/m per unit depth]
// u_w being the wall particle's ghost velocity. Minus this force is what particle i
// does to the wall, so summed over the fluid next to a piece of boundary and divided
// by its length it is that piece's mean wall shear stress (traction), exactly
// conservative: the same momentum the fluid loses. Unlike the shear-stress field
// tau = mu sqrt(2 S:S) extrapolated to the wall, the sum is not smoothed over a kernel
// support, so it keeps the integral of a stress that is singular at a corner.
#include <vector>

#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"
#include "scene/resolved_scene.hpp"

namespace dmhs {

/// Per particle (x, y) interleaved, 2 n values [N/m]; zero for wall particles and for
/// fluid with no wall particle within its support.
std::vector<double> wall_viscous_force(const ResolvedScene& rs, const ParticleSet& ps, const NeighborList& nl);

}  // namespace dmhs
