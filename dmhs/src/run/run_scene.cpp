#include "run/run_scene.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>

#include "analysis/channel_reference.hpp"
#include "analysis/flow_measures.hpp"
#include "analysis/harmonic_fit.hpp"
#include "analysis/shear_stress.hpp"
#include "analysis/wall_viscous_force.hpp"
#include "analysis/wall_traction.hpp"
#include "core/version.hpp"
#include "integrator/simulation.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/vtk_snapshot.hpp"
#include "run/initial_state.hpp"
#include "run/progress.hpp"
#include "run/leaflet_series.hpp"
#include "run/valve_outputs.hpp"

namespace dmhs {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// Relative L2 error of the fluid x-velocity against u_exact(y) at one time:
///   e = ||u - u_ex|| / ||u_ex||  over all fluid particles,
/// and the same difference normalised by the peak exact speed (meaningful near flow reversal).
json profile_error(const ParticleSet& ps, const ChannelReference& ref, double t) {
  double num = 0, den = 0, peak = 0, linf = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::fluid) continue;
    const double ue = ref.velocity(ps.y[i], t);
    const double d = ps.vx[i] - ue;
    num += d * d;
    den += ue * ue;
    peak = std::max(peak, std::abs(ue));
    linf = std::max(linf, std::abs(d));
    ++n;
  }
  json j;
  j["time_s"] = t;
  j["rel_l2"] = den > 0 ? std::sqrt(num / den) : 0.0;
  j["rms_over_peak"] = peak > 0 ? std::sqrt(num / static_cast<double>(n)) / peak : 0.0;
  j["max_abs_error_m_per_s"] = linf;
  j["exact_peak_m_per_s"] = peak;
  return j;
}

/// Mean velocity of each fluid particle row (bins of width dx across the channel).
std::vector<std::pair<double, double>> row_profile(const ParticleSet& ps, double Z, double dx, int rows) {
  std::vector<double> sy(rows, 0), su(rows, 0);
  std::vector<int> c(rows, 0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::fluid) continue;
    const int r = std::clamp(static_cast<int>((ps.y[i] + Z) / dx), 0, rows - 1);
    sy[r] += ps.y[i];
    su[r] += ps.vx[i];
    ++c[r];
  }
  std::vector<std::pair<double, double>> p;
  for (int r = 0; r < rows; ++r)
    if (c[r]) p.emplace_back(sy[r] / c[r], su[r] / c[r]);
  return p;
}

/// A fluid particle on the wrong side of a leaflet stops the run (integrator/leaflet_crossings.hpp).
std::optional<Diagnosis> leaflet_crossing_diagnosis(const Simulation& sim) {
  const auto& c = sim.crossings();
  if (c.total() == 0 || !c.first()) return std::nullopt;
  const LeafletCrossing& e = *c.first();
  return Diagnosis{fmt::format("{} fluid particle(s) crossed a leaflet (first through leaflet {}, {})", c.total(),
                               e.leaflet, e.leaflet == 0 ? "upper" : "lower"),
                   fmt::format("fluid particle id {} found at (x, y) = ({:.6g}, {:.6g}) m on the far face", e.id, e.x,
                               e.y),
                   fmt::format("t = {:.6g} s (step {})", e.time, sim.steps()),
                   "the leaflet's wall pressure could not hold the fluid off it: the leaflet moved or bent faster "
                   "than a spacing per acoustic time, or it is thinner than the kernel support needs -- refine the "
                   "resolution, lower numerics.dt_factor, or stiffen the membrane",
                   "fluid crossing a leaflet",
                   "leaflet too thin or too fast"};
}

std::string fingerprint(const ResolvedScene& rs) {
  return fmt::format("{:x}", std::hash<std::string>{}(resolved_scene_toml(rs)));
}

}  // namespace

