// dmhs command line: run and check scenes.
//   dmhs run SCENE.toml --out DIR [--set section.key=value ...]
//   dmhs check SCENE.toml [--set ...] [--target-error E --sweep DIR [--family F]]
//   dmhs geometry SCENE.toml --out DIR [--set ...]
//   dmhs foam generate SCENE.toml --out CASE [--level N] [--end-time T] [--initial-from CASE] [--set ...]
//   dmhs foam run CASE [--np K]
//   dmhs compare --particles RUN --mesh CASE --out DIR (--time T | --window T0 T1 [--phase PHI PERIOD] | --steady)
//                [--method M]
//   dmhs groups SCENE.toml [--velocity U | --run DIR] [--json] [--set ...]
//   dmhs groups --table1 [FILE] [--json]
//   dmhs similarity DIR --out OUT [--level L] [--only A,B] [--startup-cycles S] [--cycles C] [--threads N]
//   dmhs stability MANIFEST.toml --out OUT [--only A,B] [--threads N] [--quiet] [--no-report]
//   dmhs sweep MANIFEST.toml --out OUT [--only A,B] [--threads N] [--quiet] [--no-report]
//   dmhs export-lammps SCENE.toml --out DIR [--leaflet K] [--steps N] [--perturb A] [--seed S] [--overwrite]
// Exit codes: 0 success, 1 bad scene or input, 2 bad command line,
// 3 simulation stopped by the stability guard (or OpenFOAM run failed), 4 output error.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "compare/comparison.hpp"
#include "core/version.hpp"
#include "foam/foam_case.hpp"
#include "io/geometry_export.hpp"
#include "io/lammps_export.hpp"
#include "membrane/leaflet_chain.hpp"
#include "particles/initial_particles.hpp"
#include "physics/physics_term.hpp"
#include "run/finished_run.hpp"
#include "run/run_scene.hpp"
#include "scene/resolved_scene.hpp"
#include "scene/scene_error.hpp"
#include "scene/scene_reader.hpp"
#include "io/atomic_file.hpp"
#include "similarity/scene_groups.hpp"
#include "similarity/similarity_study.hpp"
#include "similarity/table1_audit.hpp"
#include "stability/stability_map.hpp"
#include "stability/sweep_fit.hpp"
#include "foam_map_point.hpp"

namespace fs = std::filesystem;

