#pragma once
// Text of the OpenFOAM case files for a laminar, incompressible, one-cell-thick 2D
// case run with pimpleFoam (v1912): second-order schemes in space (Gauss linear,
// corrected Laplacian) and time (backward), PISO-mode PIMPLE with a Courant-number
// controlled time step.
#include <string>
#include <vector>

#include "foam/foam_fields.hpp"

namespace dmhs::foam {

struct CaseSetup {
  bool periodic = true;        // matched: inlet/outlet are a cyclicAMI pair
  double nu = 0;               // kinematic viscosity [m^2/s]
  double mean_velocity = 0;    // volume-mean x velocity target (matched) or inlet mean velocity (paper) [m/s]
  double section_shift = 0;    // outlet x - inlet x [m] (translation of the periodic pair)
  double end_time = 0;         // [s]
  double write_interval = 0;   // [s]
  double average_start = 0;    // [s] fieldAverage from here to end_time
  double max_courant = 0.5;
  double initial_dt = 0;       // [s]
  double max_dt = 0;           // [s] cap on the adjustable time step
  bool fixed_dt = false;       // adjustTimeStep no: initial_dt throughout
  std::vector<Vec3> probes;    // probe points [m]
  bool has_leaflets = false;
  // matched with a prescribed body force g(t) (constant or sinusoidal scenes): in
  // incompressible flow a uniform force g in x is the same as a pressure that falls
  // by g(t) Lx over one period, P(x + Lx) = P(x) - g Lx (kinematic), with the rest of
  // the pressure periodic. So the cyclic pair carries that jump (uniformJumpAMI, a
  // Function1 of time) instead of a source term:
  //   g(t) = jump_level / Lx + (jump_amplitude / Lx) sin(2 pi f (t - t0)).
  bool prescribed_jump = false;
  double jump_level = 0;       // g Lx of constant forcing [m^2/s^2]
  double jump_amplitude = 0;   // g0 Lx of sinusoidal forcing [m^2/s^2]
  double jump_frequency = 0;   // f [Hz]
  double jump_t0 = 0;          // [s] t0 = -phase / (2 pi f): sin(2 pi f (t - t0)) = sin(omega t + phase)
};

std::string control_dict(const CaseSetup& c);
std::string fv_schemes();
std::string fv_solution();
std::string transport_properties(const CaseSetup& c);
std::string turbulence_properties();
/// meanVelocityForce holding the mean x velocity over the domain at the target
/// (matched, flux-controlled); empty otherwise.
std::string fv_options(const CaseSetup& c);
/// 0/U: `internal` the cell values ("uniform (0 0 0)" or a nonuniform list); `inlet`
/// the inlet patch value for the paper variant (ignored when periodic).
std::string velocity_field(const CaseSetup& c, const std::string& internal, const std::string& inlet);
/// 0/p: cyclicAMI (flux-controlled), uniformJumpAMI with the prescribed jump, or
/// zero-gradient inlet and fixed outlet (paper).
std::string pressure_field(const CaseSetup& c);

/// constant/polyMesh/boundary as gmshToFoam wrote it, with the patch types set:
/// frontAndBack empty, walls and leaflets wall, inlet/outlet cyclicAMI (periodic) or patch.
std::string retype_boundary(const std::string& boundary_file, const CaseSetup& c);

}  // namespace dmhs::foam
