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
//    (spacing ~dx along it, round(t/dx) >= 1 rows across), outside the walls.
// Wall particles carry depth and normal from the geometry (the quadratic wall
// extension needs them); leaflet particles get depth -1 (no single normal: the
// leaflet has fluid on both sides), which selects the Shepard ghost velocity.
#include "geometry/valve_geometry.hpp"
#include "particles/particle_set.hpp"

namespace dmhs {

struct ValveParticleCounts {
  long long fluid = 0, wall = 0, leaflet = 0;
};

/// dx must divide the periodic length (the caller rounds the length).
ParticleSet make_valve_particles(const ValveGeometry& g, double dx, int layers, double rho0,
                                 ValveParticleCounts* counts = nullptr);

/// Relax the fluid particles towards a uniform distribution with the walls and
/// leaflets held fixed: `iterations` steps of the shifting
///   dr_i = -beta r_c^2 sum_j V_j grad W_ij   (Lind et al. 2012, with beta = 0.02),
/// each step's displacement capped at dx/10 and kept at least dx/4 inside the fluid.
/// Returns the largest summation-density deviation |rho/rho0 - 1| of the fluid
/// particles within one support of a boundary, after relaxation.
double relax_fluid_lattice(ParticleSet& ps, const ValveGeometry& g, double dx, double support, int iterations,
                           double beta = 0.02);

/// Summation density rho_i = sum_j m_j W_ij (the particle itself included) of
/// every particle, Wendland C2 with the given support.
std::vector<double> summation_density(const ParticleSet& ps, double length, double support);

}  // namespace dmhs
