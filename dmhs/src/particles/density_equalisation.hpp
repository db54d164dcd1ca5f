#pragma once
// Second stage of the valve's particle set-up: equalise the summation density of the
// fluid next to the walls, after relax_fluid_lattice has smoothed the seams.
//
// The shifting of relax_fluid_lattice drives sum_j V_j grad W_ij to zero, which is
// the complete-lattice condition only where the support is full; in the root-fillet
// pockets (concave, radius 2 dx at 50 across, narrower than the support) it settles
// with one particle 1.1 % above the lattice summation density and its neighbours
// 0.9 % below. This stage moves every fluid particle down the gradient of its own
// normalised summation density P = rho / rho_lattice, fluid neighbours only (walls
// and leaflets are fixed and take no part in the gradient):
//
//   grad P_i = sum_{j fluid} V_j (P_j - P_i) grad_i W_ij,    dr_i = -gamma dx^2 grad P_i.
//
// Linearised, a displacement field xi changes P by -div xi, so one step is an
// explicit diffusion of P with D dt = gamma dx^2; gamma = 1/4 is the stability bound
// of the five-point Laplacian on the lattice (the kernel Laplacian damps the highest
// mode less, so the bound is conservative). Each step is capped at dx/20 and a move
// that would take a particle closer than 0.4 dx to a boundary is not made.
//
// Measured 2026-12-16 after the 500 shifting steps (worst |P - 1| of the fluid within
// one support of any boundary): 1.14 / 1.03 / 1.11 % at 50 / 75 / 100 across before,
// 0.29 / 0.58 / 0.38 % after 200 steps (most of the gain within the first 50).
#include "geometry/valve_geometry.hpp"
#include "particles/particle_set.hpp"

namespace dmhs {

/// `iterations` steps of the density equalisation above on the fluid of `ps`.
/// Returns the largest |rho/rho_lattice - 1| of the fluid particles within one
/// support of a boundary, after the last step.
double equalise_fluid_density(ParticleSet& ps, const ValveGeometry& g, double dx, double support, int iterations,
                              double gamma = 0.25);

}  // namespace dmhs
