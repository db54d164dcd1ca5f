#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "scene/resolved_scene.hpp"
#include "sph/rkl_stages.hpp"

namespace dmhs {

std::string resolved_scene_toml(const ResolvedScene& rs) {
  const Scene& s = rs.scene;
  const DerivedParameters& d = rs.derived;
  toml::table root;
  root.insert("scene", toml::table{{"name", s.name}, {"description", s.description}});
  root.insert("fluid", toml::table{{"density", s.fluid.density}, {"viscosity", s.fluid.viscosity}});
  const bool valve = s.geometry == GeometryKind::valve;
  root.insert("geometry", toml::table{{"type", valve ? "valve" : "channel"},
                                      {"half_width", s.channel.half_width},
                                      {"length", d.length}});
  if (valve)
    root.insert("valve", toml::table{{"chamber_radius", s.valve.chamber_radius},
                                     {"leaflet_length", s.valve.leaflet_length},
                                     {"leaflet_thickness", s.valve.leaflet_thickness},
                                     {"opening_angle", s.valve.opening_angle * 180.0 / std::numbers::pi},
                                     {"root_fillet_radius", s.valve.root_fillet_radius}});
  toml::table forcing{{"type", to_string(s.forcing.kind)}};
  switch (s.forcing.kind) {
    case ForcingKind::constant: forcing.insert("acceleration", d.g0); break;
    case ForcingKind::sinusoidal:
      forcing.insert("amplitude", d.g0);
      forcing.insert("frequency", s.forcing.frequency);
      forcing.insert("phase", s.forcing.phase);
      break;
    case ForcingKind::flux_controlled:
      forcing.insert("mean_velocity", s.forcing.mean_velocity);
      forcing.insert("response_time", d.flux_response_time);
      break;
  }
  root.insert("forcing", forcing);
  toml::table initial{{"velocity", to_string(s.initial.velocity)}};
  if (s.initial.velocity == InitialVelocity::file)
    initial.insert("file", std::filesystem::absolute(s.initial.file).string());
  if (s.initial.position_jitter > 0) initial.insert("position_jitter", s.initial.position_jitter);
  root.insert("initial", initial);
  root.insert("resolution", toml::table{{"particles_across", d.particles_across}});
  const auto& n = s.numerics;
  root.insert("numerics", toml::table{{"kernel", to_string(n.kernel)},
                                      {"support_factor", n.support_factor},
                                      {"gradient_normalization", n.gradient_normalization},
                                      {"density", to_string(n.density)},
                                      {"density_diffusion", d.density_diffusion},
                                      {"diffusion_stages", d.diffusion_stages},
                                      {"sound_speed", d.sound_speed},
                                      {"max_velocity", d.u_max},
                                      {"mach", n.mach},
                                      {"dt", d.dt},
                                      {"cfl_acoustic", d.cfl_acoustic},
                                      {"cfl_viscous", n.cfl_viscous},
                                      {"cfl_force", n.cfl_force},
                                      {"background_pressure", d.background_pressure},
                                      {"transport_velocity", d.transport_factor},
                                      {"wall_velocity", n.wall_velocity == WallVelocity::adami ? "adami" : "quadratic"},
                                      {"pressure_gauge", n.pressure_gauge == PressureGauge::mean ? "mean" : "absolute"},
                                      {"hold_volume", d.hold_volume},
                                      {"eos_exponent", n.eos_exponent},
                                      {"wall_layers", d.wall_layers},
                                      {"skin_factor", n.skin_factor},
                                      {"max_density_deviation", n.max_density_deviation},
                                      {"guard_interval", n.guard_interval},
                                      {"leaflet_gap_step", n.leaflet_gap_step},
                                      {"fluid_windows", n.fluid_windows},
                                      {"leaflet_impedance", n.leaflet_impedance},
                                      {"beyond_limits", n.beyond_limits}});
  if (valve) {
    root["numerics"].as_table()->insert("relaxation_steps", d.relaxation_steps);
    root["numerics"].as_table()->insert("density_relaxation_steps", d.density_relaxation_steps);
  }
  root.insert("run", toml::table{{"end_time", s.run.end_time},
                                 {"seed", static_cast<int64_t>(s.run.seed)},
                                 {"threads", s.run.threads},
                                 {"checkpoint_interval", s.run.checkpoint_interval}});
  root.insert("output", toml::table{{"snapshots", s.output.snapshots}, {"probe_interval", d.probe_interval}});
  toml::array times;
  for (double t : s.reference.times) times.push_back(t);
  root.insert("reference", toml::table{{"exact", s.reference.exact}, {"times", times}, {"fit_window", s.reference.fit_window}});
  if (s.averaging.enabled) {
    toml::table a{{"window", s.averaging.window},
                  {"steady_window", d.steady_window},
                  {"steady_tolerance", s.averaging.steady_tolerance},
                  {"sample_interval", d.average_interval},
                  {"stop_when_done", s.averaging.stop_when_done}};
    if (s.averaging.start) a.insert("start", *s.averaging.start);
    root.insert("averaging", a);
  }
  if (valve) {
    const auto& m = s.membrane;
    toml::table t{{"model", to_string(m.model)}};
    if (m.model == MembraneModel::mass_spring) {
      // The stiffness as the chain at this run's spacing uses it (re-running the
      // resolved scene gives the same chain).
      t.insert("k_bond", d.membrane.k_bond);
      t.insert("k_hinge", d.membrane.k_hinge);
      t.insert("k_spacing", d.membrane.spacing);
      t.insert("density", d.membrane.solid_density);
    }
    root.insert("membrane", t);
  }
  root.insert("foam", toml::table{{"boundary", s.foam.boundary},
                                  {"inlet_length", s.foam.inlet_length},
                                  {"outlet_length", s.foam.outlet_length},
                                  {"inlet_profile", s.foam.inlet_profile},
                                  {"max_courant", s.foam.max_courant},
                                  {"fixed_time_step", s.foam.fixed_time_step},
                                  {"level", s.foam.level},
                                  {"end_time", s.foam.end_time}});
  root.insert("derived", toml::table{{"dx", d.dx},
                                     {"length", d.length},
                                     {"columns", d.columns},
                                     {"support_radius", d.support},
                                     {"smoothing_length", d.h},
                                     {"skin", d.skin},
                                     {"cell_size", d.cell_size},
                                     {"particle_mass", d.particle_mass},
                                     {"lattice_moment", d.lattice_moment},
                                     {"kinematic_viscosity", d.nu},
                                     {"g0", d.g0},
                                     {"omega", d.omega},
                                     {"max_acceleration", d.max_acceleration},
                                     {"u_max", d.u_max},
                                     {"u_max_source", d.u_max_source},
                                     {"reynolds_half_width", d.reynolds},
                                     {"womersley_number", d.womersley},
                                     {"stokes_layer", d.stokes_layer},
                                     {"viscous_time_D2_over_nu", d.viscous_time},
                                     {"sound_speed_source", d.sound_speed_source},
                                     {"eos_B", d.eos_B},
                                     {"cell_reynolds", d.cell_reynolds},
                                     {"transport_pressure", d.transport_pressure},
                                     {"dt_acoustic", d.dt_acoustic},
                                     {"dt_viscous", d.dt_viscous},
                                     {"dt_force", std::isinf(d.dt_force) ? -1.0 : d.dt_force},
                                     {"dt_density_diffusion", std::isinf(d.dt_diffusion) ? -1.0 : d.dt_diffusion},
                                     {"dt_added_mass", std::isinf(d.dt_added_mass) ? -1.0 : d.dt_added_mass},
                                     {"dt_added_mass_apart", std::isinf(d.dt_added_mass_apart) ? -1.0 : d.dt_added_mass_apart},
                                     {"dt_apart", d.dt_apart},
                                     {"film_gap", d.film_gap},
                                     {"laplacian_max_eigenvalue", d.laplacian_eigenvalue},
                                     {"gradient_max_symbol", d.gradient_symbol},
                                     {"dt_limit", d.dt_limit},
                                     {"dt_limited_by", d.dt_limited_by},
                                     {"steps", d.steps},
                                     {"n_fluid", d.n_fluid},
                                     {"n_wall", d.n_wall},
                                     {"n_leaflet", d.n_leaflet},
                                     {"particle_counts", d.exact_counts ? "counted" : "estimated"},
                                     {"cost_particle_steps", d.cost_particle_steps}});
  std::ostringstream os;
  os << "# Resolved by dmhs: every derived parameter made explicit. [derived] is informational.\n";
  os << root << "\n";
  return os.str();
}

std::string describe(const ResolvedScene& rs) {
  const Scene& s = rs.scene;
  const DerivedParameters& d = rs.derived;
  std::string o;
  auto line = [&o](const std::string& l) { o += l + "\n"; };
  line(fmt::format("scene '{}': {}", s.name, s.description));
  line(fmt::format("  fluid           rho0 = {:g} kg/m^3, mu = {:g} Pa s, nu = {:.4g} m^2/s", s.fluid.density,
                   s.fluid.viscosity, d.nu));
  line(fmt::format("  channel         Z = {:g} m, periodic length = {:.6g} m ({} columns)", s.channel.half_width,
                   d.length, d.columns));
  if (s.geometry == GeometryKind::valve)
    line(fmt::format("  valve           chamber R = {:g} m, leaflets L = {:g} m, t = {:g} m, opening angle {:g} deg, "
                     "root fillet {:g} m; set-up relaxation {} + {} (density) steps",
                     s.valve.chamber_radius, s.valve.leaflet_length, s.valve.leaflet_thickness,
                     s.valve.opening_angle * 180.0 / std::numbers::pi, s.valve.root_fillet_radius,
                     d.relaxation_steps, d.density_relaxation_steps));
  switch (s.forcing.kind) {
    case ForcingKind::constant: line(fmt::format("  forcing         constant g = {:g} m/s^2", d.g0)); break;
    case ForcingKind::sinusoidal:
      line(fmt::format("  forcing         g0 sin(2 pi f t + phi): g0 = {:.6g} m/s^2, f = {:g} Hz, phi = {:g} rad", d.g0,
                       s.forcing.frequency, s.forcing.phase));
      line(fmt::format("                  Womersley number {:.3g}, Stokes layer {:.4g} m", d.womersley,
                       d.stokes_layer));
      break;
    case ForcingKind::flux_controlled:
      line(fmt::format("  forcing         flux-controlled, mean velocity {:g} m/s, response time {:.4g} s",
                       s.forcing.mean_velocity, d.flux_response_time));
      break;
  }
  line(fmt::format("  initial         {}", to_string(s.initial.velocity)));
  line(fmt::format("  resolution      dx = {:.6g} m, {} particles across 2Z", d.dx, d.particles_across));
  line(fmt::format("  kernel          {}, support r_c = {:.4g} m ({:g} dx), h = r_c/2 = {:.4g} m, skin {:.3g} m",
                   to_string(s.numerics.kernel), d.support, s.numerics.support_factor, d.h, d.skin));
  line(fmt::format("  operators       {}", s.numerics.gradient_normalization
                                           ? fmt::format("normalised per particle: viscosity by the kernel-moment "
                                                         "tensor A_i, continuity and pressure by tr(A_i)/2 "
                                                         "(lattice value 1/C0, C0 = {:.5f})", d.lattice_moment)
                                           : fmt::format("plain (LAMMPS-style); lattice moment C0 = {:.5f}",
                                                         d.lattice_moment)));
  line(fmt::format("  density         {}{}; Tait gamma = {:g}, B = {:.6g} Pa, background p = {:g} Pa",
                   to_string(s.numerics.density),
                   s.numerics.density == DensityMethod::continuity && d.density_diffusion > 0
                       ? fmt::format(" with delta-SPH diffusion, delta = {:g}", d.density_diffusion)
                       : std::string(),
                   s.numerics.eos_exponent, d.eos_B, d.background_pressure));
  if (d.hold_volume)
    line("  volume          density level held to the fluid's volume: sum m/rho = M/rho0 every step");
  if (d.transport_factor > 0)
    line(fmt::format("  regularisation  transport velocity (Adami et al. 2013), background pressure {:.6g} Pa "
                     "= {:g} rho0 c0^2{}; cell Reynolds number u_max dx/nu = {:.3g}",
                     d.transport_pressure, d.transport_factor,
                     fmt::format(" x dt_ref/dt = {:.3g}, dt_ref = 0.25 h/(c0 + u_max)",
                                 d.transport_pressure / (d.transport_factor * s.fluid.density * d.sound_speed *
                                                         d.sound_speed)),
                     d.cell_reynolds));
  else
    line(fmt::format("  regularisation  none (cell Reynolds number u_max dx/nu = {:.3g} <= 1)", d.cell_reynolds));
  line(fmt::format("  velocity scale  u_max = {:.6g} m/s ({}), Re(Z) = {:.4g}", d.u_max, d.u_max_source, d.reynolds));
  line(fmt::format("  sound speed     c0 = {:.6g} m/s ({}), Mach = {:.3g}", d.sound_speed, d.sound_speed_source,
                   d.u_max / d.sound_speed));
  line(fmt::format("  time step       dt = {:.6g} s, limited by the {} criterion", d.dt, d.dt_limited_by));
  if (s.numerics.beyond_limits)
    line(fmt::format("  BEYOND LIMITS   numerics.beyond_limits = true (stability maps): dt = {:.3g} x the limit, "
                     "Mach {:.3g}; the run may fail by design",
                     d.dt / d.dt_limit, d.u_max / d.sound_speed));
  const auto finite = [](double v) { return std::isinf(v) ? std::string("inf") : fmt::format("{:.4g}", v); };
  line(fmt::format("                  acoustic {:.4g} s, viscous {:.4g} s, force {} s, density diffusion {} s{}",
                   d.dt_acoustic, d.dt_viscous, finite(d.dt_force), finite(d.dt_diffusion),
                   d.diffusion_stages > 1
                       ? fmt::format(" ({} Runge-Kutta-Legendre stages: {:g} x the forward-Euler bound)",
                                     d.diffusion_stages, Rkl1{d.diffusion_stages}.gain())
                       : std::string()));
  if (!std::isinf(d.dt_added_mass))
    line(fmt::format("                  added mass ({} leaflet coupling) {:.4g} s = {:g} sqrt(dx rho_s d / "
                     "(2 rho_f)) / c0{}",
                     d.membrane.impedance_rate > 0 ? "impedance-stepped" : "explicit", d.dt_added_mass,
                     kAddedMassStepFactor,
                     d.membrane.impedance_rate > 0
                         ? fmt::format(" (numerics.leaflet_impedance: zeta = 2 rho_f c0 / (rho_s d) = {:.4g} 1/s)",
                                       d.membrane.impedance_rate)
                         : std::string()));
  if (d.film_gap > 0)
    line(fmt::format("                  the step follows the leaflets' gap (numerics.leaflet_gap_step): dt = {:.4g} s "
                     "while two leaflets are within {:.3g} m (2 r_c + dx) of each other, else {:.4g} s (one-leaflet "
                     "added mass {:.4g} s = sqrt(2) x the above)",
                     d.dt, d.film_gap, d.dt_apart, d.dt_added_mass_apart));
  line(fmt::format("                  acoustic = {:.3g} h/(c0 + u_max) ({}), the Verlet bound of the lattice's "
                   "acoustic modes {:.3g} h/(c0 + u_max)",
                   d.cfl_acoustic, s.numerics.cfl_acoustic ? "numerics.cfl_acoustic" : "half",
                   2.0 / (d.h * d.gradient_symbol)));
  line(fmt::format("  particles       {} fluid + {} wall ({} layers{}) = {}{}", d.n_fluid, d.n_wall, d.wall_layers,
                   d.n_leaflet > 0 ? fmt::format(", {} in the leaflets", d.n_leaflet) : std::string(),
                   d.n_fluid + d.n_wall, d.exact_counts ? "" : " (estimated from the areas)"));
  if (s.geometry == GeometryKind::valve && s.membrane.model == MembraneModel::mass_spring) {
    // Both sides of the chain-to-plate mapping EA = 2 k_b l, EI = 2 k_a l.
    const MembraneDerived& m = d.membrane;
    line(fmt::format("  membrane        mass-spring chain, {} free beads per leaflet at l = {:.4g} m; from {}",
                     m.free_beads, m.spacing, m.stiffness_source));
    line(fmt::format("                  continuum: EA = {:.5g} N/m, EI = F = {:.5g} N m  <->  chain: k_b = EA/(2 l) = "
                     "{:.5g} N/m^2, k_a = EI/(2 l) = {:.5g} N",
                     m.EA, m.EI, m.k_bond, m.k_hinge));
    line(fmt::format("                  plate of the chain: d = sqrt(12 k_a/k_b) = {:.4g} m (leaflet {:.4g} m), E' = "
                     "2 k_b l/d = {:.5g} Pa; rho_s {:g} kg/m^3, first frequency in vacuum {:.4g} Hz",
                     m.thickness_equivalent, s.valve.leaflet_thickness, m.modulus_equivalent, m.solid_density,
                     m.frequency_vacuum));
    line(fmt::format("                  chain step limit {:.4g} s: {}", m.dt_limit,
                     m.substeps > 1 ? fmt::format("{} chain sub-steps per fluid step (the chain's limit is active)",
                                                  m.substeps)
                                    : std::string("one chain step per fluid step (the fluid's limit is active)")));
    line(fmt::format("                  groups (U = {:.4g} m/s, f = {:g} Hz, d = {:.4g} m): Re = {:.5g}, N_f = {:.5g}, "
                     "N_R = Re N_f = {:.5g}",
                     s.forcing.peak_velocity.value_or(d.u_max), s.forcing.frequency, m.thickness_equivalent,
                     m.reynolds_peak, m.n_f, m.n_r));
    line(fmt::format("                  contact: r_c = t + dx = {:.4g} m, k_c = {:.4g} N/m^2, "
                     "wall clearance t/2 + dx = {:.4g} m",
                     m.contact_distance, m.contact_stiffness, m.wall_clearance));
    line(fmt::format("                  dashpots: stiffness-proportional, beta = 2 zeta / omega_max = {:.4g} s (zeta = 1/2 "
                     "on the fastest mode, omega_max dt = {:.3g}): c_b = {:.4g} N s/m^2, c_a = {:.4g} N s",
                     m.damping_beta, m.omega_max * d.dt, m.bond_damping, m.hinge_damping));
  }
  if (s.averaging.enabled)
    line(fmt::format("  averaging       window {:g} s from {}, samples every {:.4g} s", s.averaging.window,
                     s.averaging.start ? fmt::format("t = {:g} s", *s.averaging.start)
                                       : fmt::format("statistical steadiness (two {:g} s windows within {:g} %)",
                                                     d.steady_window, 100 * s.averaging.steady_tolerance),
                     d.average_interval));
  line(fmt::format("  run             end time {:g} s = {:.3g} D^2/nu, {}{} steps, cost {}{:.4g} particle-steps",
                   s.run.end_time, s.run.end_time / d.viscous_time, d.film_gap > 0 ? "at most " : "", d.steps,
                   d.film_gap > 0 ? "at most " : "", d.cost_particle_steps));
  if (d.film_gap > 0)
    line(fmt::format("                  ({} steps if the leaflets never come within the film gap)",
                     static_cast<long long>(std::ceil(s.run.end_time / d.dt_apart - 1e-9))));
  if (d.u_max / d.sound_speed > 0.1 + 1e-9)
    line(fmt::format("  WARNING         Mach {:.3g} > 0.1: compressibility errors and instability are likely",
                     d.u_max / d.sound_speed));
  return o;
}

}  // namespace dmhs
