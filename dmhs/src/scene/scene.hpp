#pragma once
// The scene as written by the user (after --set overrides), validated but with
// no derived numbers filled in. SI units throughout.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scene/valve_spec.hpp"

namespace dmhs {

struct FluidSpec {
  double density = 0;    // rho0 [kg/m^3]
  double viscosity = 0;  // dynamic viscosity mu [Pa s]
};

struct ChannelSpec {
  double half_width = 0;  // Z [m]: walls at y = -Z and y = +Z
  double length = 0;      // periodic length along x [m] (rounded to whole particle columns)
};

/// geometry.type: the plane channel, or the channel with the valve chamber and two
/// leaflets (section [valve]; its half_width and length are the channel's).
enum class GeometryKind { channel, valve };

enum class ForcingKind { constant, sinusoidal, flux_controlled };

struct ForcingSpec {
  ForcingKind kind = ForcingKind::constant;
  double acceleration = 0;                 // constant: g [m/s^2]
  std::optional<double> amplitude;         // sinusoidal: g0 [m/s^2]
  std::optional<double> peak_velocity;     // sinusoidal: periodic-state centreline amplitude [m/s] (sets g0)
  double frequency = 0;                    // sinusoidal: f [Hz]
  double phase = 0;                        // sinusoidal: phase [rad]
  double mean_velocity = 0;                // flux_controlled: target bulk velocity [m/s]
  std::optional<double> response_time;     // flux_controlled: controller time constant [s]
};

/// rest; developed (the exact channel solution of the forcing in the channel strip);
/// file (the velocity of an earlier run's particle snapshot, interpolated onto the
/// new particles: a coarser converged run mapped onto a finer one).
enum class InitialVelocity { rest, developed, file };

struct InitialSpec {
  InitialVelocity velocity = InitialVelocity::rest;
  std::string file;  // velocity = file: a .vtp particle snapshot written by dmhs run
  // Random displacement of every fluid particle's start position, uniform in
  // [-j dx, j dx] per coordinate, drawn with run.seed before the set-up relaxation:
  // an imperfection that breaks the set-up's exact mirror symmetry (0: none).
  double position_jitter = 0;
};

/// Time averaging of statistically steady flows (valve scenes). The run is
/// statistically steady once the means of the monitored signals (kinetic energy
/// and the driving body force) over two consecutive windows of length
/// `steady_window` differ by less than `steady_tolerance` (relative); averaging
/// then runs for `window` seconds, or starts at the fixed time `start` if given.
struct AveragingSpec {
  bool enabled = false;
  std::optional<double> start;       // [s]; absent: when statistically steady
  double window = 0;                 // [s] averaging window
  double steady_window = 0;          // [s]; 0: derived (= window)
  double steady_tolerance = 0.01;    // relative change between consecutive windows
  double sample_interval = 0;        // [s]; 0: derived (window / 200)
  bool stop_when_done = true;        // end the run when the window is complete
};

struct ResolutionSpec {
  std::optional<int> particles_across;  // across the full channel width 2Z
  std::optional<double> dx;             // particle spacing [m]
  int level = 1;                        // used when neither of the above is given
};

enum class KernelKind { wendland_c2, lucy };
enum class DensityMethod { continuity, summation };
/// Ghost velocity of wall particles: Adami et al. (2012) Shepard extrapolation, or the
/// quadratic no-slip extension u(n) = A n + B n^2 (exact for parabolic near-wall profiles).
enum class WallVelocity { adami, quadratic };
/// Pressure level used by the momentum equation: the Tait pressure as is, or with its
/// mean over the fluid removed (the level is arbitrary in a closed periodic domain, and
/// SPH's zero-order error turns any uniform level into lattice-scale forces).
enum class PressureGauge { absolute, mean };

/// Most Runge-Kutta-Legendre stages of the density diffusion a scene may ask for (a
/// step 136 x the forward-Euler one; for stability maps), and the most the scene
/// resolution derives (3 x: more loses accuracy, scene/resolve.cpp).
inline constexpr int kMaxDiffusionStages = 16;
inline constexpr int kMaxDerivedDiffusionStages = 2;

struct NumericsSpec {
  KernelKind kernel = KernelKind::wendland_c2;
  double support_factor = 2.6;           // kernel support radius / dx
  bool gradient_normalization = true;    // normalise operators by the local kernel moments (sph/moment_tensor.hpp)
  DensityMethod density = DensityMethod::continuity;
  std::optional<double> density_diffusion;  // delta-SPH coefficient delta (0 = off); derived when absent
  std::optional<int> diffusion_stages;   // RKL stages of the density diffusion (1 = forward Euler); derived when absent
  std::optional<double> sound_speed;     // c0 [m/s]; derived when absent
  std::optional<double> max_velocity;    // expected |u|max [m/s]; derived when absent
  double mach = 0.1;                     // target Mach number u_max / c0
  std::optional<double> dt;              // explicit time step [s]; must not exceed the stability limit
  double dt_factor = 1.0;                // multiplies the stability-limited time step
  std::optional<double> cfl_acoustic;    // dt <= cfl_acoustic h / (c0 + u_max); derived (half the Verlet bound) when absent
  double cfl_viscous = 0.125;            // dt <= cfl_viscous h^2 / nu
  double cfl_force = 0.25;               // dt <= cfl_force sqrt(h / |g|max)
  std::optional<double> background_pressure;  // p_b [Pa] added to the Tait equation; derived when absent
  WallVelocity wall_velocity = WallVelocity::quadratic;
  PressureGauge pressure_gauge = PressureGauge::mean;
  // Hold the fluid's volume sum_i m_i / rho_i at M / rho0 (sph/volume_hold.cpp); derived
  // when absent: on for continuity density with the absolute gauge.
  std::optional<bool> hold_volume;
  // Transport-velocity background pressure / (rho0 c0^2); 0 = off. Derived when absent:
  // 1 where the cell Reynolds number u_max dx / nu exceeds 1, else 0.
  std::optional<double> transport_velocity;
  double eos_exponent = 7;               // Tait gamma
  std::optional<int> wall_layers;        // layers of wall particles; derived (support) when absent
  double skin_factor = 0.15;             // Verlet skin / support radius
  double max_density_deviation = 0.03;   // stability guard limit on |rho/rho0 - 1|
  std::optional<int> relaxation_steps;   // particle set-up relaxation next to curved walls; derived when absent
  std::optional<int> density_relaxation_steps;  // set-up density equalisation after it; derived when absent
  int guard_interval = 10;               // steps between stability checks
  // Flexible leaflets: the step follows the leaflets' gap (scene/resolve.cpp): the
  // added-mass limit of two leaflets closing on a fluid film only while two leaflets
  // are within the film gap, the one-leaflet limit otherwise. false: the film limit
  // throughout.
  bool leaflet_gap_step = true;
  // The plain pair terms (no normalisation; continuity also without density diffusion,
  // momentum without the fused transport velocity) sweep the fluid pairs through the
  // neighbour list's fluid windows, eight candidates at a time (neighbors/
  // window_sweep.hpp); false: through the rows, entry by entry (the same pairs and
  // sums up to their order).
  bool fluid_windows = true;
  // Flexible leaflets: the impedance step (membrane/leaflet_coupling.hpp): the chain's
  // sub-steps carry the fluid force with the fluid's acoustic response to the bead's
  // velocity change in it (a light leaflet apart from the other runs far past the
  // explicit kicks' limit; the step limit is the same, set by the two leaflets' film:
  // scene/resolve.cpp). false (default): the explicit half kicks.
  bool leaflet_impedance = false;
  // Stability maps only (issue 8): lets dt_factor (up to 8), Mach (up to 1) and an
  // explicit dt go past the limits the scene check otherwise enforces, so that a map
  // can find where the method fails. The run is marked as such in `dmhs check` and
  // metrics.json; the stability guard still stops it with a diagnosis.
  bool beyond_limits = false;
};

struct RunSpec {
  double end_time = 0;              // [s]
  std::uint64_t seed = 1;           // for every random choice
  int threads = 0;                  // 0: OpenMP default
  double checkpoint_interval = 0;   // [s] of simulated time; 0 = no checkpoints
};

struct OutputSpec {
  int snapshots = 10;              // number of particle snapshots after t = 0
  double probe_interval = 0;       // [s]; 0: derived (about 1000 samples per run)
};

struct ReferenceSpec {
  bool exact = false;              // compare with the exact channel solution
  std::vector<double> times;       // [s] sample times for profile errors
  double fit_window = 0;           // [s] window at the end of the run for amplitude/phase fits (0: one period)
};

/// [foam]: the OpenFOAM reference case generated from this scene (openfoam_cases/).
struct FoamSpec {
  std::string boundary = "matched";  // "matched": periodic + the particle run's forcing; "paper": inlet/outlet
  double inlet_length = 0;           // paper: straight channel upstream of the junction [m] (0: derived 4 Z)
  double outlet_length = 0;          // paper: straight channel downstream of the junction [m] (0: derived 12 Z)
  std::string inlet_profile = "developed";  // paper: "uniform" or "developed" (plane Poiseuille) inlet velocity
  double max_courant = 0.5;          // pimpleFoam's Courant limit for the adjustable time step
  // Stability maps: a fixed time step dt = max_courant h_core / u_peak (u_peak the
  // larger of 1.5 x the mean velocity and u_max) instead of the adjustable one; a
  // Courant number above 1 is then recorded, not a failure by itself.
  bool fixed_time_step = false;
  int level = 1;                     // mesh level (0..3, each halves the cell size)
  double end_time = 0;               // [s] simulated time of the case (0: run.end_time)
};

/// [membrane] (valve scenes): the leaflets rigid (fixed wall particles) or a
/// mass-spring bead chain (membrane/chain_stiffness.hpp). The chain's stiffness comes
/// from exactly one of: k_bond and k_hinge (LAMMPS convention, at the bead spacing
/// k_spacing, default the run's own), the plate's Young's modulus E (with the valve's
/// leaflet thickness and poisson_ratio, bent in plane strain), or the flexural
/// rigidity F = EI per depth (with the leaflet thickness for the axial stiffness).
enum class MembraneModel { rigid, mass_spring };

struct MembraneSpec {
  MembraneModel model = MembraneModel::rigid;
  std::optional<double> k_bond;             // k_b [N/m^2]
  std::optional<double> k_hinge;            // k_a [N]
  std::optional<double> k_spacing;          // bead spacing the given k_b, k_a belong to [m]
  std::optional<double> youngs_modulus;     // E [Pa]
  std::optional<double> flexural_rigidity;  // F = EI per depth [N m]
  double poisson_ratio = 0;                 // nu (with youngs_modulus)
  std::optional<double> density;            // solid density [kg/m^3]; default: the fluid's
  // Mechanical thickness d of the membrane [m] (with youngs_modulus or flexural_rigidity:
  // EA = E d, mass rho_s d per area); default: valve.leaflet_thickness. The valve's
  // thickness is then the leaflet's hydrodynamic thickness only, the plate the fluid is
  // kept out of (at least a kernel support minus a spacing: like the paper's point
  // particles, whose thickness comes from their repulsion).
  std::optional<double> thickness;
};

struct Scene {
  std::string name;
  std::string description;
  FluidSpec fluid;
  ChannelSpec channel;
  GeometryKind geometry = GeometryKind::channel;
  ValveSpec valve;  // geometry == valve
  MembraneSpec membrane;  // geometry == valve
  ForcingSpec forcing;
  InitialSpec initial;
  ResolutionSpec resolution;
  NumericsSpec numerics;
  RunSpec run;
  OutputSpec output;
  ReferenceSpec reference;
  AveragingSpec averaging;
  FoamSpec foam;
};

std::string to_string(ForcingKind k);
std::string to_string(InitialVelocity v);
std::string to_string(KernelKind k);
std::string to_string(DensityMethod d);
std::string to_string(MembraneModel m);

}  // namespace dmhs