namespace {

struct TargetOptions {
  double error = 0;  // 0: no target
  fs::path sweep;
  std::string family;
};

// `dmhs check --target-error E --sweep DIR`: from the sweep's fits of the scene's
// family, the resolution each method needs for E and what it is expected to cost.
void print_target(const dmhs::ResolvedScene& rs, const std::string& scene, const std::vector<std::string>& sets,
                  const TargetOptions& t) {
  namespace st = dmhs::stability;
  if (!(t.error > 0)) throw dmhs::SceneError("--target-error: must be > 0 (a relative error, e.g. 0.01)");
  if (!fs::exists(t.sweep / "sweep.json"))
    throw dmhs::SceneError(fmt::format("--sweep: {} has no sweep.json (run `dmhs sweep` first)", t.sweep.string()));
  const auto sweep = nlohmann::json::parse(dmhs::read_text_file(t.sweep / "sweep.json"));
  std::string family = t.family;
  std::vector<std::string> known;
  for (const auto& m : sweep.at("maps")) {
    known.push_back(m.at("family").get<std::string>() + " (" + m.at("scene").get<std::string>() + ")");
    if (family.empty() && m.at("scene").get<std::string>() == fs::path(scene).filename().string())
      family = m.at("family").get<std::string>();
  }
  const auto fits = st::fits_from_json(sweep);
  const auto choices = st::target_resolution(fits, family, t.error);
  if (choices.empty())
    throw dmhs::SceneError(fmt::format("--target-error: no fitted family {} in {} for this scene; give --family, "
                                       "known: {}",
                                       family.empty() ? "matches" : "'" + family + "'", t.sweep.string(),
                                       fmt::join(known, ", ")));
  const double Z = rs.scene.channel.half_width;
  // particles across 2Z for a spacing of at most h
  const auto particles_across = [&](double h) { return static_cast<long long>(std::ceil(2 * Z / h - 1e-9)); };
  fmt::print("  target error    {:g} (family {}, fits of {}):\n", t.error, family, (t.sweep / "sweep.json").string());
  for (const auto& c : choices) {
    const auto fit = std::find_if(fits.begin(), fits.end(), [&](const auto& f) { return f.map == c.map; });
    std::string res;
    if (c.solver == "openfoam") {
      const int level = std::max(0, static_cast<int>(std::ceil(std::log2(Z / (6 * c.h)) - 1e-9)));
      res = fmt::format("mesh level {} (core cells <= {:.3g} m{})", level, c.h,
                        level > 3 ? "; beyond the generator's levels 0-3" : "");
    } else {
      res = fmt::format("resolution.particles_across = {} (dx <= {:.3g} m)", particles_across(c.h), c.h);
    }
    fmt::print("    {:9} {}: expected {:.3g} s wall{} -- observed order {:.2f}, wall ~ h^{:.2f}{}\n", c.solver, res,
               c.expected_wall_s,
               c.expected_cost > 0 ? fmt::format(", {:.3g} {}", c.expected_cost,
                                                 c.solver == "openfoam" ? "cell-steps" : "particle-steps")
                                   : std::string(),
               fit->error.exponent, fit->wall.exponent,
               c.extrapolated ? " (extrapolated beyond the swept resolutions)" : "");
  }
  // A fit knows nothing of the scene's own limits: say when the scene check refuses
  // the particle resolution it names (e.g. too few particles across a leaflet), and
  // leave that choice out of the cheapest.
  const dmhs::stability::TargetChoice* cheapest = nullptr;
  for (const auto& c : choices) {
    if (c.solver != "openfoam") {
      const long long n = particles_across(c.h);
      auto with_n = sets;
      with_n.push_back(fmt::format("resolution.particles_across={}", n));
      try {
        (void)dmhs::resolve(dmhs::read_scene_file(scene, with_n));
      } catch (const dmhs::SceneError& e) {
        fmt::print("    note: the scene check refuses {} across for this scene: {}\n", n, e.what());
        continue;
      }
    }
    if (!cheapest) cheapest = &c;
  }
  if (cheapest) fmt::print("    cheapest: {} ({})\n", cheapest->solver, cheapest->map);
}

int cmd_check(const std::string& scene, const std::vector<std::string>& sets, const TargetOptions& t) {
  const dmhs::ResolvedScene rs = dmhs::with_counted_particles(dmhs::resolve(dmhs::read_scene_file(scene, sets)));
  fmt::print("{}", dmhs::describe(rs));
  fmt::print("  physics terms   {}\n", fmt::join(dmhs::terms_for(rs), ", "));
  if (t.error != 0 || !t.sweep.empty()) print_target(rs, scene, sets, t);
  return 0;
}

int cmd_run(const std::string& scene, const std::vector<std::string>& sets, const fs::path& out, int threads,
            bool quiet, bool resume, bool overwrite) {
  // Everything that can be wrong with the input is found before anything is written.
  const dmhs::ResolvedScene rs = dmhs::with_counted_particles(dmhs::resolve(dmhs::read_scene_file(scene, sets)));
  if (!resume && fs::exists(out / "metrics.json") && !overwrite)
    throw dmhs::SceneError(fmt::format("--out {}: holds the results of an earlier run; pass --overwrite to replace "
                                       "them or --resume to continue from its checkpoint",
                                       out.string()));
  if (resume && !fs::exists(out / "checkpoint.bin"))
    throw dmhs::SceneError(fmt::format("--resume: {} has no checkpoint.bin (set run.checkpoint_interval > 0)",
                                       out.string()));
  // A run continues only with the scene (and --set values) it was started with: the
  // checkpoint's state, snapshots and time grid belong to that scene. Refused here,
  // before the set-up and before anything in --out is touched.
  if (resume && !dmhs::resumable_run(out, rs)) {
    std::string diff = dmhs::scene_differences(out, rs);
    if (!diff.empty()) diff = ": " + diff;
    else if (fs::exists(out / "scene.resolved.toml")) diff = " (only derived values differ: another dmhs version)";
    else diff = " (it has no scene.resolved.toml)";
    throw dmhs::SceneError(fmt::format("--resume: {} holds a run of another scene{}; resume with the scene file and "
                                       "--set values it was started with (its {}), or start anew with --overwrite",
                                       out.string(), diff, (out / "scene.resolved.toml").string()));
  }
  if (!resume && overwrite && fs::exists(out)) {
    fs::remove_all(out / "snapshots");
    for (const char* f : {"metrics.json", "probes.csv", "profiles.csv", "particles.pvd", "failure.txt",
                          "last_valid.vtp", "checkpoint.bin", "scene.resolved.toml", "mean_fields.vtp"})
      fs::remove(out / f);
  }
  if (!quiet) fmt::print("{}", dmhs::describe(rs));
  dmhs::RunOptions opt;
  opt.out_dir = out;
  opt.quiet = quiet;
  opt.resume = resume;
  opt.threads = threads;
  const dmhs::RunResult r = dmhs::run_scene(rs, opt);
  if (!r.ok) {
    fmt::print(stderr, "dmhs: {}\n  last valid state written to {}\n", r.failure->message(),
               (out / "last_valid.vtp").string());
    return 3;
  }
  const auto& m = r.metrics;
  fmt::print("dmhs: finished {} steps in {:.3g} s ({:.3g} particle-steps/s, {} threads); results in {}\n",
             m["steps"].get<long long>(), m["wall_time_s"].get<double>(), m["particle_steps_per_second"].get<double>(),
             m["threads"].get<int>(), out.string());
  if (m.contains("reference")) {
    const auto& ref = m["reference"];
    fmt::print("  exact reference {}: max profile relative L2 error {:.3e}\n", ref["solution"].get<std::string>(),
               ref["max_profile_rel_l2"].get<double>());
  }
  return 0;
}

int cmd_geometry(const std::string& scene, const std::vector<std::string>& sets, const fs::path& out) {
  const dmhs::ResolvedScene rs = dmhs::with_counted_particles(dmhs::resolve(dmhs::read_scene_file(scene, sets)));
  dmhs::export_geometry(rs, out);
  fmt::print("dmhs: boundary curves and particle set-up of '{}' ({} fluid + {} wall particles) written to {}\n",
             rs.scene.name, rs.derived.n_fluid, rs.derived.n_wall, out.string());
  return 0;
}

int cmd_foam_generate(const std::string& scene, const std::vector<std::string>& sets, const fs::path& out, int level,
                      double end_time, bool overwrite, const fs::path& initial_from) {
  const dmhs::ResolvedScene rs = dmhs::resolve(dmhs::read_scene_file(scene, sets));
  dmhs::foam::GenerateOptions opt;
  opt.out = out;
  if (level >= 0) opt.level = level;
  if (end_time > 0) opt.end_time = end_time;
  opt.overwrite = overwrite;
  if (!initial_from.empty()) opt.initial_from = initial_from;
  const auto info = dmhs::foam::generate_case(rs, opt);
  fmt::print("dmhs foam: case '{}' ({}, level {}, {} cells, end time {:g} s) written to {}; run it with `dmhs foam "
             "run {}`\n",
             rs.scene.name, info["boundary"].get<std::string>(), info["level"].get<int>(),
             info["cells"].get<long long>(), info["end_time_s"].get<double>(), out.string(), out.string());
  return 0;
}

int cmd_foam_run(const fs::path& dir, int np, bool post_only, double until_steady) {
  const auto status = dmhs::foam::run_case({dir, np, post_only, until_steady});
  if (status["status"] != "ok") {
    fmt::print(stderr, "dmhs foam: run FAILED: {}\n  the case is kept in {} (marked by FAILED)\n",
               status["cause"].get<std::string>(), dir.string());
    return 3;
  }
  if (status.contains("warning")) fmt::print(stderr, "dmhs foam: warning: {}\n", status["warning"].get<std::string>());
  fmt::print("dmhs foam: run finished (max Courant number {:.3g}); VTK in {}\n", status["max_courant"].get<double>(),
             (dir / "VTK").string());
  return 0;
}

int cmd_compare(const dmhs::compare::CompareOptions& opt) {
  nlohmann::json j;
  try {
    j = dmhs::compare::run_comparison(opt);
  } catch (const std::runtime_error& e) {
    fmt::print(stderr, "dmhs compare: {}\n", e.what());
    return 1;
  }
  fmt::print("dmhs compare: {} cells, {:.1f} % covered; particle against mesh ({}):\n", j["coverage"]["cells"].get<long long>(),
             100 * j["coverage"]["fraction"].get<double>(), j["interpolation"]["method"].get<std::string>());
  fmt::print("  {:<24} {:>12} {:>12} {:>12}\n", "region", "|u| rel L2", "tau rel L2", "p rel L2");
  for (const auto& [region, e] : j["errors"].items()) {
    const auto& p = e["pressure_less_mean"];  // not compared in the paper variant
    fmt::print("  {:<24} {:>12.4g} {:>12.4g} {:>12}\n", region, e["velocity_magnitude"]["rel_l2"].get<double>(),
               e["shear_stress"]["rel_l2"].get<double>(),
               p.contains("rel_l2") ? fmt::format("{:.4g}", p["rel_l2"].get<double>()) : std::string("n/a"));
  }
  fmt::print("  interpolation alone (smooth 2D field, {}): rel L2 {:.3g}\n", j["interpolation"]["method"].get<std::string>(),
             j["interpolation_error"]["smooth_2d"][j["interpolation"]["method"].get<std::string>()]["rel_l2"].get<double>());
  fmt::print("  written: {}\n", (opt.out / "comparison.json").string());
  return 0;
}

}  // namespace

