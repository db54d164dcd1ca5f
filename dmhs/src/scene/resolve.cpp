#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "exact/beam_theory.hpp"
#include "exact/channel_exact.hpp"
#include "membrane/chain_stiffness.hpp"
#include "membrane/mass_spring_chain.hpp"
#include "scene/resolved_scene.hpp"
#include "scene/scene_error.hpp"
#include "scene/valve_spec.hpp"
#include "sph/lattice_moment.hpp"
#include "sph/rkl_stages.hpp"
#include "sph/with_kernel.hpp"

namespace dmhs {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Particles across 2Z. Level 1 puts 40 across the channel; for oscillatory forcing it
/// also puts at least 4 particles in the Stokes layer delta = sqrt(2 nu/omega).
/// Each level doubles (level 0 halves) the count.
int default_particles_across(const Scene& s, double stokes_layer) {
  const double Z = s.channel.half_width;
  double n = 40.0;
  if (stokes_layer > 0) n = std::max(n, 8.0 * Z / stokes_layer);
  n *= std::pow(2.0, s.resolution.level - 1);
  int ni = static_cast<int>(std::ceil(n - 1e-9));
  if (ni % 2) ++ni;  // even: rows symmetric about the centreline
  ni = std::max(ni, 10);
  if (s.geometry == GeometryKind::valve) {
    // Leaflet faces on lattice rows (t a whole number of spacings, so that the fluid
    // lattice meets both faces at half a spacing) and leaflets at least one kernel
    // support minus a spacing thick: the smallest such count at or above ni.
    const double t = s.valve.leaflet_thickness;
    for (int m = ni; m <= 8 * ni; m += 2) {
      const double dx = 2.0 * Z / m, rows = t / dx;
      if (std::abs(rows - std::round(rows)) < 1e-6 && t + dx >= s.numerics.support_factor * dx * (1 - 1e-9)) return m;
    }
  }
  return ni;
}

/// Expected max |u| over the run, from the exact channel solution of the forcing.
double expected_max_velocity(const Scene& s, const DerivedParameters& d, std::string& source) {
  const double Z = s.channel.half_width;
  const exact::ChannelFluid cf{Z, d.nu};
  switch (s.forcing.kind) {
    case ForcingKind::constant:
      source = "steady Poiseuille centreline |g| Z^2 / (2 nu)";
      return std::abs(d.g0) * Z * Z / (2.0 * d.nu);
    case ForcingKind::flux_controlled:
      if (s.geometry == GeometryKind::valve) {
        // The flow squeezes between the leaflets (gap 2 (Z - t) for parallel leaflets,
        // less when they tilt in): Poiseuille peak of the same flux through the gap.
        const double gap = std::max(0.2 * Z, Z - s.valve.leaflet_thickness -
                                                 s.valve.leaflet_length * std::max(0.0, std::sin(s.valve.opening_angle)));
        source = "Poiseuille peak 1.5 |U_mean| Z / (Z - t) through the gap between the leaflets";
        return 1.5 * std::abs(s.forcing.mean_velocity) * Z / gap;
      }
      source = "Poiseuille peak 1.5 |U_mean|";
      return 1.5 * std::abs(s.forcing.mean_velocity);
    case ForcingKind::sinusoidal: {
      double umax = 0;
      if (s.initial.velocity == InitialVelocity::developed) {
        const exact::WomersleyPeriodic w(cf, d.g0, d.omega, s.forcing.phase);
        for (int j = 0; j <= 200; ++j) umax = std::max(umax, std::abs(w.complex_amplitude(-Z + Z * j / 200.0)));
        source = "max over y of the periodic Womersley amplitude";
      } else {
        const exact::WomersleyStartup w(cf, d.g0, d.omega, s.forcing.phase, 400);
        const double period = 2 * std::numbers::pi / d.omega;
        const double t_end = std::min(s.run.end_time, 20 * period);
        const int nt = std::min(2000, std::max(64, static_cast<int>(64 * t_end / period)));
        for (int i = 1; i <= nt; ++i)
          for (int j = 0; j <= 20; ++j)
            umax = std::max(umax, std::abs(w.velocity(-Z + Z * j / 20.0, t_end * i / nt)));
        source = "max over y and t of the start-up-from-rest series";
      }
      return umax;
    }
  }
  return 0;
}

/// Valve-specific derived numbers: the periodic length actually used, the area
/// estimate of the particle counts (the particle builder gives the exact ones), the
/// leaflet resolution check and the set-up relaxation.
void resolve_valve(const Scene& s, DerivedParameters& d) {
  ValveSpec v = s.valve;
  v.length = d.length;
  try {
    check_valve_spec(v);
  } catch (const std::invalid_argument& e) {
    throw SceneError(fmt::format("{} (after rounding geometry.length to {} columns of dx = {:g} m)", e.what(),
                                 d.columns, d.dx));
  }
  // A leaflet has fluid on both faces. Fluid particles on opposite faces are t + dx
  // apart; closer than the kernel support they would interact through the leaflet.
  const double t = v.leaflet_thickness;
  if (t + d.dx < d.support * (1 - 1e-9)) {
    const int n_min = static_cast<int>(std::ceil(2.0 * v.half_width * (s.numerics.support_factor - 1.0) / t - 1e-9));
    throw SceneError(fmt::format(
        "valve.leaflet_thickness = {:g} m is thinner than the kernel support minus one spacing ({:g} m at dx = {:g} "
        "m): fluid on the two faces would interact through the leaflet; allowed resolution.particles_across >= {} "
        "or valve.leaflet_thickness >= {:g} m",
        t, d.support - d.dx, d.dx, n_min, d.support - d.dx));
  }
  // Fluid area: channel strip, plus the two circular caps of the chamber beyond it,
  // minus the leaflets (plate plus round tip, all of their area counted).
  const double Z = v.half_width, R = v.chamber_radius;
  const double in_strip = 2.0 * (Z * std::sqrt(R * R - Z * Z) + R * R * std::asin(Z / R));
  const double leaflets = 2.0 * (v.leaflet_length * t + std::numbers::pi * t * t / 8.0);
  const double area = 2.0 * Z * d.length + (std::numbers::pi * R * R - in_strip) - leaflets;
  d.n_fluid = std::llround(area / (d.dx * d.dx));
  const double wall_len = 2.0 * (d.length - 2.0 * std::sqrt(R * R - Z * Z)) + 2.0 * R * (std::numbers::pi - 2.0 * std::asin(Z / R));
  d.n_wall = std::llround(wall_len * d.wall_layers / d.dx + leaflets / (d.dx * d.dx));
  // Relaxation of the lattice cut by the curved walls: enough shifting steps for a
  // particle to travel a few spacings at the capped step dx/10.
  d.relaxation_steps = s.numerics.relaxation_steps.value_or(500);
  // Then the density equalisation (particles/density_equalisation.hpp): an explicit
  // diffusion of the summation density error with D dt = dx^2 / 4 per step; 200 steps
  // diffuse it over sqrt(4 D t) = 14 dx, several supports.
  d.density_relaxation_steps = s.numerics.density_relaxation_steps.value_or(200);
  d.exact_counts = false;
}

// The leaflet chain: bead spacing from the particle spacing, stiffness from the
// scene's input through EA = 2 k_b l, EI = 2 k_a l (membrane/chain_stiffness.hpp),
// and the chain's own stability limit (its stiffest bead: membrane::stable_time_step,
// with a factor 1/2); the chain steps per fluid step follow once dt is known
// (chain_substeps).
MembraneDerived resolve_membrane(const Scene& s, double dx, double u_max) {
  using namespace membrane;
  const MembraneSpec& m = s.membrane;
  MembraneDerived r;
  const double L = s.valve.leaflet_length, t = m.thickness.value_or(s.valve.leaflet_thickness);
  r.free_beads = std::max(2, static_cast<int>(std::lround(L / dx - 0.5)));
  r.spacing = L / (r.free_beads + 0.5);
  BeamSection sec;
  if (m.k_bond) {
    const double lk = m.k_spacing.value_or(r.spacing);
    sec = section_of({*m.k_bond, *m.k_hinge}, lk);
    r.stiffness_source = fmt::format("k_bond = {:g} N/m^2, k_hinge = {:g} N at spacing {:g} m", *m.k_bond,
                                     *m.k_hinge, lk);
  } else if (m.youngs_modulus) {
    sec = plate_section(*m.youngs_modulus, t, m.poisson_ratio);
    r.stiffness_source = fmt::format("E = {:g} Pa, nu = {:g}, thickness {:g} m (plane strain)", *m.youngs_modulus,
                                     m.poisson_ratio, t);
  } else {  // the plate of that rigidity and the leaflet's thickness
    sec = plate_section(12.0 * *m.flexural_rigidity / (t * t * t), t);
    r.stiffness_source = fmt::format("F = {:g} N m, thickness {:g} m", *m.flexural_rigidity, t);
  }
  r.EA = sec.EA;
  r.EI = sec.EI;
  const ChainStiffness k = stiffness_of(sec, r.spacing);
  r.k_bond = k.k_bond;
  r.k_hinge = k.k_hinge;
  const PlateEquivalent pe = plate_of(k, r.spacing);
  r.thickness_equivalent = pe.thickness;
  r.modulus_equivalent = pe.youngs_modulus;
  r.solid_density = m.density.value_or(s.fluid.density);
  r.mass_per_length = r.solid_density * pe.thickness;  // the plate the chain stands for (d = t unless k_b, k_a are given)
  r.frequency_vacuum = exact::cantilever_first_frequency(r.EI, r.mass_per_length, L);
  const ClampedChainSpec spec{0, 0, 0, r.free_beads, r.spacing, r.mass_per_length, k, 0};
  const double dt_chain_stable = stable_time_step(clamped_chain(spec));  // 2 / omega_max (Gershgorin)
  r.omega_max = 2.0 / dt_chain_stable;
  r.dt_limit = 0.5 * dt_chain_stable;
  const double U = s.forcing.peak_velocity.value_or(u_max), f = s.forcing.frequency, d5 = std::pow(pe.thickness, 5);
  r.reynolds_peak = s.fluid.density * U * s.channel.half_width / s.fluid.viscosity;
  r.n_f = s.fluid.density * f * f * d5 / (r.EI / L);
  r.n_r = r.reynolds_peak * r.n_f;
  r.contact_distance = s.valve.leaflet_thickness + dx;
  r.wall_clearance = 0.5 * s.valve.leaflet_thickness + dx;
  const double bead_mass = r.mass_per_length * r.spacing, v = 2.0 * u_max;
  // The stiffer of: stopping a bead of mass M that arrives at v within r_c / 2,
  // k_c = 2 M v^2 / r_c^2; and holding it at half overlap against the dynamic
  // pressure rho v^2 on its spacing l, 2 k_c (r_c / 2) = rho v^2 l.
  r.contact_stiffness = std::max(2.0 * bead_mass * v * v / (r.contact_distance * r.contact_distance),
                                 s.fluid.density * v * v * r.spacing / r.contact_distance);
  // The contact spring's own step limit 2 / omega, omega^2 = 2 k_c / M (with the same
  // factor 1/2), where it is tighter than the chain's.
  r.dt_limit = std::min(r.dt_limit, 0.5 * 2.0 / std::sqrt(2.0 * r.contact_stiffness / bead_mass));
  r.damping_beta = 2.0 * 0.5 / r.omega_max;  // zeta = 1/2 on the fastest mode
  r.bond_damping = 2.0 * r.k_bond * r.damping_beta;
  r.hinge_damping = 2.0 * r.k_hinge * r.damping_beta;
  return r;
}

// The chain steps one fluid step of dt needs.
void chain_substeps(MembraneDerived& r, double dt) {
  r.substeps = std::max(1, static_cast<int>(std::ceil(dt / r.dt_limit - 1e-9)));
  r.step_limited_by = r.substeps > 1 ? "chain" : "fluid";
}

}  // namespace

