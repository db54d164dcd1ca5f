#include "scene/scene_reader.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <sstream>

#include "scene/scene_error.hpp"
#include "scene/toml_section.hpp"

namespace dmhs {

std::string to_string(ForcingKind k) {
  switch (k) {
    case ForcingKind::constant: return "constant";
    case ForcingKind::sinusoidal: return "sinusoidal";
    case ForcingKind::flux_controlled: return "flux_controlled";
  }
  return "?";
}
std::string to_string(InitialVelocity v) {
  return v == InitialVelocity::rest ? "rest" : v == InitialVelocity::developed ? "developed" : "file";
}
std::string to_string(KernelKind k) { return k == KernelKind::wendland_c2 ? "wendland_c2" : "lucy"; }
std::string to_string(DensityMethod d) { return d == DensityMethod::continuity ? "continuity" : "summation"; }
std::string to_string(MembraneModel m) { return m == MembraneModel::rigid ? "rigid" : "mass_spring"; }

namespace {

const toml::table* subtable(const toml::table& root, std::string_view name) {
  const toml::node* n = root.get(name);
  if (!n) return nullptr;
  if (!n->is_table()) throw SceneError(fmt::format("[{}]: expected a table (section)", name));
  return n->as_table();
}

TomlSection section(const toml::table& root, std::string_view name, bool required) {
  const toml::table* t = subtable(root, name);
  if (!t && required) throw SceneError(fmt::format("[{}]: missing required section", name));
  return TomlSection(t, std::string(name));
}

void read_fluid(const toml::table& root, Scene& s) {
  auto sec = section(root, "fluid", true);
  s.fluid.density = sec.number("density", Range::positive(), "kg/m^3");
  s.fluid.viscosity = sec.number("viscosity", Range::positive(), "Pa s");
  sec.finish();
}

void read_geometry(const toml::table& root, Scene& s) {
  auto sec = section(root, "geometry", true);
  s.geometry = sec.choice("type", {"channel", "valve"}, "channel") == "valve" ? GeometryKind::valve
                                                                            : GeometryKind::channel;
  s.channel.half_width = sec.number("half_width", Range::open_closed(0, 10), "m");
  auto valve = section(root, "valve", false);
  if (s.geometry == GeometryKind::valve) {
    // Defaults: the paper's valve (Z = 12.5 mm, R = 21.5 mm, L = 16 mm). The root
    // fillet (default radius = leaflet thickness for leaflets along the wall, none
    // for inclined ones) joins each leaflet to the chamber wall, which otherwise
    // meet at a single point in an acute corner. The leaflet
    // thickness (1 mm, the scale of a native leaflet) must exceed the kernel support
    // minus one spacing so that the two faces of a leaflet do not see each other's
    // fluid; the periodic length (default 4 R) keeps the chamber's periodic images at
    // least one chamber diameter apart (see README).
    auto& v = s.valve;
    v.half_width = s.channel.half_width;
    v.chamber_radius = valve.number("chamber_radius", Range::open_closed(0, 10), "m", 0.0215);
    v.leaflet_length = valve.number("leaflet_length", Range::open_closed(0, 10), "m", 0.016);
    v.leaflet_thickness = valve.number("leaflet_thickness", Range::open_closed(0, 1), "m", 0.001);
    v.opening_angle =
        valve.number("opening_angle", Range::closed(-90, 90), "degrees", 0.0) * std::numbers::pi / 180.0;
    v.root_fillet_radius = valve.number("root_fillet_radius", Range::non_negative(), "m",
                                        v.opening_angle == 0 ? v.leaflet_thickness : 0.0);
    s.channel.length = sec.number("length", Range::open_closed(0, 1000), "m", 4.0 * v.chamber_radius);
    v.length = s.channel.length;
    try {
      check_valve_spec(v);
    } catch (const std::invalid_argument& e) {
      throw SceneError(e.what());
    }
  } else {
    if (valve.present()) throw SceneError("[valve]: only allowed with geometry.type = \"valve\"");
    s.channel.length = sec.number("length", Range::open_closed(0, 1000), "m");
  }
  valve.finish();
  sec.finish();
}

void read_membrane(const toml::table& root, Scene& s) {
  auto sec = section(root, "membrane", false);
  if (s.geometry != GeometryKind::valve) {
    if (sec.present()) throw SceneError("[membrane]: only allowed with geometry.type = \"valve\"");
    return;
  }
  auto& m = s.membrane;
  m.model = sec.choice("model", {"rigid", "mass_spring"}, "rigid") == "rigid" ? MembraneModel::rigid
                                                                             : MembraneModel::mass_spring;
  m.k_bond = sec.optional_number("k_bond", Range::open_closed(0, 1e15), "N/m^2");
  m.k_hinge = sec.optional_number("k_hinge", Range::open_closed(0, 1e15), "N");
  m.k_spacing = sec.optional_number("k_spacing", Range::open_closed(0, 1), "m");
  m.youngs_modulus = sec.optional_number("youngs_modulus", Range::open_closed(0, 1e13), "Pa");
  m.flexural_rigidity = sec.optional_number("flexural_rigidity", Range::open_closed(0, 1e9), "N m");
  m.poisson_ratio = sec.number("poisson_ratio", Range::closed(0, 0.4999), "", 0.0);
  m.density = sec.optional_number("density", Range::open_closed(0, 1e5), "kg/m^3");
  m.thickness = sec.optional_number("thickness", Range::open_closed(0, 0.1), "m");
  sec.finish();
  if (m.model == MembraneModel::rigid) {
    if (m.k_bond || m.k_hinge || m.youngs_modulus || m.flexural_rigidity || m.thickness)
      throw SceneError("[membrane]: stiffness given for model = \"rigid\"; set model = \"mass_spring\"");
    return;
  }
  const int given = (m.k_bond || m.k_hinge ? 1 : 0) + (m.youngs_modulus ? 1 : 0) + (m.flexural_rigidity ? 1 : 0);
  if (given != 1)
    throw SceneError("[membrane]: model = \"mass_spring\" needs exactly one of: k_bond and k_hinge, "
                     "youngs_modulus, flexural_rigidity");
  if ((m.k_bond.has_value()) != (m.k_hinge.has_value()))
    throw SceneError("[membrane]: k_bond and k_hinge go together (allowed: both > 0)");
  if (m.k_spacing && !m.k_bond) throw SceneError("[membrane].k_spacing: only with k_bond and k_hinge");
  if (m.thickness && m.k_bond)
    throw SceneError("[membrane].thickness: not with k_bond and k_hinge (the chain's thickness is sqrt(12 k_a/k_b))");
}

void read_forcing(const toml::table& root, Scene& s) {
  auto sec = section(root, "forcing", true);
  const std::string type = sec.choice("type", {"constant", "sinusoidal", "flux_controlled"}, "");
  auto& f = s.forcing;
  if (type == "constant") {
    f.kind = ForcingKind::constant;
    f.acceleration = sec.number("acceleration", Range::any(), "m/s^2");
  } else if (type == "sinusoidal") {
    f.kind = ForcingKind::sinusoidal;
    f.frequency = sec.number("frequency", Range::positive(), "Hz");
    f.phase = sec.number("phase", Range::closed(-6.3, 6.3), "rad", 0.0);
    f.amplitude = sec.optional_number("amplitude", Range::any(), "m/s^2");
    f.peak_velocity = sec.optional_number("peak_velocity", Range::positive(), "m/s");
    if (f.amplitude.has_value() == f.peak_velocity.has_value())
      throw SceneError("forcing: give exactly one of forcing.amplitude (g0, m/s^2) or forcing.peak_velocity "
                       "(periodic-state centreline amplitude, m/s) for sinusoidal forcing");
  } else if (type == "flux_controlled") {
    f.kind = ForcingKind::flux_controlled;
    f.mean_velocity = sec.number("mean_velocity", Range::any(), "m/s");
    f.response_time = sec.optional_number("response_time", Range::positive(), "s");
  } else {
    throw SceneError("forcing.type: missing required key; choose one of: constant, sinusoidal, flux_controlled");
  }
  sec.finish();
}

void read_initial(const toml::table& root, Scene& s) {
  auto sec = section(root, "initial", false);
  const std::string v = sec.choice("velocity", {"rest", "developed", "file"}, "rest");
  s.initial.velocity = v == "rest" ? InitialVelocity::rest
                       : v == "developed" ? InitialVelocity::developed
                                          : InitialVelocity::file;
  if (s.initial.velocity == InitialVelocity::file) {
    s.initial.file = sec.string("file", "");
    if (s.initial.file.empty())
      throw SceneError("initial.file: missing required key with initial.velocity = \"file\" (a .vtp particle "
                       "snapshot of an earlier run)");
    if (!std::filesystem::is_regular_file(s.initial.file))
      throw SceneError(fmt::format("initial.file: cannot open '{}' (missing or not a file)", s.initial.file));
  }
  s.initial.position_jitter = sec.number("position_jitter", Range::closed(0, 0.25), "particle spacings", 0.0);
  sec.finish();
}

void read_resolution(const toml::table& root, Scene& s) {
  auto sec = section(root, "resolution", false);
  auto& r = s.resolution;
  if (auto n = sec.optional_integer("particles_across", 10, 100000)) r.particles_across = static_cast<int>(*n);
  r.dx = sec.optional_number("dx", Range::positive(), "m");
  r.level = static_cast<int>(sec.integer("level", 0, 5, 1));
  if (r.particles_across && r.dx)
    throw SceneError("resolution: give at most one of resolution.particles_across and resolution.dx");
  sec.finish();
}

void read_numerics(const toml::table& root, Scene& s) {
  auto sec = section(root, "numerics", false);
  auto& n = s.numerics;
  n.kernel = sec.choice("kernel", {"wendland_c2", "lucy"}, "wendland_c2") == "lucy" ? KernelKind::lucy
                                                                                    : KernelKind::wendland_c2;
  n.support_factor = sec.number("support_factor", Range::closed(1.5, 4.0), "(support radius / dx)", 2.6);
  n.gradient_normalization = sec.boolean("gradient_normalization", true);
  n.density = sec.choice("density", {"continuity", "summation"}, "continuity") == "summation"
                  ? DensityMethod::summation
                  : DensityMethod::continuity;
  n.density_diffusion = sec.optional_number("density_diffusion", Range::closed(0, 2), "(delta-SPH delta)");
  if (auto st = sec.optional_integer("diffusion_stages", 1, kMaxDiffusionStages)) n.diffusion_stages = static_cast<int>(*st);
  n.sound_speed = sec.optional_number("sound_speed", Range::positive(), "m/s");
  n.max_velocity = sec.optional_number("max_velocity", Range::positive(), "m/s");
  // numerics.beyond_limits (stability maps) widens the ranges of Mach and dt_factor.
  n.beyond_limits = sec.boolean("beyond_limits", false);
  n.mach = sec.number("mach", Range::open_closed(0, n.beyond_limits ? 1.0 : 0.3), "", 0.1);
  n.dt = sec.optional_number("dt", Range::positive(), "s");
  n.dt_factor = sec.number("dt_factor", Range::open_closed(0, n.beyond_limits ? 8.0 : 1.0), "", 1.0);
  // cfl_acoustic: the scene check below it refuses values over the kernel's Verlet bound
  // (1.76 for Wendland C2 at 2.6 dx; scene/resolve.cpp).
  n.cfl_acoustic = sec.optional_number("cfl_acoustic", Range::open_closed(0, 4.0), "(dt (c0 + u_max) / h)");
  n.cfl_viscous = sec.number("cfl_viscous", Range::open_closed(0, 0.125), "", 0.125);
  n.cfl_force = sec.number("cfl_force", Range::open_closed(0, 0.25), "", 0.25);
  n.background_pressure = sec.optional_number("background_pressure", Range::non_negative(), "Pa");
  n.wall_velocity = sec.choice("wall_velocity", {"quadratic", "adami"}, "quadratic") == "adami"
                        ? WallVelocity::adami
                        : WallVelocity::quadratic;
  n.pressure_gauge = sec.choice("pressure_gauge", {"mean", "absolute"}, "mean") == "absolute"
                         ? PressureGauge::absolute
                         : PressureGauge::mean;
  if (sec.has("hold_volume")) n.hold_volume = sec.boolean("hold_volume", false);
  n.transport_velocity =
      sec.optional_number("transport_velocity", Range::closed(0, 10), "(background pressure / (rho0 c0^2); 0 = off)");
  n.eos_exponent = sec.number("eos_exponent", Range::closed(1, 7), "", 7.0);
  if (auto w = sec.optional_integer("wall_layers", 1, 10)) n.wall_layers = static_cast<int>(*w);
  n.skin_factor = sec.number("skin_factor", Range::closed(0, 0.5), "(skin / support radius)", 0.15);
  n.max_density_deviation = sec.number("max_density_deviation", Range::open_closed(0, 0.5), "", 0.03);
  n.guard_interval = static_cast<int>(sec.integer("guard_interval", 1, 10000, 10));
  n.leaflet_gap_step = sec.boolean("leaflet_gap_step", true);
  n.fluid_windows = sec.boolean("fluid_windows", true);
  n.leaflet_impedance = sec.boolean("leaflet_impedance", false);
  if (auto r = sec.optional_integer("relaxation_steps", 0, 100000)) n.relaxation_steps = static_cast<int>(*r);
  if (auto r = sec.optional_integer("density_relaxation_steps", 0, 100000))
    n.density_relaxation_steps = static_cast<int>(*r);
  sec.finish();
}

void read_averaging(const toml::table& root, Scene& s) {
  auto sec = section(root, "averaging", false);
  auto& a = s.averaging;
  a.enabled = sec.present();
  if (a.enabled && s.geometry != GeometryKind::valve)
    throw SceneError("[averaging]: only allowed with geometry.type = \"valve\"");
  if (a.enabled) {
    a.window = sec.number("window", Range::positive(), "s");
    a.start = sec.optional_number("start", Range::non_negative(), "s");
    a.steady_window = sec.number("steady_window", Range::non_negative(), "s", 0.0);
    a.steady_tolerance = sec.number("steady_tolerance", Range::open_closed(0, 1), "", 0.01);
    a.sample_interval = sec.number("sample_interval", Range::non_negative(), "s", 0.0);
    a.stop_when_done = sec.boolean("stop_when_done", true);
    if (a.start && *a.start + a.window > s.run.end_time * (1 + 1e-12))
      throw SceneError(fmt::format("averaging.start + averaging.window = {:g} s is after run.end_time = {:g} s; "
                                   "allowed start in [0, {:g}] s",
                                   *a.start + a.window, s.run.end_time, s.run.end_time - a.window));
    if (a.window > s.run.end_time)
      throw SceneError(fmt::format("averaging.window = {:g} s is longer than run.end_time = {:g} s; allowed (0, {:g}] s",
                                   a.window, s.run.end_time, s.run.end_time));
  }
  sec.finish();
}

void read_foam(const toml::table& root, Scene& s) {
  auto sec = section(root, "foam", false);
  auto& f = s.foam;
  f.boundary = sec.choice("boundary", {"matched", "paper"}, "matched");
  f.inlet_length = sec.number("inlet_length", Range::non_negative(), "m", 0.0);
  f.outlet_length = sec.number("outlet_length", Range::non_negative(), "m", 0.0);
  f.inlet_profile = sec.choice("inlet_profile", {"uniform", "developed"}, "developed");
  f.max_courant = sec.number("max_courant", Range::open_closed(0, 100), "", 0.5);
  f.fixed_time_step = sec.boolean("fixed_time_step", false);
  f.level = static_cast<int>(sec.integer("level", 0, 3, 1));
  f.end_time = sec.number("end_time", Range::non_negative(), "s", 0.0);
  sec.finish();
  if (f.boundary == "paper" && s.forcing.kind != ForcingKind::flux_controlled)
    throw SceneError("foam.boundary = \"paper\": a fixed inlet velocity needs a steady mean velocity; allowed with "
                     "forcing.type = \"flux_controlled\" (use \"matched\" for the others)");
}

void read_run(const toml::table& root, Scene& s) {
  auto sec = section(root, "run", true);
  s.run.end_time = sec.number("end_time", Range::positive(), "s");
  s.run.seed = static_cast<std::uint64_t>(sec.integer("seed", 0, 1LL << 62, 1));
  s.run.threads = static_cast<int>(sec.integer("threads", 0, 1024, 0));
  s.run.checkpoint_interval = sec.number("checkpoint_interval", Range::non_negative(), "s", 0.0);
  sec.finish();
}

void read_output(const toml::table& root, Scene& s) {
  auto sec = section(root, "output", false);
  s.output.snapshots = static_cast<int>(sec.integer("snapshots", 0, 100000, 10));
  s.output.probe_interval = sec.number("probe_interval", Range::non_negative(), "s", 0.0);
  sec.finish();
}

void read_reference(const toml::table& root, Scene& s) {
  auto sec = section(root, "reference", false);
  s.reference.exact = sec.boolean("exact", false);
  s.reference.times = sec.number_array("times", Range::non_negative(), "s");
  s.reference.fit_window = sec.number("fit_window", Range::non_negative(), "s", 0.0);
  sec.finish();
  for (double t : s.reference.times)
    if (t > s.run.end_time)
      throw SceneError(fmt::format("reference.times: entry {:g} s is after run.end_time = {:g} s; allowed [0, {:g}] s",
                                   t, s.run.end_time, s.run.end_time));
  if (s.reference.exact && s.initial.velocity == InitialVelocity::file)
    throw SceneError("reference.exact: the exact solutions start from rest or the developed state; allowed with "
                     "initial.velocity = \"rest\" or \"developed\"");
  if (s.reference.exact && s.geometry != GeometryKind::channel)
    throw SceneError("reference.exact: exact solutions exist only for geometry.type = \"channel\"");
  // Under flux control the developed (steady Poiseuille) state is exact at all times;
  // the start from rest depends on the controller's response and has none.
  if (s.reference.exact && s.forcing.kind == ForcingKind::flux_controlled &&
      s.initial.velocity != InitialVelocity::developed)
    throw SceneError("reference.exact: no exact solution for flux_controlled forcing started from rest; allowed "
                     "with initial.velocity = \"developed\", or with constant or sinusoidal forcing");
}

Scene build_scene(const toml::table& root) {
  static const std::vector<std::string> sections = {"scene",      "fluid",    "geometry", "forcing", "initial",
                                                    "resolution", "numerics", "run",      "output",  "reference",
                                                    "valve",      "averaging", "foam",     "membrane", "derived"};
  for (const auto& [k, v] : root) {
    bool ok = false;
    for (const auto& s : sections) ok = ok || s == k.str();
    if (!ok)
      throw SceneError(fmt::format("[{}]: unknown section; allowed sections: {}", k.str(), fmt::join(sections, ", ")));
  }
  Scene s;
  {
    auto sec = section(root, "scene", false);
    s.name = sec.string("name", "scene");
    s.description = sec.string("description", "");
    sec.finish();
  }
  read_fluid(root, s);
  read_geometry(root, s);
  read_membrane(root, s);
  read_forcing(root, s);
  read_initial(root, s);
  read_resolution(root, s);
  read_numerics(root, s);
  read_run(root, s);
  read_output(root, s);
  read_reference(root, s);
  read_averaging(root, s);
  read_foam(root, s);
  // [derived] is written by `dmhs run` into scene.resolved.toml for the record; it is
  // recomputed from the inputs above on every read and never trusted.
  return s;
}

toml::table parse_toml(const std::string& text, const std::string& source_name) {
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw SceneError(fmt::format("{}:{}:{}: malformed TOML: {}", source_name, b.line, b.column, e.description()));
  }
}

}  // namespace