// One leaflet of a mass-spring valve scene as LAMMPS files, displaced from rest by a
// seeded uniform random perturbation of `perturb` bead spacings, with the time step
// half the chain's velocity-Verlet limit (membrane/mass_spring_chain.hpp).
struct ExportLammpsOptions {
  int leaflet = 0, steps = 1000;
  double perturb = 1e-3;
  long long seed = -1;  // -1: run.seed
  bool overwrite = false;
};

int cmd_export_lammps(const std::string& scene, const std::vector<std::string>& sets, const fs::path& out,
                      const ExportLammpsOptions& o) {
  const dmhs::ResolvedScene rs = dmhs::resolve(dmhs::read_scene_file(scene, sets));
  const auto spec = dmhs::membrane::leaflet_chain_spec(rs, o.leaflet);
  if (fs::exists(out / "leaflet.data") && !o.overwrite)
    throw std::runtime_error(fmt::format("--out {}: holds an earlier export; pass --overwrite", out.string()));
  auto chain = dmhs::membrane::clamped_chain(spec);
  const auto seed = o.seed >= 0 ? static_cast<std::uint64_t>(o.seed) : rs.scene.run.seed;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < chain.size(); ++i) {
    if (chain.fixed[i]) continue;
    chain.x[i] += o.perturb * spec.spacing * u(rng);
    chain.y[i] += o.perturb * spec.spacing * u(rng);
  }
  const double dt = 0.5 * dmhs::membrane::stable_time_step(chain);
  dmhs::io::write_lammps_leaflet(chain, out, {dt, o.steps, "trajectory.txt"});
  const nlohmann::json info{{"scene", rs.scene.name}, {"leaflet", o.leaflet},   {"beads", chain.size()},
                            {"free_beads", spec.free_beads}, {"spacing_m", spec.spacing}, {"k_bond", spec.k.k_bond},
                            {"k_hinge", spec.k.k_hinge},     {"dt_s", dt},              {"steps", o.steps},
                            {"perturbation_spacings", o.perturb}, {"seed", seed}};
  std::ofstream(out / "dmhs_leaflet.json") << info.dump(2) << "\n";
  fmt::print("dmhs export-lammps: {} beads (k_b {:.5g} N/m^2, k_a {:.5g} N), dt {:.4g} s, {} steps -> {}\n"
             "  run: cd {} && lmp -in in.leaflet\n",
             chain.size(), spec.k.k_bond, spec.k.k_hinge, dt, o.steps, out.string(), out.string());
  return 0;
}

