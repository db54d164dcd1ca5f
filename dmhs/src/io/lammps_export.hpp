#pragma once
// A leaflet chain as a LAMMPS data file and input script (units si, dimension 2,
// atom_style angle, bond_style harmonic, angle_style harmonic, fix nve on the free
// beads): the same model run by the paper's code, to pin our force and integrator
// conventions to LAMMPS' (tests/lammps).
//
// Conventions: LAMMPS' bond harmonic E = K (r - r0)^2 is ours with K = k_b; its angle
// harmonic E = K (theta - theta0)^2 uses the unsigned bond angle theta, so a hinge of
// rest turning angle phi0 is theta0 = 180 - |phi0| degrees, equal to ours while each
// hinge stays bent to the side of its rest turn. LAMMPS clamps sin(theta) at 0.001 in
// that force (hinges within 1 mrad of straight are weakened there, not here): the
// cross-check therefore uses a pre-curved leaflet.
#include <filesystem>

#include "membrane/mass_spring_chain.hpp"

namespace dmhs::io {

struct LammpsRun {
  double dt = 0;    // time step [s]
  int steps = 0;    // steps to run
  std::string dump = "trajectory.txt";  // written at step 0 and at the end: id x y vx vy
};

/// Writes DIR/leaflet.data and DIR/in.leaflet. Every bond must have the same rest
/// length and every hinge the same rest turn (one bond and one angle type); throws
/// otherwise. A straight leaflet gets a note on LAMMPS' clamp in the input script.
void write_lammps_leaflet(const membrane::MassSpringChain& c, const std::filesystem::path& dir, const LammpsRun& run);

}  // namespace dmhs::io