void apply_override(toml::table& root, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string path = eq == std::string::npos ? "" : assignment.substr(0, eq);
  const auto dot = path.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 == path.size())
    throw SceneError(fmt::format("--set {}: expected section.key=value", assignment));
  const std::string sec = path.substr(0, dot), key = path.substr(dot + 1);
  const std::string value = assignment.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};  // bare word: take it as a string
  }
  if (!root.get(sec)) root.insert_or_assign(sec, toml::table{});
  toml::table* t = root.get(sec)->as_table();
  if (!t) throw SceneError(fmt::format("--set {}: [{}] is not a table", assignment, sec));
  t->insert_or_assign(key, *parsed.get("v"));
}

Scene read_scene_string(const std::string& text, const std::vector<std::string>& overrides,
                        const std::string& source_name) {
  toml::table root = parse_toml(text, source_name);
  for (const auto& o : overrides) apply_override(root, o);
  return build_scene(root);
}

Scene read_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw SceneError(fmt::format("{}: cannot open scene file (missing or unreadable)", path));
  std::stringstream ss;
  ss << in.rdbuf();
  toml::table root = parse_toml(ss.str(), path);
  // A relative initial.file in the scene file is relative to the scene file's folder
  // (one given with --set, to the current folder).
  if (auto* init = root.get("initial"); init && init->is_table())
    if (auto* f = init->as_table()->get("file"); f && f->is_string()) {
      const std::filesystem::path p = f->value<std::string>().value();
      if (p.is_relative())
        init->as_table()->insert_or_assign("file", (std::filesystem::path(path).parent_path() / p).string());
    }
  for (const auto& o : overrides) apply_override(root, o);
  return build_scene(root);
}

}  // namespace dmhs