ResolvedScene resolve(const Scene& scene) {
  ResolvedScene rs{scene, {}};
  const Scene& s = rs.scene;
  DerivedParameters& d = rs.derived;
  const double Z = s.channel.half_width;
  const auto& num = s.numerics;

  d.nu = s.fluid.viscosity / s.fluid.density;
  d.viscous_time = 4.0 * Z * Z / d.nu;

  // Forcing amplitude; for sinusoidal forcing the target velocity sets g0 when given:
  // the periodic centreline amplitude is |g0/(i w)| |1 - 1/cosh(k Z)|.
  switch (s.forcing.kind) {
    case ForcingKind::constant: d.g0 = s.forcing.acceleration; break;
    case ForcingKind::sinusoidal: {
      d.omega = 2.0 * std::numbers::pi * s.forcing.frequency;
      d.stokes_layer = std::sqrt(2.0 * d.nu / d.omega);
      d.womersley = Z * std::sqrt(d.omega / d.nu);
      if (s.forcing.amplitude) {
        d.g0 = *s.forcing.amplitude;
      } else {
        const exact::WomersleyPeriodic unit({Z, d.nu}, 1.0, d.omega);
        d.g0 = *s.forcing.peak_velocity / std::abs(unit.complex_amplitude(0.0));
      }
      break;
    }
    case ForcingKind::flux_controlled: {
      const double U = std::abs(s.forcing.mean_velocity);
      d.flux_response_time = s.forcing.response_time.value_or(
          U > 0 ? std::min(Z / U, 0.1 * Z * Z / d.nu) : 0.1 * Z * Z / d.nu);
      // Steady friction 3 nu U / Z^2 plus the controller's push 2 U / tau.
      d.g0 = 3.0 * d.nu * s.forcing.mean_velocity / (Z * Z);
      break;
    }
  }
  d.max_acceleration = std::abs(d.g0);
  if (s.forcing.kind == ForcingKind::flux_controlled)
    d.max_acceleration += 2.0 * std::abs(s.forcing.mean_velocity) / d.flux_response_time;

  // Lattice.
  if (s.resolution.particles_across) {
    d.particles_across = *s.resolution.particles_across;
  } else if (s.resolution.dx) {
    d.particles_across = static_cast<int>(std::lround(2.0 * Z / *s.resolution.dx));
  } else {
    d.particles_across = default_particles_across(s, d.stokes_layer);
  }
  if (d.particles_across < 10)
    throw SceneError(fmt::format("resolution: {} particles across the channel is too few; allowed at least 10 "
                                 "(resolution.dx <= {:g} m)",
                                 d.particles_across, 2.0 * Z / 10));
  d.dx = 2.0 * Z / d.particles_across;
  d.support = num.support_factor * d.dx;
  d.h = 0.5 * d.support;
  d.skin = num.skin_factor * d.support;
  d.cell_size = d.support + d.skin;
  d.wall_layers = num.wall_layers.value_or(static_cast<int>(std::ceil(num.support_factor - 1e-9)));
  if (d.wall_layers * d.dx < d.support - 0.5 * d.dx - 1e-12)
    throw SceneError(fmt::format("numerics.wall_layers = {}: walls thinner than the kernel support; allowed [{}, 10]",
                                 d.wall_layers, static_cast<int>(std::ceil(num.support_factor - 0.5 - 1e-9))));
  d.columns = static_cast<int>(std::lround(s.channel.length / d.dx));
  d.length = d.columns * d.dx;
  if (d.length < 3.0 * d.cell_size - 1e-12)
    throw SceneError(fmt::format("geometry.length = {:g} m is shorter than three neighbour cells; allowed "
                                 "[{:g}, 1000] m at this resolution",
                                 s.channel.length, 3.0 * d.cell_size));
  d.particle_mass = s.fluid.density * d.dx * d.dx;
  d.lattice_moment = with_kernel(num.kernel, d.support, [&](auto k) { return lattice_moment(k, d.dx); });
  d.n_fluid = static_cast<long long>(d.particles_across) * d.columns;
  d.n_wall = 2LL * d.wall_layers * d.columns;
  d.channel_area = 2.0 * Z * d.length;
  d.exact_counts = true;
  if (s.geometry == GeometryKind::valve) resolve_valve(s, d);

  // Velocity scale and sound speed: c0 >= u_max / Mach (weak compressibility) and the
  // viscous criterion c0^2 >= nu u_max / (Z delta) of Morris et al. (1997) with the
  // density variation delta = Mach^2.
  if (num.max_velocity) {
    d.u_max = *num.max_velocity;
    d.u_max_source = "given (numerics.max_velocity)";
  } else {
    d.u_max = expected_max_velocity(s, d, d.u_max_source);
  }
  if (!(d.u_max > 0))
    throw SceneError("forcing: the forcing drives no flow (expected max velocity 0); set a non-zero forcing or "
                     "numerics.max_velocity > 0");
  d.reynolds = d.u_max * Z / d.nu;
  if (num.sound_speed) {
    d.sound_speed = *num.sound_speed;
    d.sound_speed_source = "given (numerics.sound_speed)";
  } else {
    const double c_mach = d.u_max / num.mach;
    const double c_visc = std::sqrt(d.nu * d.u_max / (Z * num.mach * num.mach));
    d.sound_speed = std::max(c_mach, c_visc);
    d.sound_speed_source = c_mach >= c_visc ? fmt::format("u_max / Mach, Mach = {:g}", num.mach)
                                            : "viscous limit sqrt(nu u_max / (Z Mach^2))";
  }
  d.eos_B = s.fluid.density * d.sound_speed * d.sound_speed / num.eos_exponent;
  // Pressure level: none by default. A uniform level p0 does not change the flow but
  // acts through the zero-order error of the symmetric SPH gradient,
  //   p0 sum_j m_j (1/rho_i^2 + 1/rho_j^2) grad W_ij,
  // which is not zero where particle rows slide past each other: it transfers
  // momentum between the rows like an extra viscosity that grows with p0. Measured in
  // the plane channel at the valve's numbers (0.2 m/s, Z 12.5 mm, blood, 50 across,
  // cell Reynolds number 49, Poiseuille start): p0 = 28 Pa (a quarter of rho0 u_max^2,
  // the former valve default) flattened the profile to a relative L2 error of 4.2 %
  // after 2 s, p0 = 0 kept it to 0.02 %; in the 0.2 m/s valve the driving pressure
  // drop came out 2.41 Pa against OpenFOAM's 1.316 Pa (level 3; p0 = 28 Pa), and
  // 1.299 Pa with p0 = 0 (transport-velocity correction removed). The level had been
  // added to keep the 0.9 m/s valve from tearing fluid off its walls; the cause of
  // that was the transport-velocity momentum correction (see transport_velocity.cpp),
  // now removed. numerics.background_pressure can still set a level.
  d.background_pressure = num.background_pressure.value_or(0.0);

  // Volume hold. Continuity density is not tied to the area the particles fill: the
  // discrete divergence of a disordered, sheared particle set integrates to a slow
  // uniform drift of the density level (measured, coarse hard valve at 25 across:
  // the mean density fell 0.33 % in 0.3 s at rest, 1 % in 2 s of pulsatile flow with
  // the mean gauge, while the particles' spacing and wall distances stayed put). With
  // the absolute gauge that drift is a fall of the pressure level (mean 2000 Pa to
  // 234-1276 Pa in the second cycle, c0 = 20 m/s), and fluid jetting into the closed
  // valve's V then met negative absolute pressure (-990 Pa; density blow-up at t =
  // 1.49 s in a build that differed only in the order of its sums). A closed periodic
  // domain of fixed area A holds sum_i m_i / rho_i = A = M / rho0 (the particles fill
  // it at rho0: m = rho0 dx^2 on a lattice of spacing dx);
  // volume_hold scales the fluid densities by one factor each step to keep it. Where
  // the level is removed anyway (mean gauge) or set by summation, it is off by default.
  const bool continuity_density = num.density == DensityMethod::continuity;
  if (num.hold_volume && *num.hold_volume && !continuity_density)
    throw SceneError("numerics.hold_volume = true needs numerics.density = \"continuity\" (summation density sets "
                     "its own level); allowed: false with summation density");
  d.hold_volume = num.hold_volume.value_or(continuity_density && num.pressure_gauge == PressureGauge::absolute);

  // Particle regularisation: needed once the viscous diffusion over one particle
  // spacing is slower than advection across it (cell Reynolds number > 1), where
  // lattice-scale disorder is no longer damped by viscosity.
  d.cell_reynolds = d.u_max * d.dx / d.nu;
  d.transport_factor = num.transport_velocity ? *num.transport_velocity : (d.cell_reynolds > 1.0 ? 1.0 : 0.0);

  // Density diffusion (delta-SPH, D = delta h c0). Sliding particle rows make lattice-
  // scale density (acoustic) noise; where the cell Reynolds number exceeds 1 viscosity
  // no longer damps it, and in the Stokes layers of Womersley flow (alpha 17, 98
  // across, periodic start) it seeded a growing disturbance that stopped the run at
  // t = 0.36 s with the usual delta = 0.1, at 0.86 s with 0.3, while delta = 0.6 and 1
  // ran cleanly (1 and 2 cycles; the linearised Navier-Stokes equations about the same
  // flow damp every wavelength that fits the box, so that growth is numerical). The
  // diffusion only acts on density differences at the particle scale: with delta = 1
  // the two-cycle profile errors were 0.15-0.22 % at the velocity peaks.
  // Needed was delta > 0.3 (<= 0.6) there, and for the start from rest (peak 1.8 m/s,
  // cell Reynolds number 140) delta > 1.2 (<= 2; 1 stopped at 0.53 s): the delta
  // needed grows with the cell Reynolds number, so delta = Re_cell / 70, at least the
  // usual 0.1 and at most 2 (the explicit bound below then takes dt to 0.55 of the
  // acoustic limit).
  d.density_diffusion =
      continuity_density ? num.density_diffusion.value_or(std::clamp(d.cell_reynolds / 70.0, 0.1, 2.0)) : 0.0;
  d.laplacian_eigenvalue = with_kernel(num.kernel, d.support, [&](auto k) {
    return lattice_laplacian_max_eigenvalue(k, d.dx, num.gradient_normalization ? d.lattice_moment : 1.0);
  });
  const double diffusivity = d.density_diffusion * d.h * d.sound_speed;  // D [m^2/s]

  // Acoustic limit. The linearised SPH acoustic system oscillates at omega(k) = c0 |S(k)|
  // (S the symbol of the normalised SPH gradient, sph/lattice_moment.hpp), and velocity
  // Verlet keeps it bounded for dt omega_max <= 2, with advection: dt <= 2 / ((c0 +
  // u_max) S_max) = 1.76 h / (c0 + u_max) for Wendland C2 at 2.6 dx. The step is half
  // of that by default, cfl_acoustic = 1 / (h S_max) (0.881 there; Monaghan's usual
  // 0.25 is 0.14 of the bound). Measured in the benchmark channel (4 Z box, 50 across,
  // Mach 0.1, 20 s from the exact profile): steady error 0.020 % at 0.25, the same at
  // 0.75, 1.0 and 1.25 h / (c0 + u_max) (with the transport velocity's rate held, below),
  // density blow-up at 1.5 -- 0.71-0.85 of the linear bound, the particle disorder and
  // the walls take the rest; half the bound leaves a margin of 1.4 to 1.7 on that.
  d.gradient_symbol = with_kernel(num.kernel, d.support, [&](auto k) {
    return lattice_gradient_max_symbol(k, d.dx, num.gradient_normalization ? d.lattice_moment : 1.0);
  });
  const double cfl_verlet = 2.0 / (d.h * d.gradient_symbol);  // the linear bound as h / (c0 + u_max)
  d.cfl_acoustic = num.cfl_acoustic.value_or(0.5 * cfl_verlet);
  if (d.cfl_acoustic > cfl_verlet && !num.beyond_limits)
    throw SceneError(fmt::format("numerics.cfl_acoustic = {:g} exceeds the Verlet bound {:.4g} of the acoustic "
                                 "modes for this kernel and support; allowed (0, {:.4g}]",
                                 d.cfl_acoustic, cfl_verlet, cfl_verlet));
  d.dt_acoustic = d.cfl_acoustic * d.h / (d.sound_speed + d.u_max);

  // The explicit fluid-leaflet coupling (added mass). A leaflet of mass m_s = rho_s d
  // per area pushed by delta into the fluid meets a pressure ~ rho_f c0^2 delta / dx
  // from the particles within reach (the fluid's lattice-scale acoustic stiffness): a
  // mode omega = c0 sqrt(rho_f / (dx m_s)) that the once-per-step fluid force on the
  // chain must resolve. Measured (dt omega at the failure / where it ran through):
  // tests/integration/scenes/valve_mass_spring.toml (c0 = 3.26 m/s, dx = 0.5 mm,
  // 0.02 s) failed at 0.55 / 0.67 / 0.76 (rho_s 150 at 4.5e-5 s, 250 at 7.0e-5 s, 1000
  // at 1.6e-4 s) and ran at 0.48 / 0.61 / 0.38 (200, 300, 1000 at 8e-5 s); the hard
  // valve at 25 across (c0 = 20 m/s, dx = 1 mm, two cycles) failed at 0.48 (t = 1.45 s,
  // closed) and ran at 0.30. The failing m_s grows with dt roughly as this mode says
  // (as dt^2), from about a quarter of its Verlet bound dt omega = 2 (the leaflet's
  // wall layers and both faces add to the stiffness). The limit is half the lowest
  // failure: dt <= 0.25 / omega.
  // Two leaflets can close on the fluid between them (the closed valve; leaflets
  // folded flat onto each other by the backflow, one fluid row between the faces, held
  // by the contact): the film's stiffness then acts on their relative motion, of
  // reduced mass m_s / 2, omega_pair = sqrt(2) omega, and the limit holds for that
  // mode: dt <= 0.25 / omega_pair. Measured at 100 across (intermediate valve, the
  // leaflets folded onto each other with 25-64 bead pairs in contact at t = 0.47 s,
  // from the same state at 0.4 s): the fluid row between them reached 3.01 % at
  // dt omega_pair = 0.34 (6.04e-6 s) and ran through at 0.25 (4.42e-6 s), 0.23
  // (4.0e-6 s) and 0.11 (forward Euler, 2.01e-6 s); at 25 across the three valves ran
  // two cycles at 0.35 (session 28).
  //
  // The pair mode needs the film: fluid within reach of both leaflets' faces, i.e. a
  // surface gap below two kernel supports. With numerics.leaflet_gap_step (default) the
  // step follows the gap (integrator/simulation.cpp, chosen before each step from the
  // beads): the pair limit while two leaflets are within film_gap = 2 r_c + dx of each
  // other (one spacing of margin: at 1 m/s a leaflet closes a spacing in ~40 steps),
  // the one-leaflet limit 0.25 / omega = sqrt(2) dt_added_mass otherwise. The open
  // valve then runs at the next limit (density diffusion at 100 across: 6.04e-6 s
  // instead of 4.42e-6 s), which session 28 ran to the first closure and the hard valve
  // through two cycles; a leaflet against the channel wall meets the one-leaflet mode
  // (the wall does not move).
  const bool flexible_leaflets = s.geometry == GeometryKind::valve && s.membrane.model == MembraneModel::mass_spring;
  //
  // The impedance step (numerics.leaflet_impedance, off by default; membrane/
  // leaflet_coupling.hpp) puts the fluid's acoustic response to a bead's velocity
  // change, -Z (V - V_seen) with Z = 2 rho_f c0 l, implicitly into the chain's
  // sub-steps. Without it the light leaflet of valve_mass_spring.toml (rho_s = 150,
  // 0.02 s) failed between 3.5e-5 and 4.0e-5 s; with it the same ran at 8e-5 s (dt
  // omega_pair = 1.39), and a 1 kg/m^3 leaflet at 5.42e-5 s (11.3). It does not remove
  // the film mode: the intermediate valve at 25 across ran two cycles at 1.8e-5 s (0.51;
  // the explicit kicks failed there at the first closure) but failed at 2.4e-5 s (0.68);
  // at 100 across it failed at 1.2e-5 s (0.68, t = 0.4735 s, where the explicit kicks
  // failed at 0.34) and, at 0.34 (6.01e-6 s), at t = 0.627 s, still folded (the
  // explicit kicks at 0.25 ran the whole cycle, session 32). So the step keeps
  // dt omega_pair <= 0.25 with either coupling (session 33).
  d.dt_added_mass = d.dt_added_mass_apart = kInf;
  if (flexible_leaflets) {
    d.membrane = resolve_membrane(s, d.dx, d.u_max);
    const double m_s = d.membrane.mass_per_length;  // [kg/m^2]
    d.membrane.impedance_rate = num.leaflet_impedance ? 2.0 * s.fluid.density * d.sound_speed / m_s : 0.0;
    d.dt_added_mass = kAddedMassStepFactor * std::sqrt(d.dx * m_s / (2.0 * s.fluid.density)) / d.sound_speed;
    d.dt_added_mass_apart = std::sqrt(2.0) * d.dt_added_mass;
  }
  const bool gap_step = flexible_leaflets && num.leaflet_gap_step && !num.dt;

  // The other limits (Morris, Fox & Zhu 1997), and for the explicit density diffusion
  // 80 % of the forward-Euler bound dt <= 2 / (D lambda_max) of the lattice Laplacian
  // (for delta = 1, Wendland C2 at 2.6 dx: 0.25 h / c0), times (s^2 + s) / 2 for the
  // diffusion advanced in s Runge-Kutta-Legendre stages (sph/rkl_stages.hpp). Where
  // the forward-Euler bound is below the other limits (added mass included), s is the
  // fewest stages that lift it to them, but at most kMaxDerivedDiffusionStages = 2:
  // every stage is one more sweep of the diffusion alone (the whole step costs one
  // sweep each of continuity and momentum and the rest), and what limits s is
  // accuracy, not cost.
  // The diffusion's job is to damp the lattice-scale density modes; per unit time
  // a mode z = dt D lambda is damped by -ln|P_s(1 - w_1 z)| / dt. Over the upper
  // spectrum (dt_FE D lambda >= 1, dt_FE the forward-Euler limit) the weakest damping
  // is, in units of 1 / dt_FE:
  // forward Euler 0.51 (at its top mode), s = 2 at 3 dt_FE 0.23 (|P_2| = 0.5 at
  // x = 0), s = 3 at 6 dt_FE 0.13 (|P_3| = 0.45 at x = +-0.45), s = 4 at 6.4 dt_FE
  // 0.13. Measured, Womersley from rest (98 across, cell Reynolds number 139, 2
  // cycles): forward Euler wall-shear amplitude +0.10 %, profiles <= 0.35 %; s = 2
  // +0.34 %, <= 0.36 % (3.0x faster); s = 3 +4.6 %, 1.8 %; s = 4 +5.5 %, 2.0 % -- the
  // weaker damping acts like a smaller delta (delta 0.3 forward Euler: +5.3 %).
  // With flexible leaflets the stages lift the step to the added-mass limit above
  // (the two leaflets' relative mode). History: at 100 across the two-stage step
  // first drove the hard valve's tips (fluid into a tip at t = 0.012 s; session 27:
  // the copies' velocity prediction V + dt/2 F / M, a loop of gain ~ dt / M, removed);
  // then the hard valve ran two cycles at 6.04e-6 s (session 28) but the intermediate
  // one stopped at its first closure (density 3.1 % between the closing tips, 0.412
  // s), so sessions 27-28 kept flexible scenes at the forward-Euler step (2.01e-6 s).
  // Session 29 found the closure's cause, the tip caps' lever (the copies beyond the
  // tip bead, membrane/leaflet_coupling.hpp), and then the folded leaflets' film,
  // which sets the limit above: 4.42e-6 s at 100 across.
  d.dt_viscous = num.cfl_viscous * d.h * d.h / d.nu;
  d.dt_force = d.max_acceleration > 0 ? num.cfl_force * std::sqrt(d.h / d.max_acceleration) : kInf;
  const double dt_diffusion_euler = diffusivity > 0 ? 1.6 / (diffusivity * d.laplacian_eigenvalue) : kInf;
  // (The stages are derived for the larger of the two steps where the step follows the
  // leaflets' gap, so that one stage count serves both.)
  const double dt_other =
      std::min({d.dt_acoustic, d.dt_viscous, d.dt_force, gap_step ? d.dt_added_mass_apart : d.dt_added_mass});
  d.diffusion_stages = num.diffusion_stages ? *num.diffusion_stages
                       : dt_diffusion_euler < dt_other
                           ? std::min(Rkl1::stages_for(dt_other / dt_diffusion_euler), kMaxDerivedDiffusionStages)
                           : 1;
  d.dt_diffusion = dt_diffusion_euler * Rkl1{d.diffusion_stages}.gain();

  d.dt_limit = std::min({d.dt_acoustic, d.dt_viscous, d.dt_force, d.dt_diffusion, d.dt_added_mass});
  d.dt_limited_by = d.dt_limit == d.dt_acoustic    ? "acoustic"
                    : d.dt_limit == d.dt_viscous   ? "viscous"
                    : d.dt_limit == d.dt_force     ? "force"
                    : d.dt_limit == d.dt_diffusion ? "density diffusion"
                                                   : "added mass";
  if (num.dt) {
    if (*num.dt > d.dt_limit * (1.0 + 1e-12) && !num.beyond_limits)
      throw SceneError(fmt::format("numerics.dt = {:g} s exceeds the stability limit {:g} s set by the {} "
                                   "criterion; allowed (0, {:g}] s",
                                   *num.dt, d.dt_limit, d.dt_limited_by, d.dt_limit));
    d.dt = *num.dt;
  } else {
    d.dt = num.dt_factor * d.dt_limit;
  }
  d.dt_apart = d.dt;
  d.film_gap = 0;
  if (gap_step) {
    const double limit_apart = std::min({d.dt_acoustic, d.dt_viscous, d.dt_force, d.dt_diffusion, d.dt_added_mass_apart});
    if (limit_apart > d.dt_limit) {
      d.dt_apart = num.dt_factor * limit_apart;
      d.film_gap = 2.0 * d.support + d.dx;
    }
  }
  // The transport velocity shifts a particle by dt^2/2 b per step, i.e. it regularises
  // at a rate proportional to p_b dt. Its background pressure rho0 c0^2 (Adami et al.)
  // was calibrated at the step dt_ref = 0.25 h / (c0 + u_max); scale it by dt_ref / dt
  // so that neither a smaller step (dt_factor, or the density-diffusion bound) weakens
  // it nor a larger one strengthens it (measured: halving dt at the same p_b made the
  // Womersley start from rest stop at 0.41 s instead of 0.53 s, like halving p_b; in the
  // benchmark channel at 3 dt_ref the unscaled p_b raised the steady error from 0.020 %
  // to 0.29 %, the scaled one kept 0.020 %).
  const double dt_ref = 0.25 * d.h / (d.sound_speed + d.u_max);
  d.transport_pressure = d.transport_factor * s.fluid.density * d.sound_speed * d.sound_speed * (dt_ref / d.dt);
  if (flexible_leaflets) chain_substeps(d.membrane, d.dt);
  d.steps = static_cast<long long>(std::ceil(s.run.end_time / d.dt - 1e-9));
  d.cost_particle_steps = static_cast<double>(d.steps) * static_cast<double>(d.n_fluid + d.n_wall);
  d.probe_interval = s.output.probe_interval > 0 ? s.output.probe_interval : s.run.end_time / 1000.0;
  d.probe_interval = std::max(d.probe_interval, d.dt);
  if (s.averaging.enabled) {
    d.steady_window = s.averaging.steady_window > 0 ? s.averaging.steady_window : s.averaging.window;
    d.average_interval = s.averaging.sample_interval > 0 ? s.averaging.sample_interval : s.averaging.window / 200.0;
    d.average_interval = std::max(d.average_interval, d.dt);
  }
  return rs;
}

}  // namespace dmhs
