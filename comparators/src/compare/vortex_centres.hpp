#pragma once
// Centres of the recirculation in the two chamber caps (the sinus vortices). For each
// cell c of a cap away from the walls (more than one leaflet thickness t inside the
// chamber arc, above the channel line |y| = Z and from the leaflets), the cells of
// the ring t < |x - x_c| < 2t, in each of its four quadrants q, give the mean
// tangential velocity and speed
//   w_q = < (r x u)_z / |r| >_q,     u_q = < |u| >_q.
// c is a rotation centre when every quadrant turns the same way, mostly tangentially
// (w_q of one sign, |w_q| > 0.7 u_q: a shear layer passing one side of the ring
// fails this), and c itself is slow (|u_c| < half the ring's mean speed). The vortex
// centre is the rotation centre of largest min_q |w_q|: corner eddies (slower) are not
// picked. Sign of the swirl: + counter-clockwise.
#include <nlohmann/json.hpp>
#include <vector>

#include "compare/readers.hpp"
#include "compare/samples.hpp"

namespace dmhs::compare {

/// For "upper" and "lower" caps: the centre from each side ({"particles_m", "mesh_m"},
/// their swirl velocities) and the distance between them; null where none qualifies.
/// (pu, pv) and (mu, mv): the velocity of each side on the cells (NaN where not covered).
nlohmann::json vortex_centres(const ParticleRunInfo& info, const Samples& cells, const std::vector<double>& pu,
                              const std::vector<double>& pv, const std::vector<double>& mu,
                              const std::vector<double>& mv);

}  // namespace dmhs::compare
