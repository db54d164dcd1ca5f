#include "foam/foam_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <regex>
#include <stdexcept>

#include "analysis/channel_reference.hpp"
#include "foam/foam_dictionaries.hpp"
#include "foam/foam_fields.hpp"
#include "foam/foam_postprocess.hpp"
#include "foam/foam_tools.hpp"
#include "geometry/boundary_loop.hpp"
#include "geometry/domain_shape.hpp"
#include "io/atomic_file.hpp"
#include "scene/scene_error.hpp"

namespace dmhs::foam {

namespace fs = std::filesystem;

namespace {

std::string tail(const fs::path& f, std::size_t lines) {
  const std::string s = read_text(f);
  std::size_t pos = s.size(), n = 0;
  while (pos > 0 && n <= lines) {
    --pos;
    if (s[pos] == '\n') ++n;
  }
  return s.substr(pos);
}

// The largest numeric time directory of a case other than 0 ("" if none).
std::string latest_time(const fs::path& dir) {
  std::string best;
  double tb = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_directory()) continue;
    const std::string name = e.path().filename().string();
    char* end = nullptr;
    const double t = std::strtod(name.c_str(), &end);
    if (end == name.c_str() || *end != '\0' || !(t > tb)) continue;
    if (!fs::exists(e.path() / "U") || !fs::exists(e.path() / "p")) continue;
    tb = t;
    best = name;
  }
  return best;
}

// The source case of GenerateOptions::initial_from, checked against the new case:
// same scene, boundary set-up and extent. Returns its last written time.
std::string check_initial_source(const fs::path& src, const std::string& scene,
                                 const std::string& boundary, double x_in, double x_out) {
  if (!fs::exists(src / "dmhs_case.json"))
    throw std::runtime_error(
        fmt::format("--initial-from {}: not a case made by `dmhs foam generate` (no dmhs_case.json)", src.string()));
  if (fs::exists(src / "FAILED"))
    throw std::runtime_error(fmt::format("--initial-from {}: that case is marked FAILED", src.string()));
  const auto info = nlohmann::json::parse(read_text(src / "dmhs_case.json"));
  const auto range = info.value("x_range_m", std::vector<double>{});
  if (info.value("scene", "") != scene || info.value("boundary", "") != boundary || range.size() != 2 ||
      std::abs(range[0] - x_in) > 1e-9 || std::abs(range[1] - x_out) > 1e-9)
    throw std::runtime_error(fmt::format(
        "--initial-from {}: a case of scene '{}' ({}, x {}..{} m); this one is '{}' ({}, x {}..{} m): the mapped "
        "state must come from the same scene and boundary set-up",
        src.string(), info.value("scene", "?"), info.value("boundary", "?"), range.size() == 2 ? range[0] : 0.0,
        range.size() == 2 ? range[1] : 0.0, scene, boundary, x_in, x_out));
  const std::string t = latest_time(src);
  if (t.empty())
    throw std::runtime_error(fmt::format("--initial-from {}: no time written after 0 (run it first)", src.string()));
  return t;
}

void step(const fs::path& dir, int rc, const std::string& what, const std::string& log) {
  if (rc != 0)
    throw std::runtime_error(fmt::format("{} failed (exit {}); see {}:\n{}", what, rc, (dir / log).string(),
                                         tail(dir / log, 12)));
}

// What the mesh and the function objects need of the geometry.
struct CaseShape {
  std::vector<BoundarySegment> loop;  // the fluid outline
  std::vector<Vec2> tips;             // leaflet tip centres (mesh refinement)
  std::vector<Vec3> probes;           // the particle run's probe points
  std::vector<std::string> probe_names;
  double x_in = 0, x_out = 0;         // extent of the straight channel [m]
};

// The case files and tool runs of generate_case, once the inputs are checked.
nlohmann::json write_case(const ResolvedScene& rs, const GenerateOptions& opt, const fs::path& dir, int level,
                          bool periodic, const DomainShape& shape, const CaseShape& cs, const MeshSizes& sizes);

}  // namespace

