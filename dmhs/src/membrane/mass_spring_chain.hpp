#pragma once
// A leaflet as a bead chain with harmonic bonds and harmonic hinges (the paper's
// mass-spring model; conventions in membrane/chain_stiffness.hpp), 2D, per unit depth,
// structure of arrays.
//
// The clamp. A chain clamped at the point C pointing along e has two fixed beads, a
// ghost at C - (l/2) e inside the wall and the root bead at C + (l/2) e, then N free
// beads at C + (k + 1/2) l e, k = 1..N, so that the tip is at L = (N + 1/2) l from
// the clamp. The hinges sit at the root bead and at every free bead but the tip.
// Under a tip load P the linear deflection is then
//     w_tip = P l^2 N (N + 1)(2N + 1) / (12 k_a)
// (hinge i at x_i = (i + 1/2) l carries the moment P (L - x_i) and turns by
// M_i / (2 k_a); w_tip = sum_i M_i (L - x_i) / (2 k_a)), which is the cantilever's
// P L^3 / (3 EI) with EI = 2 k_a l to a relative 1 / (4 N^2): the clamp half a spacing
// behind the root bead makes the hinge sum a midpoint rule. Interior beads carry the
// mass of one spacing, the tip bead half of it (the same midpoint lumping).
//
// The hinge energy k_a (phi - phi_0)^2 uses the signed turning angle phi of the
// chain at the bead (atan2 of the cross and dot products of the two bonds): smooth
// through the straight state. LAMMPS' angle harmonic uses the unsigned bond angle
// theta = acos(c) with the same energy for theta_0 = pi - |phi_0| as long as phi
// keeps the sign of phi_0, but it clamps sin(theta) at 0.001, which weakens hinges
// bent by less than 1 mrad (io/lammps_export.hpp).
#include <functional>
#include <vector>

#include "membrane/chain_stiffness.hpp"

namespace dmhs::membrane {

struct MassSpringChain {
  std::vector<double> x, y, vx, vy;  // [m], [m/s]
  std::vector<double> fx, fy;        // total force per depth on each bead [N/m]
  std::vector<double> mass;          // per depth [kg/m]
  std::vector<char> fixed;           // clamped beads: never moved
  std::vector<double> bond_rest;     // bond b joins beads b and b+1: rest length [m]
  std::vector<double> hinge_rest;    // hinge h at bead h+1 (beads h, h+1, h+2): rest turning angle [rad]
  ChainStiffness k;

  std::size_t size() const { return x.size(); }
};

struct ClampedChainSpec {
  double clamp_x = 0, clamp_y = 0;  // the clamp point C [m]
  double angle = 0;                 // direction e of the chain from the clamp [rad]
  int free_beads = 0;               // N
  double spacing = 0;               // l [m]
  double mass_per_length = 0;       // mu [kg/m per depth]
  ChainStiffness k;
  double rest_turn = 0;             // rest turning angle of every hinge [rad] (0: straight; > 0 curls anticlockwise)
};

/// A chain as described above; with rest_turn != 0 the beads lie on the rest shape.
MassSpringChain clamped_chain(const ClampedChainSpec& s);

/// Length from the clamp to the tip, (N + 1/2) l [m].
double clamped_length(const ClampedChainSpec& s);

/// Sets fx, fy to the bond and hinge forces (and the bond dashpots when
/// k.bond_damping > 0, evaluated with the current velocities); returns the elastic
/// energy [J/m].
double internal_forces(MassSpringChain& c);

/// Extra forces added after internal_forces (fluid tractions, test loads).
using ExternalForces = std::function<void(MassSpringChain&)>;

/// Forces at the current positions: internal, then `external` if given.
double compute_forces(MassSpringChain& c, const ExternalForces& external = {});

/// v += h f / m on the free beads (a velocity-Verlet half kick with h = dt / 2).
void kick(MassSpringChain& c, double h);
/// x += dt v on the free beads.
void drift(MassSpringChain& c, double dt);

/// One velocity-Verlet step (LAMMPS fix nve: v += dt/2 f/m, x += dt v, forces,
/// v += dt/2 f/m); the forces must be those of the current positions on entry and
/// are those of the new positions on exit. Fixed beads do not move.
double verlet_step(MassSpringChain& c, double dt, const ExternalForces& external = {});

double kinetic_energy(const MassSpringChain& c);

/// The largest stable velocity-Verlet step, 2 / omega_max, bounded from the bead
/// stiffnesses (Gershgorin): omega_max^2 <= max over beads of (sum of the bead's
/// stiffness-matrix row) / m, with the bond rows 4 k_b and the hinge rows
/// 2 k_a (1 + 2 + 1)^2 / l^2 [s].
double stable_time_step(const MassSpringChain& c);

struct StaticResult {
  int iterations = 0;
  double residual = 0;  // largest |f| over the free beads at the end [N/m]
  bool converged = false;
};

/// Static equilibrium under `external` (dead loads) by Newton's method on the free
/// beads' coordinates, with the stiffness matrix from central differences of the
/// forces (dense: a leaflet has tens to hundreds of beads), until the largest
/// free-bead force is below `force_tolerance`. For large deflections call it with
/// the load raised in steps.
StaticResult solve_static(MassSpringChain& c, const ExternalForces& external, double force_tolerance,
                          int max_iterations = 50);

}  // namespace dmhs::membrane