struct GroupsOptions {
  std::optional<double> velocity;
  fs::path run_dir;
  bool json = false;
  bool table1 = false;
  std::string table1_file;
};

// The scene file: given, else the run directory's resolved scene.
int cmd_groups(std::string scene, const std::vector<std::string>& sets, const GroupsOptions& o) {
  if (o.table1) {
    fs::path file = o.table1_file;
    if (file.empty()) {
      file = "reference_cases/table1.toml";
      if (!fs::exists(file)) file = fs::path(DMHS_REFERENCE_CASES) / "table1.toml";
    }
    const auto audit = dmhs::similarity::audit_table1(dmhs::similarity::read_table1(file));
    if (o.json) fmt::print("{}\n", dmhs::similarity::to_json(audit).dump(2));
    else fmt::print("{}", dmhs::similarity::describe(audit));
    return 0;
  }
  if (scene.empty()) {
    if (o.run_dir.empty()) throw dmhs::SceneError("groups: give a scene file, --run DIR or --table1");
    scene = (o.run_dir / "scene.resolved.toml").string();
  }
  const dmhs::ResolvedScene rs = dmhs::resolve(dmhs::read_scene_file(scene, sets));
  std::optional<double> u = o.velocity;
  std::string source;
  if (!o.run_dir.empty()) {
    const auto m = dmhs::similarity::max_channel_velocity(o.run_dir);
    u = m.value;
    source = fmt::format("measured: max |{}| in {}/probes.csv, at t = {:.4g} s", m.column, o.run_dir.string(), m.time);
    if (rs.scene.geometry == dmhs::GeometryKind::valve && m.column == "centreline_velocity_m_per_s")
      source += "; a run of an older dmhs without channel_max_velocity_m_per_s: the centreline mean over the "
                "whole length, the chamber included";
  }
  const auto g = dmhs::similarity::scene_groups(rs, u, source);
  if (o.json) fmt::print("{}\n", dmhs::similarity::to_json(g).dump(2));
  else fmt::print("{}", dmhs::similarity::describe(g));
  return 0;
}