MeshSizes mesh_sizes(const ResolvedScene& rs, int level) {
  const double Z = rs.scene.channel.half_width, scale = std::ldexp(1.0, -level);
  MeshSizes m;
  m.core = Z / 6 * scale;
  m.wall = m.core / 3;
  m.wall_band = Z / 3;
  if (rs.scene.geometry == GeometryKind::valve) {
    m.tip = m.core / 6;
    m.tip_band = 2 * rs.scene.valve.leaflet_thickness;
  }
  // Nodes on the sections: the mean size over the bump-graded section is about
  // h_core / 1.6 (measured on the gmsh distribution with coefficient 0.3).
  m.section_nodes = static_cast<int>(std::ceil(2 * Z / (m.core / 1.6))) + 1;
  m.thickness = m.core;
  return m;
}

nlohmann::json generate_case(const ResolvedScene& rs, const GenerateOptions& opt) {
  const Scene& s = rs.scene;
  const int level = opt.level.value_or(s.foam.level);
  if (level < 0 || level > 3) throw SceneError(fmt::format("--level {}: allowed 0..3", level));
  const bool periodic = s.foam.boundary == "matched";
  // (The scene reader refuses foam.boundary = "paper" without flux control: its inlet
  // velocity is forcing.mean_velocity.)
  require_gmsh();
  require_openfoam();
  if (fs::exists(opt.out) && !opt.overwrite)
    throw std::runtime_error(fmt::format("{} exists; choose a new --out or pass --overwrite", opt.out.string()));
  const fs::path dir = opt.out;

  // Geometry: the boundary loop of the same periodic length the particle run uses.
  const DomainShape shape(rs);
  CaseShape cs;
  cs.x_out = shape.length();
  if (const ValveGeometry* g = shape.valve()) {
    // paper: inlet and outlet extensions from the junctions (default: the periodic
    // domain's own straight lengths, so that only the boundary conditions differ).
    const double J = g->chamber_x() - g->junction_half_span(), D = g->chamber_x() + g->junction_half_span();
    if (!periodic) {
      cs.x_in = J - (s.foam.inlet_length > 0 ? s.foam.inlet_length : J);
      cs.x_out = D + (s.foam.outlet_length > 0 ? s.foam.outlet_length : shape.length() - D);
    }
    try {
      cs.loop = valve_boundary_loop(*g, cs.x_in, cs.x_out);
    } catch (const std::invalid_argument& e) {
      throw SceneError(e.what());  // a scene the mesh generator cannot mesh
    }
    for (int k = 0; k < 2; ++k) cs.tips.push_back(g->leaflet_tip(k));
    for (const Vec2& p : g->probe_points(rs.derived.dx)) cs.probes.push_back({p.x, p.y, 0});  // the particle run's
    for (const char* name : ValveGeometry::probe_names()) cs.probe_names.push_back(name);
  } else {
    if (!periodic && s.foam.inlet_length + s.foam.outlet_length > 0)
      cs.x_out = s.foam.inlet_length + s.foam.outlet_length;
    cs.loop = channel_boundary_loop(s.channel.half_width, cs.x_out);
    cs.probes.push_back({0.5 * shape.length(), 0.0, 0});
    cs.probe_names.push_back("centre");
  }
  const MeshSizes sizes = mesh_sizes(rs, level);
  for (auto& p : cs.probes) p[2] = 0.5 * sizes.thickness;

  if (opt.initial_from) check_initial_source(*opt.initial_from, s.name, s.foam.boundary, cs.x_in, cs.x_out);

  // Everything the scene (or the options) can get wrong is checked above; from here on a failing
  // tool leaves the case (with its logs) marked FAILED.
  if (fs::exists(dir)) fs::remove_all(dir);
  fs::create_directories(dir / "system");
  fs::create_directories(dir / "constant");
  fs::create_directories(dir / "0");
  try {
    return write_case(rs, opt, dir, level, periodic, shape, cs, sizes);
  } catch (const std::exception& e) {
    write_text_atomic(dir / "FAILED", std::string("generation failed: ") + e.what() + "\n");
    throw;
  }
}

