#pragma once
// The resolved scene: the user's scene plus every derived numerical parameter
// (particle spacing, smoothing length, sound speed, time step and its limiting
// criterion, particle counts, cost). Everything downstream reads only this.
#include <string>

#include "scene/scene.hpp"

namespace dmhs {

/// The leaflets' mass-spring chain (membrane.model = "mass_spring"), derived from the
/// scene's stiffness input and the particle spacing.
struct MembraneDerived {
  int free_beads = 0;            // N per leaflet: beads at (k + 1/2) l from the clamp, tip at L
  double spacing = 0;            // l = L / (N + 1/2) [m], N = round(L / dx - 1/2)
  double EA = 0, EI = 0;         // axial [N/m] and flexural [N m] rigidity per depth
  double k_bond = 0, k_hinge = 0;  // k_b = EA / (2 l) [N/m^2], k_a = EI / (2 l) [N] at this spacing
  double thickness_equivalent = 0; // sqrt(12 k_a / k_b) [m]: the plate the chain represents
  double modulus_equivalent = 0;   // E' = EA / d [Pa] (plane strain: E / (1 - nu^2))
  double solid_density = 0;      // [kg/m^3]
  double mass_per_length = 0;    // rho_s d [kg/m^2], d = sqrt(12 k_a / k_b)
  double frequency_vacuum = 0;   // first natural frequency of the clamped leaflet in vacuum [Hz]
  double dt_limit = 0;           // the chain's own velocity-Verlet step: half of 2 / omega_max [s]
  int substeps = 1;              // chain steps per fluid step: ceil(dt / dt_limit)
  // The impedance step (numerics.leaflet_impedance, membrane/leaflet_coupling.hpp):
  // zeta = Z / M = 2 rho_f c0 / (rho_s d), the acoustic impedance of a bead's two faces
  // over its mass; 0 with the explicit half kicks.
  double impedance_rate = 0;     // [1/s]
  // Dashpots of the coupled leaflet (membrane/chain_stiffness.hpp): stiffness-
  // proportional damping beta = 2 zeta / omega_max, c_b = 2 k_b beta, c_a = 2 k_a beta,
  // with omega_max = 2 / (the chain's Gershgorin step) and zeta = 1/2: damping ratio
  // 1/2 on the chain's fastest mode, (omega / omega_max) / 2 on the others (the first
  // bending mode of the hard membrane at 50 across: 4e-4). The fluid kicks the beads
  // once per fluid step, and the fastest modes near omega dt = pi are then driven
  // resonantly (measured, hard membrane at 50 across: the zig-zag stretching mode at
  // omega dt = 3.0 grew to 5.7 m/s bead velocities by 0.16 s; with bond dashpots
  // alone the zig-zag bending mode grew to 10 m/s at the tip by 0.2 s; both blew the
  // run up). Those modes are not what a leaflet does: this removes what the fluid
  // step cannot resolve.
  double damping_beta = 0;   // beta [s]
  double bond_damping = 0;   // c_b [N s/m^2]
  double hinge_damping = 0;  // c_a [N s]
  double omega_max = 0;      // [rad/s]
  std::string step_limited_by;   // "fluid" (one chain step per fluid step) or "chain" (sub-cycled)
  // Contact (membrane/leaflet_coupling.hpp): beads of the two leaflets closer than
  // r_c = t + dx (room for one fluid row between the faces) repel with
  // E = k_c (r_c - r)^2, k_c = max(2 M v^2 / r_c^2, rho v^2 l / r_c) with v = 2 u_max:
  // a bead of mass M arriving at v stops within r_c / 2, and at half overlap the
  // contact holds the dynamic pressure rho v^2 over the bead's spacing l.
  // The paper's groups (eqs 3-6) with U the peak velocity (forcing.peak_velocity, else
  // u_max), f the forcing frequency and d = sqrt(12 k_a / k_b):
  //   Re = rho U Z / mu,  N_f = rho f^2 d^5 / (F / L),  N_R = Re N_f.
  double reynolds_peak = 0, n_f = 0, n_r = 0;
  double contact_distance = 0;   // r_c [m]
  double wall_clearance = 0;     // bead-wall contact range t/2 + dx: one fluid row between leaflet and wall [m]
  double contact_stiffness = 0;  // k_c [N/m^2]
  std::string stiffness_source;  // which input gave the stiffness
};

/// The explicit fluid-leaflet coupling's step: dt omega <= this with omega = c0 sqrt(2
/// rho_f / (dx rho_s d)), the two leaflets' relative mode across the fluid between
/// them (scene/resolve.cpp).
inline constexpr double kAddedMassStepFactor = 0.25;

struct DerivedParameters {
  // Lattice and kernel
  double dx = 0;             // particle spacing [m]
  int particles_across = 0;  // fluid particles across 2Z
  int columns = 0;           // particle columns along the periodic length
  double length = 0;         // periodic length actually used = columns * dx [m]
  int wall_layers = 0;       // wall particle layers on each side
  double support = 0;        // kernel support radius r_c [m]
  double h = 0;              // smoothing length r_c / 2 [m] (used in the time-step limits)
  double skin = 0;           // Verlet skin [m]
  double cell_size = 0;      // neighbour cell edge r_c + skin [m]
  double particle_mass = 0;  // rho0 dx^2 [kg/m] per unit depth
  double lattice_moment = 1; // kernel second moment C0 on the square lattice (1 = continuous limit)
  double channel_area = 0;   // 2 Z Lx [m^2]: the flux velocity is sum m u / (rho0 channel_area)
  int relaxation_steps = 0;  // set-up relaxation of the fluid lattice next to curved walls (valve)
  int density_relaxation_steps = 0;  // set-up density equalisation after it (valve)

