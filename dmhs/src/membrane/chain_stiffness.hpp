#pragma once
// The leaflet as a bead chain (the paper's mass-spring model), 2D, per unit depth.
//
// Beads of spacing l are joined by harmonic bonds and harmonic hinges in the
// LAMMPS convention (no factor 1/2):
//     bond   E_b = k_b (r - l)^2,          k_b [N/m^2]  (energy per depth [J/m])
//     hinge  E_a = k_a (phi - phi_0)^2,    k_a [N]      (phi the turning angle [rad])
// A straight chain under small strain is an Euler-Bernoulli beam with
//     EA = 2 k_b l   [N/m],    EI = 2 k_a l   [N m]
// (stretching: a bond of length l and stiffness 2 k_b is a bar of EA / l; bending:
// the hinge moment 2 k_a phi over the bead spacing is the curvature phi / l times EI).
// For a plate of modulus E and thickness d (plane stress per depth: EA = E d,
// EI = E d^3 / 12) this gives k_b = E d / (2 l), k_a = E d^3 / (24 l) and back
// d = sqrt(12 k_a / k_b), E = 2 k_b l / d.
namespace dmhs::membrane {

struct ChainStiffness {
  double k_bond = 0;   // k_b [N/m^2]
  double k_hinge = 0;  // k_a [N]
  // Dashpots beside the springs (0: none, the LAMMPS-convention chain): along each
  // bond, f_j = -c_b ((v_j - v_i) . r_hat) r_hat [c_b: N s/m^2]; at each hinge,
  // f = -c_a (d phi/dt) d phi/dx [c_a: N s]. With c_b = 2 k_b beta, c_a = 2 k_a beta
  // they are stiffness-proportional (Rayleigh) damping, damping ratio beta omega / 2
  // on a mode of angular frequency omega.
  double bond_damping = 0;
  double hinge_damping = 0;
};

struct BeamSection {
  double EA = 0;  // axial rigidity per depth [N/m]
  double EI = 0;  // flexural rigidity per depth F [N m]
};

/// EA = 2 k_b l, EI = 2 k_a l.
BeamSection section_of(const ChainStiffness& k, double spacing);
/// k_b = EA / (2 l), k_a = EI / (2 l).
ChainStiffness stiffness_of(const BeamSection& s, double spacing);
/// The section of a plate of Young's modulus E [Pa], thickness d [m] and Poisson's
/// ratio nu, bent in plane strain (a leaflet spanning the valve's depth):
/// EA = E' d, EI = E' d^3 / 12 with E' = E / (1 - nu^2) (nu = 0: a beam).
BeamSection plate_section(double youngs_modulus, double thickness, double poisson_ratio = 0.0);
/// Thickness d = sqrt(12 k_a / k_b) and modulus E = 2 k_b l / d of the plate a chain represents.
struct PlateEquivalent {
  double thickness = 0;      // [m]
  double youngs_modulus = 0; // [Pa]
};
PlateEquivalent plate_of(const ChainStiffness& k, double spacing);

}  // namespace dmhs::membrane