namespace {
nlohmann::json write_case(const ResolvedScene& rs, const GenerateOptions& opt, const fs::path& dir, int level,
                          bool periodic, const DomainShape& shape, const CaseShape& cs, const MeshSizes& sizes) {
  const auto& [loop, tips, probes, probe_names, x_in, x_out] = cs;
  const Scene& s = rs.scene;
  CaseSetup c;
  c.periodic = periodic;
  c.nu = s.fluid.viscosity / s.fluid.density;
  // The particle run's controller holds the flow rate Q = (integral of u over the fluid) / Lx
  // at 2 Z U; meanVelocityForce holds the volume mean of u, so its target is
  // U 2 Z Lx / A_fluid (A_fluid > 2 Z Lx by the chamber caps, less the leaflets).
  const double fluid_area = loop_area(loop);
  c.mean_velocity = periodic ? s.forcing.mean_velocity * 2 * s.channel.half_width * shape.length() / fluid_area
                             : s.forcing.mean_velocity;
  // matched with a prescribed g(t): the same g(t) as the particle run
  // (forcing/body_force_schedule.cpp: g0, or g0 sin(omega t + phase)) as the
  // periodic pressure jump g(t) Lx.
  const double Lx = shape.length();
  if (periodic && s.forcing.kind == ForcingKind::constant) {
    c.prescribed_jump = true;
    c.jump_level = rs.derived.g0 * Lx;
  } else if (periodic && s.forcing.kind == ForcingKind::sinusoidal) {
    c.prescribed_jump = true;
    c.jump_amplitude = rs.derived.g0 * Lx;
    c.jump_frequency = rs.derived.omega / (2 * std::numbers::pi);
    c.jump_t0 = -s.forcing.phase / rs.derived.omega;
  }
  c.section_shift = x_out - x_in;
  c.end_time = opt.end_time.value_or(s.foam.end_time > 0 ? s.foam.end_time : s.run.end_time);
  c.write_interval = c.end_time / std::max(1, s.output.snapshots);
  c.average_start = s.averaging.enabled ? std::max(0.0, c.end_time - s.averaging.window) : 0.75 * c.end_time;
  c.max_courant = s.foam.max_courant;
  // (u_max: the resolved scene's expected largest speed, also for a prescribed force.)
  c.initial_dt = 0.1 * s.foam.max_courant * sizes.wall / std::max({1e-12, 1.5 * c.mean_velocity, rs.derived.u_max});
  // Viscous cap nu dt / h_wall^2 <= 10: in slow flows the Courant limit alone let
  // pimpleFoam's PISO loop drift into a spurious transverse flow (75 % of U in plane
  // Poiseuille flow at a viscous number of about 46, level 2 of the 1 mm test channel;
  // clean at about 23 and below). Inactive in the valve scenes (viscous number ~0.004).
  c.max_dt = std::min(c.write_interval, 10 * sizes.wall * sizes.wall / c.nu);
  // A pulsatile drive: at least 400 steps per period whatever the Courant number
  // allows (second-order backward differences: errors of order (omega dt)^2 = 2.5e-4),
  // and a viscous number nu dt / h_wall^2 <= 1: the PISO splitting error grows with
  // it in unsteady flow (plane Womersley flow, alpha 3.9, level 2 of the 1 mm test
  // channel: profile error 0.71 % of the amplitude at a viscous number of 5.3 with
  // T/400 steps, 0.056 % at 1.3).
  if (c.jump_frequency > 0)
    c.max_dt = std::min({c.max_dt, 1.0 / (400 * c.jump_frequency), sizes.wall * sizes.wall / c.nu});
  // Fixed step (stability maps): the nominal Courant number u_peak dt / h_core is
  // foam.max_courant (in a channel the fastest flow crosses the core cells), none of
  // the caps above applies; the log's largest Courant number is reported beside it.
  if (s.foam.fixed_time_step) {
    c.fixed_dt = true;
    c.initial_dt = s.foam.max_courant * sizes.core / std::max({1e-12, 1.5 * c.mean_velocity, rs.derived.u_max});
  }
  c.probes = probes;
  c.has_leaflets = shape.valve() != nullptr;

  write_text_atomic(dir / "system/controlDict", control_dict(c));
  write_text_atomic(dir / "system/fvSchemes", fv_schemes());
  write_text_atomic(dir / "system/fvSolution", fv_solution());
  write_text_atomic(dir / "constant/transportProperties", transport_properties(c));
  write_text_atomic(dir / "constant/turbulenceProperties", turbulence_properties());
  write_text_atomic(dir / "constant/fvOptions", fv_options(c));

  // Mesh: gmsh from the boundary loop, converted by gmshToFoam, patch types set.
  write_text_atomic(dir / "mesh.geo", gmsh_geo(loop, sizes, tips));
  step(dir, run_shell(dir, "gmsh -3 mesh.geo -format msh2 -o mesh.msh", "log.gmsh"), "gmsh", "log.gmsh");
  step(dir, run_in_openfoam(dir, "gmshToFoam mesh.msh -case .", "log.gmshToFoam"), "gmshToFoam", "log.gmshToFoam");
  const fs::path boundary = dir / "constant/polyMesh/boundary";
  write_text_atomic(boundary, retype_boundary(read_text(boundary), c));
  write_text_atomic(dir / "0/p", pressure_field(c));
  write_text_atomic(dir / "0/U", velocity_field(c, "uniform (0 0 0)", "uniform (0 0 0)"));

  step(dir, run_in_openfoam(dir, "checkMesh -case .", "log.checkMesh"), "checkMesh", "log.checkMesh");
  const std::string check = read_text(dir / "log.checkMesh");
  if (check.find("Mesh OK.") == std::string::npos)
    throw std::runtime_error(fmt::format("checkMesh did not pass; see {}:\n{}", (dir / "log.checkMesh").string(),
                                         tail(dir / "log.checkMesh", 20)));
  std::smatch m;
  long long cells = 0;
  if (std::regex_search(check, m, std::regex(R"(cells:\s+(\d+))"))) cells = std::stoll(m[1].str());

  // Initial state: the particle run's (analysis/channel_reference.hpp), u(y) in the
  // channel strip |y| < Z and rest in the chamber caps.
  step(dir, run_in_openfoam(dir, "postProcess -func writeCellCentres -time 0 -case .", "log.writeCellCentres"),
       "postProcess writeCellCentres", "log.writeCellCentres");
  const auto centres = read_internal_vectors(dir / "0/C");
  const auto u0 = initial_profile(rs);
  std::vector<Vec3> U(centres.size(), Vec3{0, 0, 0});
  const double Z = s.channel.half_width;
  for (std::size_t i = 0; i < centres.size(); ++i)
    if (std::abs(centres[i][1]) < Z) U[i][0] = u0(centres[i][1]);
  // paper: the inlet velocity, uniform U or the plane-Poiseuille profile of mean U
  // at the inlet face centres.
  std::string inlet = fmt::format("uniform ({:.10g} 0 0)", s.forcing.mean_velocity);
  if (!periodic && s.foam.inlet_profile == "developed") {
    auto faces = read_patch_vectors(dir / "0/C", "inlet");
    for (auto& f : faces) f = {1.5 * s.forcing.mean_velocity * (1 - f[1] * f[1] / (Z * Z)), 0, 0};
    inlet = nonuniform_vectors(faces);
  }
  write_text_atomic(dir / "0/U", velocity_field(c, nonuniform_vectors(U), inlet));
  for (const char* f : {"C", "Cx", "Cy", "Cz", "V"}) fs::remove(dir / "0" / f);

  // Or: the last state of a coarser case of the same scene, mapped by mapFields
  // (-consistent: same patches). The source is presented through a case holding
  // only U and p of that time, so that no averaged field comes along.
  std::string initial = to_string(s.initial.velocity), initial_time;
  if (opt.initial_from) {
    const fs::path src = fs::absolute(*opt.initial_from);
    initial_time = check_initial_source(src, s.name, s.foam.boundary, x_in, x_out);
    const fs::path view = dir / "mapping_source";
    fs::create_directories(view / initial_time);
    fs::create_directory_symlink(src / "constant", view / "constant");
    fs::create_directory_symlink(src / "system", view / "system");
    for (const char* f : {"U", "p"}) fs::copy_file(src / initial_time / f, view / initial_time / f);
    step(dir,
         run_in_openfoam(dir, fmt::format("mapFields mapping_source -consistent -sourceTime {} -case .", initial_time),
                         "log.mapFields"),
         "mapFields", "log.mapFields");
    fs::remove_all(view);
    initial = "mapped";
  }

  nlohmann::json info{{"scene", s.name},
                      {"geometry", s.geometry == GeometryKind::valve ? "valve" : "channel"},
                      {"boundary", s.foam.boundary},
                      {"level", level},
                      {"cells", cells},
                      {"cell_size_m", {{"core", sizes.core}, {"wall", sizes.wall}, {"tip", sizes.tip}}},
                      {"periodic_length_m", shape.length()},
                      {"x_range_m", {x_in, x_out}},
                      {"inlet_profile", periodic ? "periodic" : s.foam.inlet_profile},
                      {"half_width_m", Z},
                      // (the width over which shear-stress peaks are averaged along the
                      // boundary, by the comparator and the mesh study)
                      {"leaflet_thickness_m", s.geometry == GeometryKind::valve
                                                  ? nlohmann::json(s.valve.leaflet_thickness)
                                                  : nlohmann::json()},
                      {"nu_m2_per_s", c.nu},
                      {"density_kg_per_m3", s.fluid.density},
                      {"forcing", to_string(s.forcing.kind)},
                      {"mean_velocity_m_per_s", s.forcing.mean_velocity},
                      {"prescribed_g_m_per_s2",
                       c.prescribed_jump ? nlohmann::json{{"level", c.jump_level / Lx},
                                                          {"amplitude", c.jump_amplitude / Lx},
                                                          {"frequency_hz", c.jump_frequency},
                                                          {"phase_rad", s.forcing.phase}}
                                         : nlohmann::json()},
                      {"fluid_area_m2", fluid_area},
                      {"volume_mean_velocity_target_m_per_s", c.mean_velocity},
                      {"initial_velocity", initial},
                      {"initial_from", opt.initial_from ? fs::absolute(*opt.initial_from).string() : ""},
                      {"initial_from_time_s", initial_time.empty() ? 0.0 : std::stod(initial_time)},
                      {"end_time_s", c.end_time},
                      {"average_start_s", c.average_start},
                      {"max_courant", c.max_courant},
                      {"fixed_time_step_s", c.fixed_dt ? c.initial_dt : 0.0},
                      {"steady_window_s", s.averaging.enabled ? rs.derived.steady_window : 0.0},
                      {"steady_tolerance", s.averaging.steady_tolerance},
                      {"probes_m", probes},
                      {"probe_names", probe_names}};
  write_text_atomic(dir / "dmhs_case.json", info.dump(2) + "\n");
  return info;
}

}  // namespace