  // Fluid and flow estimates
  double nu = 0;                 // kinematic viscosity [m^2/s]
  double g0 = 0;                 // constant g, or sinusoidal amplitude g0 [m/s^2]
  double omega = 0;              // 2 pi f [rad/s] (sinusoidal)
  double flux_response_time = 0; // flux controller time constant [s]
  double max_acceleration = 0;   // |g| max expected [m/s^2]
  double u_max = 0;              // expected max |u| [m/s]
  std::string u_max_source;
  double reynolds = 0;           // u_max Z / nu
  double womersley = 0;          // Z sqrt(omega / nu) (sinusoidal)
  double stokes_layer = 0;       // sqrt(2 nu / omega) [m] (sinusoidal)
  double viscous_time = 0;       // (2Z)^2 / nu [m] -- D^2/nu, the start-up time scale

  // Equation of state
  double sound_speed = 0;        // c0 [m/s]
  std::string sound_speed_source;
  double eos_B = 0;              // Tait B = rho0 c0^2 / gamma [Pa]
  double background_pressure = 0; // p_b [Pa]: level of the fluid pressure (0 unless the scene sets one)
  bool hold_volume = false;       // density level held to the fluid's volume (sph/volume_hold.cpp)

  // Particle regularisation (transport velocity)
  double cell_reynolds = 0;      // u_max dx / nu
  double transport_factor = 0;   // p_b / (rho0 c0^2); 0 = off
  double transport_pressure = 0; // background pressure p_b of the transport velocity [Pa]

  // Density diffusion (delta-SPH)
  double density_diffusion = 0;  // delta; D = delta h c0
  double laplacian_eigenvalue = 0; // largest eigenvalue of the normalised Morris Laplacian on the lattice [1/m^2]

  // Time step
  double gradient_symbol = 0;    // largest |symbol| of the normalised SPH gradient on the lattice [1/m]
  double cfl_acoustic = 0;       // dt_acoustic (c0 + u_max) / h (half the Verlet bound 2 / (h S_max) by default)
  double dt_acoustic = 0, dt_viscous = 0, dt_force = 0;  // [s]
  int diffusion_stages = 1;      // Runge-Kutta-Legendre stages of the density diffusion (1 = forward Euler)
  double dt_diffusion = 0;       // explicit density-diffusion limit with those stages [s] (inf when delta = 0)
  double dt_added_mass = 0;      // explicit fluid-leaflet coupling limit [s] (inf without flexible leaflets)
  double dt_limit = 0;           // min of the five [s]
  std::string dt_limited_by;     // "acoustic", "viscous", "force", "density diffusion" or "added mass"
  double dt = 0;                 // time step used [s] (with flexible leaflets: while two leaflets are within film_gap)
  // Flexible leaflets with numerics.leaflet_gap_step: the step while no two leaflets
  // are within film_gap of each other (the one-leaflet added-mass limit holds then);
  // = dt otherwise.
  double dt_apart = 0;           // [s]
  double dt_added_mass_apart = 0;  // the one-leaflet added-mass limit sqrt(2) dt_added_mass [s] (inf without leaflets)
  double film_gap = 0;           // surface gap between two leaflets below which dt holds [m] (0: always)
  long long steps = 0;
  long long n_fluid = 0, n_wall = 0;
  double cost_particle_steps = 0;
  double probe_interval = 0;     // [s]
  double steady_window = 0;      // [s] window of the statistical-steadiness test
  double average_interval = 0;   // [s] between samples of the time average
  long long n_leaflet = 0;       // leaflet particles (counted in n_wall)
  bool exact_counts = false;     // n_fluid / n_wall counted from the particle set (else estimated)
  MembraneDerived membrane;      // membrane.model = "mass_spring"
};

struct ResolvedScene {
  Scene scene;
  DerivedParameters derived;
  long long n_particles() const { return derived.n_fluid + derived.n_wall; }
};

/// Derive every numerical parameter from the physics and the resolution input.
/// Throws SceneError for settings that cannot work (explicit dt above the stability
/// limit, a periodic length too short for the neighbour search, ...).
ResolvedScene resolve(const Scene& scene);

/// The resolved scene as TOML: the inputs with every derived value made explicit
/// (re-running it reproduces the run), plus a [derived] table for the record.
std::string resolved_scene_toml(const ResolvedScene& rs);

/// Human-readable summary printed by `dmhs check`.
std::string describe(const ResolvedScene& rs);

}  // namespace dmhs