RunResult run_scene(const ResolvedScene& rs, const RunOptions& opt) {
  const int threads = opt.threads > 0 ? opt.threads : rs.scene.run.threads;
  if (threads > 0) omp_set_num_threads(threads);
  const auto& d = rs.derived;
  const auto& s = rs.scene;
  const double Z = s.channel.half_width;
  const bool write = !opt.out_dir.empty();
  const fs::path out = opt.out_dir;
  const auto reference = s.reference.exact ? channel_reference(rs) : std::nullopt;

  Simulation sim(rs, initial_profile(rs));
  std::optional<InitialStateReport> mapped;
  if (s.initial.velocity == InitialVelocity::file && !opt.resume) mapped = apply_initial_file(sim, s.initial.file);
  StabilityGuard guard(rs, sim.geometry());

  RunResult result;
  ProbeTable& probes = result.probes;
  probes.columns = {"time_s", "step", "g_x_m_per_s2", "bulk_velocity_m_per_s", "centreline_velocity_m_per_s",
                    "wall_shear_lower_pa", "wall_shear_upper_pa", "max_density_deviation", "kinetic_energy_j_per_m",
                    "max_speed_m_per_s", "transverse_velocity_rms_m_per_s"};
  if (reference) probes.columns.insert(probes.columns.end(), {"centreline_exact_m_per_s", "wall_shear_exact_pa"});
  std::optional<ValveOutputs> valve;
  if (s.geometry == GeometryKind::valve) {
    valve.emplace(rs, sim);
    const auto c = valve->probe_columns();
    probes.columns.insert(probes.columns.end(), c.begin(), c.end());
  }
  json records = json::array();  // per reference time
  std::string profiles_csv = "time_s,y_m,u_particles_m_per_s,u_exact_m_per_s\n";
  std::optional<LeafletSeries> leaflet_series;
  if (sim.leaflets()) leaflet_series.emplace(rs);
  std::string leaflets_csv = leaflet_series ? leaflet_series->header() : std::string();
  PvdSeries pvd(out / "particles.pvd");

  long long next_snapshot = 0, next_reference = 0;
  double next_probe = 0, next_checkpoint = s.run.checkpoint_interval > 0 ? s.run.checkpoint_interval : 1e300;
  const double t_end = s.run.end_time;
  auto snapshot_time = [&](long long k) { return s.output.snapshots > 0 ? t_end * static_cast<double>(k) / s.output.snapshots : 1e300; };
  auto reference_time = [&](long long k) {
    return k < static_cast<long long>(s.reference.times.size()) ? s.reference.times[k] : 1e300;
  };

  const FlowMeasures initial = measure_flow(sim.particles(), s.fluid.density, d.dx);

  if (opt.resume) {
    CheckpointData c = read_checkpoint(out / "checkpoint.bin");
    if (c.scene_fingerprint != fingerprint(rs))
      throw std::runtime_error("checkpoint.bin belongs to a different resolved scene; cannot resume");
    if (c.probe_columns != probes.columns)
      throw std::runtime_error("checkpoint.bin was written by a dmhs with other probe columns (an older version); "
                               "cannot resume: rerun the scene");
    sim.restore(std::move(c.particles), c.time, c.step, c.leaflet_state);
    sim.forcing().set_state(c.forcing_state);
    next_snapshot = c.next_snapshot;
    next_reference = c.next_reference;
    next_probe = c.next_probe_time;
    next_checkpoint = c.next_checkpoint_time;
    probes.rows = std::move(c.probe_rows);
    pvd.set_entries(std::move(c.pvd_entries));
    json saved = json::parse(c.records_json);
    records = saved["records"];
    profiles_csv = saved["profiles_csv"].get<std::string>();
    if (saved.contains("leaflets_csv")) leaflets_csv = saved["leaflets_csv"].get<std::string>();
    if (valve && saved.contains("valve")) valve->restore(saved["valve"]);
  }
  // (after the checkpoint's checks: a refused resume leaves the run's files as they were)
  if (write) {
    fs::create_directories(out / "snapshots");
    write_text_atomic(out / "scene.resolved.toml", resolved_scene_toml(rs));
  }

  auto record_probe = [&]() {
    const ParticleSet& ps = sim.particles();
    const FlowMeasures f = measure_flow(ps, s.fluid.density, d.dx);
    const WallTraction wt = wall_traction(rs, ps, sim.neighbors());
    std::vector<double> row = {sim.time(),      static_cast<double>(sim.steps()), sim.current_gx(),
                               f.bulk_velocity, f.centreline_velocity,            wt.lower,
                               wt.upper,        f.max_density_deviation,          f.kinetic_energy,
                               f.max_speed,     f.transverse_velocity_rms};
    if (reference) {
      const double t = sim.time();
      row.push_back(centreline_mean(ps, d.dx, [&](std::size_t i) { return reference->velocity(ps.y[i], t); }));
      row.push_back(s.fluid.viscosity * reference->wall_shear_rate(t));
    }
    if (valve) {
      const auto v = valve->probe_values(sim);
      row.insert(row.end(), v.begin(), v.end());
      if (leaflet_series)
        leaflets_csv += leaflet_series->row(sim, probes.columns, row);
    }
    probes.add(std::move(row));
  };
  auto take_snapshot = [&]() {
    if (write) {
      const std::string name = fmt::format("particles_{:05d}.vtp", next_snapshot);
      // The shear stress field, and the walls' viscous force on each fluid particle:
      // the comparator sums the latter along the boundary for a wall shear stress that
      // is not kernel-smoothed.
      write_particles_vtp(out / "snapshots" / name, sim.particles(), sim.time(),
                          {{"shear_stress", 1, shear_stress(rs, sim.particles(), sim.neighbors())},
                           {"wall_viscous_force", 2, wall_viscous_force(rs, sim.particles(), sim.neighbors())}});
      pvd.add(sim.time(), "snapshots/" + name);
      // The probe series so far, so that a long run can be followed (and is not lost
      // if it is killed); rewritten atomically, complete again at the end.
      probes.write_csv(out / "probes.csv");
      if (leaflet_series) write_text_atomic(out / "leaflets.csv", leaflets_csv);
    }
  };
  auto take_reference_sample = [&]() {
    const double t = sim.time();
    json j = profile_error(sim.particles(), *reference, t);
    const WallTraction wt = wall_traction(rs, sim.particles(), sim.neighbors());
    const double wss_exact = s.fluid.viscosity * reference->wall_shear_rate(t);
    j["wall_shear_pa"] = wt.mean();
    j["wall_shear_exact_pa"] = wss_exact;
    j["wall_shear_rel_error"] = wss_exact != 0 ? wt.mean() / wss_exact - 1.0 : 0.0;
    records.push_back(j);
    for (const auto& [y, u] : row_profile(sim.particles(), Z, d.dx, d.particles_across))
      profiles_csv += fmt::format("{:.10g},{:.10g},{:.10g},{:.10g}\n", t, y, u, reference->velocity(y, t));
  };
  auto save_checkpoint = [&]() {
    sim.refresh_forces();  // the state a resumed run starts from, list and forces included
    CheckpointData c;
    c.scene_fingerprint = fingerprint(rs);
    c.time = sim.time();
    c.step = sim.steps();
    c.forcing_state = sim.forcing().state();
    c.next_snapshot = next_snapshot;
    c.next_reference = next_reference;
    c.next_probe_time = next_probe;
    c.next_checkpoint_time = next_checkpoint;
    c.probe_columns = probes.columns;
    c.probe_rows = probes.rows;
    c.pvd_entries = pvd.entries();
    json saved{{"records", records}, {"profiles_csv", profiles_csv}, {"leaflets_csv", leaflets_csv}};
    if (valve) saved["valve"] = valve->state();
    c.records_json = saved.dump();
    c.particles = sim.particles();
    if (sim.leaflets()) c.leaflet_state = sim.leaflets()->state();
    write_checkpoint(out / "checkpoint.bin", c);
  };
  // Events due at the current time.
  const double eps = 1e-9 * d.dt;
  auto handle_events = [&]() {
    if (sim.time() >= next_probe - eps) {
      record_probe();
      next_probe += d.probe_interval;
    }
    while (next_snapshot <= s.output.snapshots && sim.time() >= snapshot_time(next_snapshot) - eps) {
      take_snapshot();
      ++next_snapshot;
    }
    while (reference && sim.time() >= reference_time(next_reference) - eps) {
      take_reference_sample();
      ++next_reference;
    }
  };

  Progress progress(opt.quiet ? Progress::Mode::quiet : Progress::detect(false), t_end);
  const auto wall_start = std::chrono::steady_clock::now();
  if (!opt.resume) handle_events();
  // The last state the guard passed, for last_valid.vtp after a failure: only the
  // fields the snapshot writes (a full copy of the set would add ~200 B per particle to
  // the run's resident memory).
  ParticleSet last_valid;
  keep_snapshot_fields(sim.particles(), last_valid);
  double last_valid_time = sim.time();
  const long long steps_at_start = sim.steps();
  bool averaging_complete = false;
  const double time_at_start = sim.time();

  // stop_at ends the run at the first step boundary at or after it (steps are not
  // shortened for it), so that a resumed run follows the same time grid.
  while (sim.time() < t_end - eps && sim.time() < opt.stop_at - eps) {
    const double t_event = std::min({snapshot_time(next_snapshot), reference ? reference_time(next_reference) : 1e300, t_end});
    const double h = std::min(sim.next_step_size(), t_event - sim.time());
    sim.step(h);
    const bool at_event = sim.time() >= t_event - eps;
    if (sim.steps() % s.numerics.guard_interval == 0 || at_event) {
      if (auto diag = guard.check(sim.particles(), sim.time(), sim.steps())) {
        result.ok = false;
        result.failure = diag;
        break;
      }
      if (auto diag = leaflet_crossing_diagnosis(sim)) {
        result.ok = false;
        result.failure = diag;
        break;
      }
      keep_snapshot_fields(sim.particles(), last_valid);
      last_valid_time = sim.time();
    }
    handle_events();
    if (valve) {
      valve->update(sim, probes);
      if (valve->averaging_done() && s.averaging.stop_when_done) {
        averaging_complete = true;
        if (sim.time() > last_valid_time) {  // end on a checked state
          if (auto diag = guard.check(sim.particles(), sim.time(), sim.steps())) {
            result.ok = false;
            result.failure = diag;
          }
        }
        break;
      }
    }
    if (write && sim.time() >= next_checkpoint - eps) {
      save_checkpoint();
      next_checkpoint += s.run.checkpoint_interval;
    }
    progress.update(sim.steps(), sim.time());
  }
  const bool stopped_early = result.ok && sim.time() < t_end - eps && !averaging_complete;
  if (stopped_early && write) save_checkpoint();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  progress.finish(sim.steps(), sim.time());

  // ---- metrics ----
  json& m = result.metrics;
  const FlowMeasures final_state = measure_flow(sim.particles(), s.fluid.density, d.dx);
  const long long steps_run = sim.steps() - steps_at_start;
  const double particle_steps = static_cast<double>(steps_run) * static_cast<double>(rs.n_particles());
  m["scene"] = s.name;
  m["dmhs_version"] = kVersion;
  m["status"] = !result.ok ? "failed" : stopped_early ? "stopped" : "ok";
  m["wall_time_s"] = wall;
  m["steps"] = sim.steps();
  m["steps_this_run"] = steps_run;
  m["simulated_time_s"] = sim.time();
  m["threads"] = omp_get_max_threads();
  m["particles"] = {{"fluid", d.n_fluid}, {"wall", d.n_wall}, {"leaflet", d.n_leaflet}, {"total", rs.n_particles()}};
  if (mapped)
    m["initial_state"] = {{"file", s.initial.file},
                          {"source_fluid_particles", mapped->source_fluid_particles},
                          {"source_spacing_m", mapped->source_spacing},
                          {"min_coverage", mapped->min_coverage}};
  if (valve)
    m["setup"] = {{"relaxation_steps", d.relaxation_steps},
                  {"density_relaxation_steps", d.density_relaxation_steps},
                  {"max_density_deviation_near_boundaries", sim.setup_report().worst_density_near_curved_wall}};
  m["particle_steps"] = particle_steps;
  m["particle_steps_per_second"] = wall > 0 ? particle_steps / wall : 0.0;
  m["simulated_seconds_per_wall_second"] = wall > 0 ? (sim.time() - time_at_start) / wall : 0.0;
  m["dt_s"] = d.dt;
  m["dt_over_limit"] = d.dt / d.dt_limit;
  if (d.dt_apart > d.dt) {
    // The step followed the leaflets' gap (numerics.leaflet_gap_step).
    m["dt_apart_s"] = d.dt_apart;
    m["film_gap_m"] = d.film_gap;
    m["film_step_fraction"] = steps_run > 0 ? static_cast<double>(sim.film_steps()) / static_cast<double>(steps_run) : 0.0;
  }
  if (s.membrane.model == MembraneModel::mass_spring && valve) {
    // The fluid-leaflet coupling: the impedance step or the explicit half kicks
    // (numerics.leaflet_impedance, membrane/leaflet_coupling.hpp).
    m["leaflet_coupling"] = d.membrane.impedance_rate > 0 ? "impedance" : "explicit";
    m["leaflet_impedance_rate_per_s"] = d.membrane.impedance_rate;
  }
  m["beyond_limits"] = s.numerics.beyond_limits;
  m["dt_limited_by"] = d.dt_limited_by;
  m["neighbor_list_builds"] = sim.neighbors().builds();
  // Listed entries per particle (skin included); with half rows each fluid pair once.
  m["mean_neighbors_in_list"] = static_cast<double>(sim.neighbors().pairs()) / static_cast<double>(rs.n_particles());
  m["neighbor_rows"] = sim.neighbors().full_rows() ? "full" : "half";
  // How the hot terms swept the fluid pairs at the last build (neighbors/window_sweep.hpp).
  m["fluid_pairs"] = !sim.neighbors().has_windows() ? "rows" : sim.neighbors().fluid_pairs_in_rows() ? "windows and rows" : "windows";
  m["physics_terms"] = sim.term_names();
  m["mass"] = {{"initial_kg_per_m", initial.mass},
               {"final_kg_per_m", final_state.mass},
               {"fluid_particles_initial", initial.fluid_particles},
               {"fluid_particles_final", final_state.fluid_particles},
               {"relative_change", (final_state.mass - initial.mass) / initial.mass}};
  m["max_density_deviation_final"] = final_state.max_density_deviation;
  if (result.failure) {
    m["failure"] = {{"what", result.failure->what},
                    {"where", result.failure->where},
                    {"when", result.failure->when},
                    {"likely_cause", result.failure->cause},
                    {"mode", result.failure->mode},
                    {"cause_tag", result.failure->cause_tag},
                    {"last_valid_time_s", last_valid_time}};
  }
  if (valve) {
    m["valve"] = valve->metrics(probes);
    m["valve"]["stopped_when_averaging_complete"] = averaging_complete;
    m["valve"]["leaflet_crossings"] = sim.crossings().total();
  }
  if (leaflet_series) m["leaflets"] = leaflet_series->metrics(sim, leaflets_csv);
  if (reference) {
    json r;
    r["solution"] = reference->name;
    r["profiles"] = records;
    double worst = 0;
    for (const auto& j : records) worst = std::max(worst, j["rel_l2"].get<double>());
    r["max_profile_rel_l2"] = worst;
    if (result.ok && s.forcing.kind == ForcingKind::constant) {
      // Friction balance: total wall force against the total body force M g.
      const WallTraction wt = wall_traction(rs, sim.particles(), sim.neighbors());
      const double body = final_state.mass * d.g0;
      r["friction_balance"] = {{"wall_force_n_per_m", wt.total_force},
                               {"body_force_n_per_m", body},
                               {"relative_imbalance", wt.total_force / body - 1.0}};
    }
    if (result.ok && s.forcing.kind == ForcingKind::sinusoidal && probes.rows.size() > 8) {
      const double period = 2 * std::numbers::pi / d.omega;
      const double window = s.reference.fit_window > 0 ? s.reference.fit_window : period;
      std::vector<double> tt, uc, ue, wc, we;
      const auto T = probes.series("time_s"), U = probes.series("centreline_velocity_m_per_s"),
                 UE = probes.series("centreline_exact_m_per_s"), WL = probes.series("wall_shear_lower_pa"),
                 WU = probes.series("wall_shear_upper_pa"), WE = probes.series("wall_shear_exact_pa");
      for (std::size_t k = 0; k < T.size(); ++k)
        if (T[k] >= sim.time() - window - eps) {
          tt.push_back(T[k]);
          uc.push_back(U[k]);
          ue.push_back(UE[k]);
          wc.push_back(0.5 * (WL[k] + WU[k]));
          we.push_back(WE[k]);
        }
      auto compare = [&](const std::vector<double>& a, const std::vector<double>& b) {
        const HarmonicFit fa = fit_harmonic(tt, a, d.omega), fb = fit_harmonic(tt, b, d.omega);
        return json{{"amplitude", fa.amplitude},
                    {"amplitude_exact", fb.amplitude},
                    {"amplitude_rel_error", fa.amplitude / fb.amplitude - 1.0},
                    {"phase_rad", fa.phase},
                    {"phase_exact_rad", fb.phase},
                    {"phase_error_deg", phase_difference(fa.phase, fb.phase) * 180.0 / std::numbers::pi},
                    {"fit_window_s", window},
                    {"samples", tt.size()}};
      };
      r["centreline"] = compare(uc, ue);
      r["wall_shear"] = compare(wc, we);
    }
    m["reference"] = r;
  }

  if (write) {
    probes.write_csv(out / "probes.csv");
    if (reference) write_text_atomic(out / "profiles.csv", profiles_csv);
    if (leaflet_series) write_text_atomic(out / "leaflets.csv", leaflets_csv);
    if (valve) valve->write(out);
    if (result.failure) {
      write_particles_vtp(out / "last_valid.vtp", last_valid, last_valid_time);
      write_text_atomic(out / "failure.txt", result.failure->message() + "\n");
    }
    write_text_atomic(out / "metrics.json", m.dump(2) + "\n");
  }
  return result;
}

}  // namespace dmhs