namespace {

// One pimpleFoam run from the case's latest time, serial or on np MPI processes
// (decomposed before), its log appended to log.pimpleFoam. Returns the exit status.
int solve(const fs::path& dir, int np, bool first) {
  const std::string log = first ? "log.pimpleFoam" : "log.pimpleFoam.continued";
  const int rc = np > 1 ? run_in_openfoam(dir,
                                          fmt::format("mpirun --allow-run-as-root --oversubscribe -np {} pimpleFoam "
                                                      "-parallel -case .",
                                                      np),
                                          log)
                        : run_in_openfoam(dir, "pimpleFoam -case .", log);
  if (!first) {  // appended, not rewritten: the log of a long run is tens of MB
    std::ofstream(dir / "log.pimpleFoam", std::ios::app) << read_text(dir / log);
    fs::remove(dir / log);
  }
  return rc;
}

// The whole log checked for a crash, NaN, diverging residuals and Courant numbers
// above the limit; fills the log's numbers into status. Returns the failure cause
// ("" when none).
std::string check_log(const fs::path& dir, const nlohmann::json& info, int rc, nlohmann::json& status) {
  const std::string log = read_text(dir / "log.pimpleFoam");
  double max_co = 0, max_residual = 0;
  const std::regex co(R"(Courant Number mean: \S+ max: (\S+))"), res(R"(Initial residual = (\S+),)");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), co); it != std::sregex_iterator(); ++it)
    max_co = std::max(max_co, std::stod((*it)[1].str()));
  for (auto it = std::sregex_iterator(log.begin(), log.end(), res); it != std::sregex_iterator(); ++it) {
    const std::string v = (*it)[1].str();
    max_residual = std::max(max_residual, v.find("nan") != std::string::npos ? 1e300 : std::stod(v));
  }
  long long time_steps = 0;
  for (std::size_t pos = log.find("\nTime = "); pos != std::string::npos; pos = log.find("\nTime = ", pos + 1))
    ++time_steps;
  status["time_steps"] = time_steps;
  status["max_courant"] = max_co;
  status["max_initial_residual"] = max_residual;
  const double limit = info.value("max_courant", 0.5);
  if (std::regex_search(log, std::regex(R"((^|[^a-zA-Z])-?nan([^a-zA-Z]|$))", std::regex::icase)))
    return "NaN in the solution (see log.pimpleFoam): the run diverged; lower foam.max_courant or refine";
  if (rc == 136 || log.find("sigFpe::sigHandler") != std::string::npos)
    return fmt::format("floating-point exception in pimpleFoam: the solution diverged (largest Courant number "
                       "before it {:.3g}, foam.max_courant = {:.3g}; PISO needs <= 1)",
                       max_co, limit);
  if (rc != 0)
    return fmt::format("pimpleFoam crashed (exit {}); last lines of log.pimpleFoam:\n{}", rc,
                       tail(dir / "log.pimpleFoam", 8));
  if (time_steps == 0) return "pimpleFoam ended without a single time step (check deltaT and endTime in system/controlDict)";
  if (max_residual > 1.0)
    return fmt::format("diverging residuals: an initial residual reached {:.3g} (> 1); lower foam.max_courant",
                       max_residual);
  // PISO mode (one outer corrector) is stable and time-accurate for Co <= 1. The
  // adjustable time step lags a flow that speeds up (0.59 measured against a 0.5
  // target in a start from rest), so only the PISO limit itself fails the run.
  if (max_co > 1.0 && !(info.value("fixed_time_step_s", 0.0) > 0))
    return fmt::format("Courant number {:.3g} above the limit (foam.max_courant = {:.3g}; pimpleFoam in PISO "
                       "mode needs <= 1)",
                       max_co, limit);
  return "";
}