// Runs reports/SCRIPT on an output folder (the figures and HTML of a study); false
// when the script failed (the caller exits 4, the JSON is already written).
bool run_report_script(const char* script, const fs::path& dir, const char* command) {
  std::fflush(stdout);
  const std::string cmd = fmt::format("/usr/bin/python3 '{}/{}' '{}'", DMHS_REPORTS_DIR, script, dir.string());
  if (std::system(cmd.c_str()) == 0) return true;
  fmt::print(stderr, "dmhs {}: the report script failed: {}\n", command, cmd);
  return false;
}

// Runs the set, writes similarity.json and motion.csv, then the report section
// (reports/similarity_report.py). Exit 3 when a run was stopped by the guard.
int cmd_similarity(const dmhs::similarity::StudyOptions& o, bool report) {
  namespace sim = dmhs::similarity;
  const sim::StudyManifest m = sim::read_manifest(o.dir);
  m.level_sets(o.level);  // an unknown level is refused before anything runs
  if (o.cycles && !(*o.cycles > 0)) throw dmhs::SceneError("similarity: --cycles must be > 0");
  fs::create_directories(o.out);
  const auto members = sim::run_study(o, m);
  const auto j = sim::analyse_study(members, o, m);
  dmhs::write_text_atomic(o.out / "similarity.json", j.dump(2) + "\n");
  dmhs::write_text_atomic(o.out / "motion.csv", sim::motion_csv(members));
  fmt::print("similarity: verdict: {}\n", j["verdict"].get<std::string>());
  for (const auto& f : j["findings"]) fmt::print("  - {}\n", f.get<std::string>());
  if (report && !run_report_script("similarity_report.py", o.out, "similarity")) return 4;
  for (const auto& s : members)
    if (!s.motion) return 3;
  return 0;
}

// Runs the maps, writes stability.json, then the report page (reports/stability_report.py).
// A point that fails is a result, not an error: exit 0 once every point is classified.
int cmd_stability(const dmhs::stability::MapOptions& o, bool report) {
  namespace st = dmhs::stability;
  const st::MapManifest m = st::read_map_manifest(o.manifest);  // bad input stops here, before any output
  fs::create_directories(o.out);
  const auto j = st::maps_json(st::run_maps(o, m), m);
  dmhs::write_text_atomic(o.out / "stability.json", j.dump(2) + "\n");
  for (const auto& map : j["maps"]) {
    fmt::print("stability: map {} ({}):\n", map["name"].get<std::string>(), map["title"].get<std::string>());
    for (const auto& r : map["rows"]) fmt::print("  {}\n", r.get<std::string>());
  }
  if (report && !run_report_script("stability_report.py", o.out, "stability")) return 4;
  return 0;
}

// Runs the sweep's maps, writes sweep.json (points, fits, Pareto fronts), then the
// chart page (reports/sweep_report.py).
int cmd_sweep(const dmhs::stability::MapOptions& o, bool report) {
  namespace st = dmhs::stability;
  const st::MapManifest m = st::read_map_manifest(o.manifest);
  fs::create_directories(o.out);
  const auto j = st::sweep_json(st::run_maps(o, m), m);
  dmhs::write_text_atomic(o.out / "sweep.json", j.dump(2) + "\n");
  for (const auto& f : j["fits"])
    fmt::print("sweep: {} ({}, {}): observed order {:.2f}, wall time ~ h^{:.2f}\n", f["map"].get<std::string>(),
               f["family"].get<std::string>(), f["solver"].get<std::string>(), f["observed_order"].get<double>(),
               f["wall_s_vs_h"]["exponent"].get<double>());
  if (report && !run_report_script("sweep_report.py", o.out, "sweep")) return 4;
  return 0;
}

