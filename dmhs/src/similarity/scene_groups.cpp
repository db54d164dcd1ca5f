#include "similarity/scene_groups.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "exact/channel_exact.hpp"
#include "io/probe_table.hpp"

namespace dmhs::similarity {

double expected_channel_velocity(const ResolvedScene& rs, std::string& source) {
  const Scene& s = rs.scene;
  const double Z = s.channel.half_width, nu = rs.derived.nu;
  switch (s.forcing.kind) {
    case ForcingKind::constant:
      source = "steady Poiseuille centreline |g| Z^2 / (2 nu)";
      return std::abs(s.forcing.acceleration) * Z * Z / (2.0 * nu);
    case ForcingKind::flux_controlled:
      source = "Poiseuille centreline 1.5 |forcing.mean_velocity|";
      return 1.5 * std::abs(s.forcing.mean_velocity);
    case ForcingKind::sinusoidal:
      if (s.forcing.peak_velocity) {
        source = "forcing.peak_velocity";
        return *s.forcing.peak_velocity;
      }
      source = "periodic Womersley centreline amplitude of forcing.amplitude";
      return std::abs(exact::WomersleyPeriodic({Z, nu}, rs.derived.g0, rs.derived.omega).complex_amplitude(0.0));
  }
  return 0;
}

MeasuredVelocity max_channel_velocity(const std::filesystem::path& run_dir) {
  const auto file = run_dir / "probes.csv";
  if (!std::filesystem::exists(file))
    throw std::runtime_error(fmt::format("--run: {} has no probes.csv (is it a dmhs run directory?)", run_dir.string()));
  const ProbeTable t = read_probe_csv(file);
  MeasuredVelocity m;
  for (const char* c : {"channel_max_velocity_m_per_s", "centreline_velocity_m_per_s"}) {
    bool present = false;
    for (const auto& name : t.columns) present = present || name == c;
    if (!present) continue;
    m.column = c;
    const auto u = t.series(c), time = t.series("time_s");
    for (std::size_t i = 0; i < u.size(); ++i)
      if (std::abs(u[i]) > m.value) m.value = std::abs(u[i]), m.time = time[i];
    break;
  }
  if (m.column.empty())
    throw std::runtime_error(fmt::format("--run: {} has neither channel_max_velocity_m_per_s nor "
                                         "centreline_velocity_m_per_s",
                                         file.string()));
  if (!(m.value > 0)) throw std::runtime_error(fmt::format("--run: {}: the fluid never moved (max |u| = 0)", file.string()));
  return m;
}

SceneGroups scene_groups(const ResolvedScene& rs, std::optional<double> velocity, const std::string& velocity_source) {
  const Scene& s = rs.scene;
  SceneGroups g;
  g.scene = s.name;
  GroupInputs& in = g.inputs;
  in.density = s.fluid.density;
  in.viscosity = s.fluid.viscosity;
  in.half_width = s.channel.half_width;
  in.frequency = s.forcing.kind == ForcingKind::sinusoidal ? s.forcing.frequency : 0.0;
  if (velocity) {
    in.velocity = *velocity;
    g.velocity_source = velocity_source.empty() ? "given (--velocity)" : velocity_source;
  } else {
    in.velocity = expected_channel_velocity(rs, g.velocity_source);
  }
  if (s.geometry == GeometryKind::valve) in.leaflet_length = s.valve.leaflet_length;
  if (s.geometry == GeometryKind::valve && s.membrane.model == MembraneModel::mass_spring) {
    const MembraneDerived& m = rs.derived.membrane;
    LeafletProperties p;
    p.flexural_rigidity = m.EI;
    p.thickness = m.thickness_equivalent;
    p.modulus_plane_strain = m.modulus_equivalent;
    if (s.membrane.youngs_modulus) p.youngs_modulus = *s.membrane.youngs_modulus;
    p.k_bond = m.k_bond;
    p.k_hinge = m.k_hinge;
    p.spacing = m.spacing;
    p.stiffness_source = m.stiffness_source;
    in.thickness = p.thickness;
    in.flexural_rigidity = p.flexural_rigidity;
    g.leaflet = p;
  }
  g.groups = groups_of(in);
  return g;
}

namespace {

std::string opt(const std::optional<double>& v, const char* absent) {
  return v ? fmt::format("{:.5g}", *v) : std::string(absent);
}

}  // namespace

std::string describe(const SceneGroups& g) {
  const GroupInputs& in = g.inputs;
  std::string o = fmt::format("{}: dimensionless groups (the paper's eqs 3-6)\n", g.scene);
  o += fmt::format("  fluid        rho = {:g} kg/m^3, mu = {:g} Pa s (nu = {:.4g} m^2/s)\n", in.density, in.viscosity,
                   in.viscosity / in.density);
  o += fmt::format("  channel      Z = {:g} m{}\n", in.half_width,
                   in.leaflet_length ? fmt::format(", leaflet L = {:g} m", *in.leaflet_length) : std::string());
  o += fmt::format("  forcing      f = {:g} Hz\n", in.frequency);
  o += fmt::format("  velocity     U = {:.5g} m/s ({})\n", in.velocity, g.velocity_source);
  if (g.leaflet) {
    const LeafletProperties& p = *g.leaflet;
    o += fmt::format("  leaflet      F = {:.5g} N m per depth (E I of a 1 m deep strip, N m^2), d = {:.5g} m, "
                     "E' = E/(1-nu^2) = {:.5g} Pa{}\n",
                     p.flexural_rigidity, p.thickness, p.modulus_plane_strain,
                     p.youngs_modulus ? fmt::format(", E = {:.5g} Pa", *p.youngs_modulus) : std::string());
    o += fmt::format("  chain        k_b = {:.5g} N/m^2, k_a = {:.5g} N at bead spacing l = {:.5g} m "
                     "(EA = 2 k_b l, EI = 2 k_a l; from {})\n",
                     p.k_bond, p.k_hinge, p.spacing, p.stiffness_source);
  } else {
    o += "  leaflet      none with a stiffness (N_f, N_R need membrane.model = \"mass_spring\")\n";
  }
  const Groups& r = g.groups;
  o += fmt::format("  Re     = rho U Z / mu                = {:.5g}\n", r.reynolds);
  o += fmt::format("  Lambda = Z / L                       = {}\n", opt(r.aspect, "n/a (no leaflet)"));
  o += fmt::format("  N_f    = rho f^2 d^5 / (F / L)       = {}\n", opt(r.frequency_number, "n/a"));
  o += fmt::format("  N_R    = Re N_f                      = {}\n", opt(r.similarity, "n/a"));
  o += fmt::format("  alpha  = Z sqrt(2 pi f rho / mu)     = {}  (Womersley)\n", opt(r.womersley, "n/a (steady)"));
  return o;
}

nlohmann::json to_json(const SceneGroups& g) {
  using nlohmann::json;
  const GroupInputs& in = g.inputs;
  auto num = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json j;
  j["scene"] = g.scene;
  j["inputs"] = {{"density_kg_per_m3", in.density},
                 {"viscosity_pa_s", in.viscosity},
                 {"velocity_m_per_s", in.velocity},
                 {"velocity_source", g.velocity_source},
                 {"half_width_m", in.half_width},
                 {"frequency_hz", in.frequency},
                 {"leaflet_length_m", num(in.leaflet_length)}};
  if (g.leaflet) {
    const LeafletProperties& p = *g.leaflet;
    j["leaflet"] = {{"flexural_rigidity_n_m", p.flexural_rigidity},
                    {"thickness_m", p.thickness},
                    {"modulus_plane_strain_pa", p.modulus_plane_strain},
                    {"youngs_modulus_pa", num(p.youngs_modulus)},
                    {"k_bond_n_per_m2", p.k_bond},
                    {"k_hinge_n", p.k_hinge},
                    {"bead_spacing_m", p.spacing},
                    {"stiffness_source", p.stiffness_source}};
  } else {
    j["leaflet"] = nullptr;
  }
  const Groups& r = g.groups;
  j["groups"] = {{"reynolds", r.reynolds},
                 {"lambda", num(r.aspect)},
                 {"n_f", num(r.frequency_number)},
                 {"n_r", num(r.similarity)},
                 {"womersley", num(r.womersley)}};
  return j;
}

}  // namespace dmhs::similarity
