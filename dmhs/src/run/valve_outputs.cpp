#include "run/valve_outputs.hpp"

#include <cmath>

#include "analysis/shear_stress.hpp"
#include "analysis/steadiness.hpp"
#include "core/deterministic_reduce.hpp"
#include "io/vtk_snapshot.hpp"

namespace dmhs {

namespace {

PointSampler probe_points(const ResolvedScene& rs, const ValveGeometry& g, std::size_t& section_points, double& xu,
                          double& xd) {
  const double Z = g.spec().half_width;
  std::vector<double> x, y;
  for (const Vec2& p : g.probe_points(rs.derived.dx)) {  // tips, chamber centre
    x.push_back(g.wrap_x(p.x));
    y.push_back(p.y);
  }
  // Sections one half-width upstream and downstream of the chamber.
  xu = g.wrap_x(g.chamber_x() - g.junction_half_span() - Z);
  xd = g.wrap_x(g.chamber_x() + g.junction_half_span() + Z);
  section_points = static_cast<std::size_t>(rs.derived.particles_across);
  for (double xs : {xu, xd})
    for (std::size_t j = 0; j < section_points; ++j) {
      x.push_back(xs);
      y.push_back(-Z + (static_cast<double>(j) + 0.5) * 2.0 * Z / static_cast<double>(section_points));
    }
  return PointSampler(std::move(x), std::move(y), rs.derived.length, rs.derived.support, SamplingOrder::linear);
}

PointSampler fluid_sites(const ResolvedScene& rs, const ParticleSet& ps) {
  std::vector<double> x, y;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid) {
      x.push_back(ps.x[i]);
      y.push_back(ps.y[i]);
    }
  return PointSampler(std::move(x), std::move(y), rs.derived.length, rs.derived.support, SamplingOrder::linear);
}

}  // namespace

ValveOutputs::ValveOutputs(const ResolvedScene& rs, const Simulation& sim)
    : rs_(rs),
      probes_(probe_points(rs, *sim.geometry().valve(), section_points_, x_up_, x_down_)),
      field_points_(fluid_sites(rs, sim.particles())),
      enabled_(rs.scene.averaging.enabled) {
  const std::size_t n = field_points_.size();
  for (auto* v : {&su_, &sv_, &sp_, &st_, &suu_, &svv_, &sw_}) v->assign(n, 0.0);
}

std::vector<std::string> ValveOutputs::probe_columns() const {
  std::vector<std::string> c;
  for (const char* p : ValveGeometry::probe_names())
    for (const char* q : {"u_m_per_s", "v_m_per_s", "p_pa"}) c.push_back(std::string(p) + "_" + q);
  c.insert(c.end(), {"flux_velocity_m_per_s", "driving_pressure_drop_pa", "section_pressure_drop_pa",
                     "sinus_kinetic_energy_j_per_m", "channel_max_velocity_m_per_s"});
  return c;
}

// The largest |u| across a section (signed), over the sampled points inside the fluid.
double ValveOutputs::section_max_velocity(const SampledFields& f, std::size_t first) const {
  double best = 0;
  for (std::size_t j = first; j < first + section_points_; ++j)
    if (f.weight[j] > 0.5 && std::abs(f.u[j]) > std::abs(best)) best = f.u[j];
  return best;
}

double ValveOutputs::section_pressure(const SampledFields& f, std::size_t first) const {
  double s = 0;
  int n = 0;
  for (std::size_t j = first; j < first + section_points_; ++j)
    if (f.weight[j] > 0.5) {
      s += f.p[j];
      ++n;
    }
  return n ? s / n : 0.0;
}

std::vector<double> ValveOutputs::probe_values(const Simulation& sim) const {
  const SampledFields f = probes_.sample(sim.particles());
  std::vector<double> v;
  for (std::size_t k = 0; k < 3; ++k) v.insert(v.end(), {f.u[k], f.v[k], f.p[k]});
  const double rho0 = rs_.scene.fluid.density, g = sim.current_gx(), L = rs_.derived.length;
  double span = x_down_ - x_up_;
  if (span < 0) span += L;
  const double dp = section_pressure(f, 3) - section_pressure(f, 3 + section_points_) + rho0 * g * span;
  // Kinetic energy of the fluid in the chamber's caps beyond the channel strip: the
  // slowest part of the flow to settle (the sinus vortices spin up viscously).
  const ParticleSet& ps = sim.particles();
  const double Z = rs_.scene.channel.half_width;
  const double ke_sinus = deterministic_sum(ps.size(), [&](std::size_t i) {
    return ps.phase[i] == Phase::fluid && std::abs(ps.y[i]) > Z
               ? 0.5 * ps.m[i] * (ps.vx[i] * ps.vx[i] + ps.vy[i] * ps.vy[i])
               : 0.0;
  });
  // The channel velocity the paper's U is (its maximum in the channel), taken on the
  // side the flow comes from (the upstream section in forward flow, the downstream one
  // in backflow), where the valve's jet does not reach.
  const double flux = sim.flux_velocity();
  const double u_channel = section_max_velocity(f, flux >= 0 ? 3 : 3 + section_points_);
  v.insert(v.end(), {flux, rho0 * g * L, dp, ke_sinus, u_channel});
  return v;
}

