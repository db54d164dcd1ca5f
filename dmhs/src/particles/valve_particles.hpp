#pragma once
// Particle set-up of the valve scene from its analytic geometry:
//  * fluid on the square lattice x = (i + 1/2) dx, y = -Z + (j + 1/2) dx, kept where
//    the signed distance to every boundary is at least dx/2 (exact on the flat
//    walls; next to the curved chamber wall and the leaflets the lattice is then
//    relaxed, see relax_fluid_lattice);
//  * channel walls: `layers` rows of the same lattice beyond y = +-Z, where the
//    point lies in the wall region;
//  * chamber wall: `layers` concentric arcs at radius R + (l + 1/2) dx with arc
//    spacing dx, where the point lies in the wall region and is not closer than
//    0.75 dx to a channel-wall particle (the junction corners);
//  * leaflets: rigid, wall-type particles on a lattice in the leaflet's own frame
//    (spacing ~dx along it, round(t/dx) >= 1 rows across, caps included), outside
//    the walls; one copy per leaflet face within reach of the site
//    (neighbors/leaflet_faces.hpp: fluid sees a leaflet through its nearest face).
// Wall particles carry depth and normal from the geometry (the quadratic wall
// extension needs them).
#include <cmath>
#include <vector>

#include "geometry/valve_geometry.hpp"
#include "neighbors/leaflet_faces.hpp"
#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"

namespace dmhs {

struct ValveParticleCounts {
  long long fluid = 0, wall = 0, leaflet = 0;
};

/// dx must divide the periodic length (the caller rounds the length). `support` is the
/// kernel support radius the gaps of the chamber fill are judged with (fill_chamber_gaps).
ParticleSet make_valve_particles(const ValveGeometry& g, double dx, int layers, double support, double rho0,
                                 ValveParticleCounts* counts = nullptr);

/// Summation density of a particle inside the complete square lattice of spacing
/// dx (Wendland C2 with the given support): the reference the set-up aims for (it
/// differs from rho0 by the kernel's lattice error, +1.05 % at 2.6 dx).
double lattice_summation_density(double rho0, double dx, double support);

/// Relax the fluid particles towards a uniform distribution with the walls and
/// leaflets held fixed: `iterations` steps of the shifting
///   dr_i = -beta r_c^2 sum_j V_j grad W_ij   (Lind et al. 2012, with beta = 0.02),
/// each step's displacement capped at dx/10 and kept at least 0.4 dx inside the fluid.
/// It smooths the seams where the body-fitted layers meet the square lattice and the
/// junction corners (at the price of some drift of the fitted layers; see the tests).
/// Returns the largest |rho/rho_lattice - 1| of the fluid particles within one
/// support of a boundary, after relaxation.
double relax_fluid_lattice(ParticleSet& ps, const ValveGeometry& g, double dx, double support, int iterations,
                           double beta = 0.02);

/// The leaflets' frames for the neighbour search (root, direction, length).
std::vector<LeafletFrame> leaflet_frames(const ValveGeometry& g);

/// A neighbour list (no skin, leaflet faces respected) whose cell grid covers every
/// particle of the set.
NeighborList valve_neighbor_list(const ParticleSet& ps, const ValveGeometry& g, double support);

/// Store the shift (dxs, dys) of particle i in (sx, sy), scaled down to length `cap` if longer.
inline void store_capped_shift(std::vector<double>& sx, std::vector<double>& sy, std::size_t i, double dxs, double dys,
                               double cap) {
  const double len = std::hypot(dxs, dys);
  const double f = len > cap ? cap / len : 1.0;
  sx[i] = f * dxs;
  sy[i] = f * dys;
}

/// Move every fluid particle i by (sx[i], sy[i]) unless that takes it out of the fluid
/// or closer than 0.4 dx to a boundary (then it stays): the relaxation stages' update.
void apply_fluid_shifts(ParticleSet& ps, const ValveGeometry& g, double dx, const std::vector<double>& sx,
                        const std::vector<double>& sy);

/// The largest |rho/rho_lattice - 1| (summation density against the complete
/// lattice's) of the fluid particles of `ps` within one support of a boundary.
double worst_density_near_boundaries(const ParticleSet& ps, const ValveGeometry& g, double dx, double support);

/// Summation density rho_i = sum_j m_j W_ij (the particle itself included) of
/// every particle, Wendland C2 with the given support.
std::vector<double> summation_density(const ParticleSet& ps, const ValveGeometry& g, double support);
/// The same over a list already built for the current positions (valve_neighbor_list).
std::vector<double> summation_density(const ParticleSet& ps, const NeighborList& nl, double support);

}  // namespace dmhs