// Moves the end of the run and the start of the time average (controlDict and
// dmhs_case.json) for a continuation.
void extend_run(const fs::path& dir, nlohmann::json& info, double average_start, double end) {
  std::string cd = read_text(dir / "system/controlDict");
  cd = std::regex_replace(cd, std::regex(R"(\nendTime\s+\S+;)"), fmt::format("\nendTime         {:.9g};", end));
  cd = std::regex_replace(cd, std::regex(R"(timeStart\s+\S+;)"), fmt::format("timeStart       {:.9g};", average_start));
  write_text_atomic(dir / "system/controlDict", cd);
  info["end_time_s"] = end;
  info["average_start_s"] = average_start;
  write_text_atomic(dir / "dmhs_case.json", info.dump(2) + "\n");
}

}  // namespace

nlohmann::json run_case(const RunCaseOptions& opt) {
  const fs::path dir = opt.dir;
  if (!fs::exists(dir / "dmhs_case.json"))
    throw std::runtime_error(fmt::format("{}: not a case made by `dmhs foam generate` (no dmhs_case.json)", dir.string()));
  require_openfoam();
  auto info = nlohmann::json::parse(read_text(dir / "dmhs_case.json"));
  if (opt.until_steady > 0 && !(info.value("steady_window_s", 0.0) > 0))
    throw std::runtime_error(fmt::format("--until-steady: the scene of {} has no steadiness test ([averaging] "
                                         "steady_window)",
                                         dir.string()));
  fs::remove(dir / "FAILED");
  nlohmann::json status{{"status", "ok"}};
  auto fail = [&](const std::string& cause) {
    status = {{"status", "failed"}, {"cause", cause}, {"log", (dir / "log.pimpleFoam").string()}};
    write_text_atomic(dir / "FAILED", cause + "\n");
    write_text_atomic(dir / "status.json", status.dump(2) + "\n");
    return status;
  };
  if (opt.post_only) {
    if (!fs::exists(dir / "log.pimpleFoam"))
      throw std::runtime_error(fmt::format("{}: --post-only needs a finished run (no log.pimpleFoam)", dir.string()));
    if (fs::exists(dir / "status.json")) {  // the cost of the solver run is kept
      const auto old = nlohmann::json::parse(read_text(dir / "status.json"));
      for (const char* k : {"solver_wall_s", "processes", "continuations"})
        if (old.contains(k)) status[k] = old[k];
    }
    if (const std::string cause = check_log(dir, info, 0, status); !cause.empty()) return fail(cause);
  } else {
    if (opt.np > 1) {
      write_text_atomic(dir / "system/decomposeParDict",
                        foam_header("dictionary", "decomposeParDict", "system") +
                            // Slabs along the flow: Debian's OpenFOAM ships scotch only as a stub.
                            fmt::format("numberOfSubdomains {0};\nmethod simple;\nsimpleCoeffs\n{{\n    n ({0} 1 1);\n"
                                        "    delta 0.001;\n}}\n",
                                        opt.np));
      if (run_in_openfoam(dir, "decomposePar -force -case .", "log.decomposePar") != 0)
        return fail(fmt::format("decomposePar failed; last lines of log.decomposePar:\n{}",
                                tail(dir / "log.decomposePar", 8)));
    }
    // Run; with --until-steady continue, one averaging window at a time, until the
    // time average began after the flow was statistically steady (the averaging
    // window restarts at the end of each continuation), or until opt.until_steady.
    const auto t_start = std::chrono::steady_clock::now();
    int continuations = 0;
    for (bool first = true;; first = false) {
      const int rc = solve(dir, opt.np, first);
      status["solver_wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
      if (const std::string cause = check_log(dir, info, rc, status); !cause.empty()) return fail(cause);
      if (!(opt.until_steady > 0)) break;
      const auto flow = flow_statistics(dir, info);
      const double now = info.value("end_time_s", 0.0);
      const double window = now - info.value("average_start_s", 0.0);
      if (flow.value("averaged_after_steady", false) || now >= opt.until_steady - 1e-12 || !(window > 0)) break;
      extend_run(dir, info, now, std::min(opt.until_steady, now + window));
      ++continuations;
    }
    status["processes"] = opt.np;
    status["continuations"] = continuations;
  }
  if (status.contains("solver_wall_s") && status["solver_wall_s"].get<double>() > 0)
    status["cell_steps_per_s"] = static_cast<double>(status["time_steps"].get<long long>()) *
                                 info.value("cells", 0.0) / status["solver_wall_s"].get<double>();
  if (opt.np > 1 && !opt.post_only)
    if (run_in_openfoam(dir, "reconstructPar -case .", "log.reconstructPar") != 0)
      return fail(fmt::format("reconstructPar failed; last lines of log.reconstructPar:\n{}",
                              tail(dir / "log.reconstructPar", 8)));
  if (!opt.post_only || !fs::exists(dir / "VTK"))
    if (run_in_openfoam(dir, "foamToVTK -case . -noFaceZones", "log.foamToVTK") != 0)
      return fail(fmt::format("foamToVTK failed; last lines of log.foamToVTK:\n{}", tail(dir / "log.foamToVTK", 8)));
  status["vtk_steps_with_shear_stress"] =
      add_shear_stress_to_vtk(dir, info.value("nu_m2_per_s", 0.0) * info.value("density_kg_per_m3", 0.0),
                              info.value("density_kg_per_m3", 0.0));
  status.update(flow_statistics(dir, info));
  if (opt.until_steady > 0 && !status.value("averaged_after_steady", false))
    status["warning"] = fmt::format("not statistically steady before the time average by t = {:g} s (--until-steady)",
                                    opt.until_steady);
  write_text_atomic(dir / "status.json", status.dump(2) + "\n");
  return status;
}

}  // namespace dmhs::foam