void ValveOutputs::update(Simulation& sim, const ProbeTable& probes) {
  if (!enabled_ || done_) return;
  const auto& a = rs_.scene.averaging;
  const double t = sim.time(), eps = 1e-9 * rs_.derived.dt;
  if (!started_) {
    bool start = false;
    if (a.start) {
      start = t >= *a.start - eps;
    } else if (!probes.rows.empty() && probes.rows.back()[0] >= 2 * rs_.derived.steady_window - eps &&
               probes.rows.back()[0] >= t - eps) {
      // Test at each new probe row (the row just recorded at this time).
      const auto T = probes.series("time_s");
      const std::vector<std::vector<double>> signals = {probes.series("kinetic_energy_j_per_m"),
                                                        probes.series("sinus_kinetic_energy_j_per_m"),
                                                        probes.series("g_x_m_per_s2")};
      const auto changes = window_changes_at(T, signals, rs_.derived.steady_window, T.size() - 1);
      // Steady once the test has held at every probe row for one window.
      if (!all_pass(changes, a.steady_tolerance)) passing_since_ = -1;
      else if (passing_since_ < 0) passing_since_ = t;
      if (passing_since_ >= 0 && t - passing_since_ >= rs_.derived.steady_window - eps) {
        start = true;
        steady_time_ = t;
        steady_changes_.clear();
        steady_significance_.clear();
        for (const auto& c : changes) {
          steady_changes_.push_back(c.relative);
          steady_significance_.push_back(c.significance);
        }
      }
    }
    if (!start) return;
    started_ = true;
    start_ = t;
    next_sample_ = t;
  }
  if (t < next_sample_ - eps) return;
  const std::vector<double> tau = shear_stress(rs_, sim.particles(), sim.neighbors());
  const SampledFields f = field_points_.sample(sim.particles(), &tau);
  for (std::size_t i = 0; i < f.u.size(); ++i) {
    su_[i] += f.u[i];
    sv_[i] += f.v[i];
    sp_[i] += f.p[i];
    st_[i] += f.tau[i];
    suu_[i] += f.u[i] * f.u[i];
    svv_[i] += f.v[i] * f.v[i];
    sw_[i] += f.weight[i];
  }
  fallbacks_ += f.shepard_fallbacks;
  ++samples_;
  next_sample_ += rs_.derived.average_interval;
  if (t >= start_ + a.window - eps) done_ = true;
}

nlohmann::json ValveOutputs::state() const {
  return {{"started", started_}, {"done", done_},          {"start", start_}, {"next_sample", next_sample_},
          {"steady_time", steady_time_}, {"steady_changes", steady_changes_},
          {"steady_significance", steady_significance_}, {"passing_since", passing_since_},
          {"samples", samples_}, {"shepard_fallbacks", fallbacks_},
          {"su", su_},           {"sv", sv_},              {"sp", sp_},       {"st", st_},
          {"suu", suu_},         {"svv", svv_},            {"sw", sw_}};
}

void ValveOutputs::restore(const nlohmann::json& j) {
  started_ = j.at("started");
  done_ = j.at("done");
  start_ = j.at("start");
  next_sample_ = j.at("next_sample");
  steady_time_ = j.at("steady_time");
  steady_changes_ = j.at("steady_changes").get<std::vector<double>>();
  steady_significance_ = j.value("steady_significance", std::vector<double>{});
  passing_since_ = j.value("passing_since", -1.0);
  samples_ = j.at("samples");
  fallbacks_ = j.value("shepard_fallbacks", 0LL);  // (checkpoints written before it had none)
  su_ = j.at("su").get<std::vector<double>>();
  sv_ = j.at("sv").get<std::vector<double>>();
  sp_ = j.at("sp").get<std::vector<double>>();
  st_ = j.at("st").get<std::vector<double>>();
  suu_ = j.at("suu").get<std::vector<double>>();
  svv_ = j.at("svv").get<std::vector<double>>();
  sw_ = j.at("sw").get<std::vector<double>>();
}