int main(int argc, char** argv) {
  CLI::App app{"dmhs: discrete multi-physics solver for blood flow through flexible valves"};
  app.set_version_flag("--version", std::string("dmhs ") + dmhs::kVersion);
  app.require_subcommand(1);

  std::string scene;
  std::vector<std::string> sets;
  fs::path out;
  int threads = 0;
  bool quiet = false, resume = false, overwrite = false;

  auto* run = app.add_subcommand("run", "Run a scene and write snapshots, probes and metrics into --out");
  run->add_option("scene", scene, "Scene file (TOML)")->required();
  run->add_option("--out", out, "Output directory")->required();
  run->add_option("--set", sets, "Override a scene value: section.key=value (repeatable)");
  run->add_option("--threads", threads, "OpenMP threads (default: run.threads, then all cores)")->check(CLI::Range(0, 1024));
  run->add_flag("--quiet", quiet, "No progress output");
  run->add_flag("--resume", resume, "Continue from DIR/checkpoint.bin");
  run->add_flag("--overwrite", overwrite, "Replace the results of an earlier run in --out");

  auto* check = app.add_subcommand("check", "Validate a scene and print its derived numerical parameters");
  check->add_option("scene", scene, "Scene file (TOML)")->required();
  check->add_option("--set", sets, "Override a scene value: section.key=value (repeatable)");
  TargetOptions target;
  auto* o_target = check->add_option("--target-error", target.error,
                                     "Relative error wanted: the resolution each method needs for it and its expected "
                                     "cost, from the fits of --sweep");
  check->add_option("--sweep", target.sweep, "A `dmhs sweep` output folder (sweep.json)")->needs(o_target);
  check->add_option("--family", target.family, "Scene family of the sweep (default: the one with this scene)");
  o_target->needs(check->get_option("--sweep"));

  auto* geometry = app.add_subcommand(
      "geometry", "Export the boundary curves (JSON, VTK) and a picture of the particle set-up into --out");
  geometry->add_option("scene", scene, "Scene file (TOML)")->required();
  geometry->add_option("--out", out, "Output directory")->required();
  geometry->add_option("--set", sets, "Override a scene value: section.key=value (repeatable)");

  auto* foam = app.add_subcommand("foam", "Generate and run the OpenFOAM reference case of a scene");
  foam->require_subcommand(1);
  int level = -1, np = 1;
  double foam_end = 0;
  fs::path case_dir;
  auto* foam_generate = foam->add_subcommand("generate", "Write a complete OpenFOAM case (mesh, dictionaries, fields)");
  foam_generate->add_option("scene", scene, "Scene file (TOML)")->required();
  foam_generate->add_option("--out", out, "Case directory")->required();
  foam_generate->add_option("--level", level, "Mesh level 0..3 (default: foam.level)")->check(CLI::Range(0, 3));
  foam_generate->add_option("--end-time", foam_end, "Simulated time [s] (default: foam.end_time, then run.end_time)")
      ->check(CLI::PositiveNumber);
  foam_generate->add_option("--set", sets, "Override a scene value: section.key=value (repeatable)");
  foam_generate->add_flag("--overwrite", overwrite, "Replace an existing case directory");
  fs::path initial_from;
  foam_generate->add_option("--initial-from", initial_from,
                            "Start from the last state of another case of the same scene (e.g. a coarser level, "
                            "mapped with mapFields) instead of the scene's initial state")
      ->check(CLI::ExistingDirectory);
  auto* foam_run = foam->add_subcommand("run", "Run a generated case with pimpleFoam and convert it to VTK");
  foam_run->add_option("case", case_dir, "Case directory")->required()->check(CLI::ExistingDirectory);
  foam_run->add_option("--np", np, "MPI processes (decomposePar + mpirun)")->check(CLI::Range(1, 1024));
  bool post_only = false;
  foam_run->add_flag("--post-only", post_only,
                     "Only redo the post-processing of a finished run (shear stress, statistics, steadiness)");
  double until_steady = 0;
  foam_run->add_option("--until-steady", until_steady,
                       "Continue the run, one averaging window at a time, until the time average starts after the "
                       "flow is statistically steady; at most to this simulated time [s]")
      ->check(CLI::PositiveNumber);

  dmhs::compare::CompareOptions cmp;
  std::string method = "shepard";
  std::vector<double> window;
  double at_time = -1;
  bool steady = false;
  auto* compare = app.add_subcommand(
      "compare", "Put a particle run's fields on an OpenFOAM case's mesh and measure the differences");
  compare->add_option("--particles", cmp.particles, "dmhs run directory")->required()->check(CLI::ExistingDirectory);
  compare->add_option("--mesh", cmp.mesh, "OpenFOAM case directory (after `dmhs foam run`)")
      ->required()
      ->check(CLI::ExistingDirectory);
  compare->add_option("--out", cmp.out, "Output directory (comparison.json, comparison.vtu)")->required();
  auto* o_time = compare->add_option("--time", at_time, "Compare the samples nearest this time [s]")
                     ->check(CLI::NonNegativeNumber);
  auto* o_window = compare->add_option("--window", window, "Average both sides over [T0, T1] [s]")->expected(2);
  auto* o_steady = compare->add_flag("--steady", steady, "Compare the run's mean_fields.vtp with the case's time averages");
  std::vector<double> phase;
  auto* o_phase = compare->add_option("--phase", phase,
                                      "PHI PERIOD: with --window, average the samples at phase PHI in [0, 1) of "
                                      "cycles of PERIOD [s] (within --time-tolerance)")
                      ->expected(2);
  o_phase->needs(o_window);
  o_phase->excludes(o_time)->excludes(o_steady);
  o_time->excludes(o_window)->excludes(o_steady);
  o_window->excludes(o_steady);
  compare->add_option("--time-tolerance", cmp.time_tolerance, "Largest |t_sample - T| accepted with --time [s]")
      ->check(CLI::PositiveNumber);
  compare->add_option("--method", method, "Interpolation: shepard or mls")->check(CLI::IsMember({"shepard", "mls"}));
  compare->add_option("--support", cmp.support, "Interpolation kernel support [m] (default: the run's)")
      ->check(CLI::PositiveNumber);
  compare->add_option("--reference-gci", cmp.reference_gci, "Grid-convergence JSON of the mesh study")
      ->check(CLI::ExistingFile);
  compare->add_flag("--overwrite", cmp.overwrite, "Replace an earlier comparison in --out");
  compare->add_flag("--steady-snapshots", cmp.steady_snapshots,
                    "With --steady: the particle snapshots inside the run's averaging window instead of "
                    "mean_fields.vtp (Shepard-sampled at fixed points, zeroth order next to walls)");

  GroupsOptions grp;
  double velocity = 0;
  auto* groups = app.add_subcommand(
      "groups", "Print a scene's dimensionless groups (Re, N_f, Lambda, N_R, Womersley) and the leaflet's E, F, d; "
                "or audit the paper's Table 1 (--table1)");
  groups->add_option("scene", scene, "Scene file (TOML); default with --run: the run's scene.resolved.toml");
  groups->add_option("--set", sets, "Override a scene value: section.key=value (repeatable)");
  auto* o_velocity = groups->add_option("--velocity", velocity, "Reference velocity U [m/s] (default: the scene's "
                                                               "expected channel maximum)")
                         ->check(CLI::PositiveNumber);
  auto* o_run = groups->add_option("--run", grp.run_dir,
                                   "Take U from a run: the maximum channel velocity in DIR/probes.csv")
                    ->check(CLI::ExistingDirectory);
  o_velocity->excludes(o_run);
  groups->add_flag("--json", grp.json, "Print JSON");
  auto* o_table1 = groups->add_option("--table1", grp.table1_file,
                                      "Audit Table 1 of the paper (FILE, default reference_cases/table1.toml)")
                       ->expected(0, 1);
  o_table1->excludes(o_velocity)->excludes(o_run);

  dmhs::similarity::StudyOptions study;
  double startup_cycles = 0, cycles = 0;
  bool no_report = false;
  auto* similarity = app.add_subcommand(
      "similarity", "Run the N_R similarity set of a directory (similarity.toml) and compare the normalised leaflet "
                    "motions; writes similarity.json, motion.csv and report/similarity.html into --out");
  similarity->add_option("dir", study.dir, "Directory with similarity.toml and its scenes")
      ->required()
      ->check(CLI::ExistingDirectory);
  similarity->add_option("--out", study.out, "Output directory (runs/NAME for each run; finished runs are reused)")
      ->required();
  similarity->add_option("--level", study.level, "Resolution level of similarity.toml (default coarse)");
  similarity->add_option("--only", study.only, "Run only these (comma-separated names)")->delimiter(',');
  auto* o_startup = similarity->add_option("--startup-cycles", startup_cycles, "Start-up cycles left out (default: "
                                                                               "the manifest's)")
                        ->check(CLI::NonNegativeNumber);
  auto* o_cycles = similarity->add_option("--cycles", cycles, "Cycles compared (default: the manifest's)")
                       ->check(CLI::PositiveNumber);
  similarity->add_option("--threads", study.threads, "OpenMP threads per run")->check(CLI::Range(0, 1024));
  similarity->add_flag("--quiet", study.quiet, "No progress output");
  similarity->add_flag("--no-report", no_report, "Skip the figures and HTML (JSON and CSV only)");

  // `dmhs stability` and `dmhs sweep` read the same manifest format and take the same options.
  const auto map_command = [&app](const char* name, const char* help, dmhs::stability::MapOptions& o,
                                  bool& no_report_flag) {
    auto* sub = app.add_subcommand(name, help);
    sub->add_option("manifest", o.manifest, "Manifest (TOML, [[map]] entries)")->required()->check(CLI::ExistingFile);
    sub->add_option("--out", o.out, "Output directory (runs/MAP/POINT for each point; finished runs are reused)")
        ->required();
    sub->add_option("--only", o.only, "Run only these maps (comma-separated names)")->delimiter(',');
    sub->add_option("--threads", o.threads, "OpenMP threads per particle run")->check(CLI::Range(0, 1024));
    sub->add_flag("--quiet", o.quiet, "No progress output");
    sub->add_flag("--no-report", no_report_flag, "Skip the charts and HTML (JSON only)");
    return sub;
  };
  dmhs::stability::MapOptions maps, sweep_opt;
  bool maps_no_report = false, sweep_no_report = false;
  auto* stability = map_command(
      "stability", "Run the stability maps of a manifest (e.g. reference_cases/stability/stability.toml): each point "
                   "classified accurate, inaccurate, failed (with the guard's failure mode) or refused; writes "
                   "stability.json and report/stability.html into --out",
      maps, maps_no_report);
  auto* sweep = map_command(
      "sweep", "Speed against accuracy: run a sweep manifest (one-axis maps over resolution, e.g. "
               "reference_cases/sweep/sweep.toml) with both methods; writes sweep.json (errors, wall times, costs, "
               "observed orders, Pareto fronts) and report/sweep.html into --out",
      sweep_opt, sweep_no_report);

  ExportLammpsOptions lmp;
  auto* export_lammps = app.add_subcommand(
      "export-lammps", "Write one leaflet of a mass-spring valve scene as a LAMMPS data file and input script");
  export_lammps->add_option("scene", scene, "Scene file (TOML)")->required();
  export_lammps->add_option("--out", out, "Output directory")->required();
  export_lammps->add_option("--set", sets, "Override a scene value: section.key=value (repeatable)");
  export_lammps->add_option("--leaflet", lmp.leaflet, "0 upper, 1 lower")->check(CLI::Range(0, 1));
  export_lammps->add_option("--steps", lmp.steps, "Steps LAMMPS runs")->check(CLI::Range(1, 100000000));
  export_lammps->add_option("--perturb", lmp.perturb, "Random start displacement [bead spacings]")
      ->check(CLI::Range(0.0, 0.1));
  export_lammps->add_option("--seed", lmp.seed, "Seed of the perturbation (default: run.seed)")
      ->check(CLI::Range(0LL, 1LL << 62));
  export_lammps->add_flag("--overwrite", lmp.overwrite, "Replace an earlier export in --out");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*check) return cmd_check(scene, sets, target);
    if (*geometry) return cmd_geometry(scene, sets, out);
    if (*export_lammps) return cmd_export_lammps(scene, sets, out, lmp);
    if (*sweep) {
      sweep_opt.foam = dmhs::app::run_foam_map_point;
      sweep_opt.mesh_error = dmhs::app::mesh_map_point_error;
      return cmd_sweep(sweep_opt, !sweep_no_report);
    }
    if (*stability) {
      maps.foam = dmhs::app::run_foam_map_point;
      maps.mesh_error = dmhs::app::mesh_map_point_error;
      return cmd_stability(maps, !maps_no_report);
    }
    if (*similarity) {
      if (*o_startup) study.startup_cycles = startup_cycles;
      if (*o_cycles) study.cycles = cycles;
      return cmd_similarity(study, !no_report);
    }
    if (*groups) {
      if (*o_velocity) grp.velocity = velocity;
      grp.table1 = o_table1->count() > 0;
      return cmd_groups(scene, sets, grp);
    }
    if (*run) return cmd_run(scene, sets, out, threads, quiet, resume, overwrite);
    if (*foam_generate) return cmd_foam_generate(scene, sets, out, level, foam_end, overwrite, initial_from);
    if (*foam_run) return cmd_foam_run(case_dir, np, post_only, until_steady);
    if (*compare) {
      using Mode = dmhs::compare::CompareOptions::Mode;
      if (!*o_time && !*o_window && !*o_steady) {
        fmt::print(stderr, "dmhs compare: give one of --time T, --window T0 T1, --steady\n");
        return 2;
      }
      cmp.mode = *o_time ? Mode::time : *o_phase ? Mode::phase : *o_window ? Mode::window : Mode::steady;
      if (*o_phase) cmp.phase = phase[0], cmp.period = phase[1];
      if (*o_time) cmp.t0 = at_time;
      if (*o_window) cmp.t0 = window[0], cmp.t1 = window[1];
      cmp.method = dmhs::compare::method_from_name(method);
      return cmd_compare(cmp);
    }
  } catch (const dmhs::SceneError& e) {
    fmt::print(stderr, "dmhs: scene error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "dmhs: error: {}\n", e.what());
    return 4;
  }
  return 0;
}