nlohmann::json ValveOutputs::metrics(const ProbeTable& probes) const {
  using nlohmann::json;
  const auto& s = rs_.scene;
  const auto& d = rs_.derived;
  json m;
  const double U = s.forcing.kind == ForcingKind::flux_controlled ? s.forcing.mean_velocity : 0.0;
  // Window over which the time statistics are taken: the averaging window, or the
  // last quarter of the run when there was none.
  const auto T = probes.series("time_s");
  if (T.empty()) return m;
  const double t_end = T.back();
  const double t0 = started_ ? start_ : t_end - 0.25 * t_end;
  auto mean_of = [&](const std::string& col, double* maxdev_from = nullptr, double ref = 0) {
    const auto v = probes.series(col);
    double sum = 0, worst = 0;
    int n = 0;
    for (std::size_t k = 0; k < T.size(); ++k)
      if (T[k] >= t0 - 1e-12) {
        sum += v[k];
        worst = std::max(worst, std::abs(v[k] - ref));
        ++n;
      }
    if (maxdev_from) *maxdev_from = worst;
    return n ? sum / n : 0.0;
  };
  // Batch-means standard error of a time average over the statistics window (8
  // batches; an underestimate when the batches are correlated).
  auto standard_error_of = [&](const std::string& col) {
    return window_statistics(T, probes.series(col), t0, t_end).standard_error;
  };
  m["statistics_window_s"] = {t0, t_end};
  // When the test passes first over the whole record (also for runs with a fixed
  // averaging start or none): -1 if it never does.
  const auto first = first_steady_time(T,
                                       {probes.series("kinetic_energy_j_per_m"),
                                        probes.series("sinus_kinetic_energy_j_per_m"), probes.series("g_x_m_per_s2")},
                                       d.steady_window > 0 ? d.steady_window : 0.25 * t_end,
                                       s.averaging.steady_tolerance);
  m["first_steady_time_s"] = first ? first->time : -1.0;
  m["steady"] = {{"reached", steady_time_ >= 0 || (s.averaging.start.has_value() && started_)},
                 {"test", s.averaging.start ? "fixed start"
                                            : "two-window means of the kinetic energy, the sinus kinetic energy and g: "
                                              "relative change <= tolerance or change <= 2 batch-means standard "
                                              "errors, held for one window (analysis/steadiness.hpp)"},
                 {"time_s", steady_time_},
                 {"relative_changes", steady_changes_},
                 {"significance", steady_significance_},
                 {"window_s", d.steady_window},
                 {"tolerance", s.averaging.steady_tolerance}};
  m["averaging"] = {{"enabled", enabled_}, {"started", started_}, {"complete", done_},
                    {"start_s", started_ ? start_ : -1.0}, {"window_s", s.averaging.window}, {"samples", samples_},
                    {"sampling", "first-order moving least squares at the fixed points (analysis/point_sampler.hpp)"},
                    {"shepard_fallbacks", fallbacks_}};
  double flux_dev = 0;
  const double flux = mean_of("flux_velocity_m_per_s", &flux_dev, U);
  m["flux_velocity"] = {{"target_m_per_s", U},
                        {"mean_m_per_s", flux},
                        {"mean_rel_error", U != 0 ? flux / U - 1.0 : 0.0},
                        {"max_abs_deviation_m_per_s", flux_dev}};
  const double drive = mean_of("driving_pressure_drop_pa");
  const double poiseuille = 3.0 * s.fluid.viscosity * U * d.length / (s.channel.half_width * s.channel.half_width);
  m["pressure_drop_pa"] = {{"driving_mean", drive},
                           {"driving_standard_error", standard_error_of("driving_pressure_drop_pa")},
                           {"sections_mean", mean_of("section_pressure_drop_pa")},
                           {"sections_standard_error", standard_error_of("section_pressure_drop_pa")},
                           {"plane_poiseuille_same_length", poiseuille},
                           {"valve_loss", drive - poiseuille},
                           {"sections_x_m", {x_up_, x_down_}}};
  json probes_mean, probes_se;
  for (const char* p : ValveGeometry::probe_names())
    for (const char* q : {"u_m_per_s", "v_m_per_s", "p_pa"}) {
      const std::string col = std::string(p) + "_" + q;
      probes_mean[col] = mean_of(col);
      probes_se[col] = standard_error_of(col);
    }
  m["probe_means"] = probes_mean;
  m["probe_standard_errors"] = probes_se;
  return m;
}

void ValveOutputs::write(const std::filesystem::path& out_dir) const {
  if (samples_ == 0) return;
  const std::size_t n = su_.size();
  const double inv = 1.0 / static_cast<double>(samples_);
  PointField vel{"mean_velocity", 2, {}}, rms{"velocity_rms", 2, {}};
  PointField p{"mean_pressure", 1, {}}, tau{"mean_shear_stress", 1, {}}, w{"coverage", 1, {}};
  for (std::size_t i = 0; i < n; ++i) {
    const double mu = su_[i] * inv, mv = sv_[i] * inv;
    vel.values.insert(vel.values.end(), {mu, mv});
    rms.values.insert(rms.values.end(), {std::sqrt(std::max(0.0, suu_[i] * inv - mu * mu)),
                                         std::sqrt(std::max(0.0, svv_[i] * inv - mv * mv))});
    p.values.push_back(sp_[i] * inv);
    tau.values.push_back(st_[i] * inv);
    w.values.push_back(sw_[i] * inv);
  }
  write_points_vtp(out_dir / "mean_fields.vtp", field_points_.x(), field_points_.y(), {vel, rms, p, tau, w},
                   start_ + rs_.scene.averaging.window);
}

}  // namespace dmhs
