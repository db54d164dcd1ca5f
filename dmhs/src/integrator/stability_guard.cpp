#include "integrator/stability_guard.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace dmhs {

std::string Diagnosis::message() const {
  return fmt::format("simulation unstable: {}\n  where: {}\n  when:  {}\n  likely cause: {}", what, where, when, cause);
}

StabilityGuard::StabilityGuard(const ResolvedScene& rs, DomainShape g)
    : rho0_(rs.scene.fluid.density),
      limit_(rs.scene.numerics.max_density_deviation),
      c0_(rs.derived.sound_speed),
      mach_design_(rs.derived.u_max / rs.derived.sound_speed),
      u_max_(rs.derived.u_max),
      flexible_leaflets_(rs.scene.membrane.model == MembraneModel::mass_spring),
      coupling_dt_omega_(flexible_leaflets_ ? kAddedMassStepFactor * rs.derived.dt / rs.derived.dt_added_mass : 0.0),
      apart_dt_omega_(flexible_leaflets_ && rs.derived.dt_apart > rs.derived.dt
                          ? kAddedMassStepFactor * rs.derived.dt_apart / rs.derived.dt_added_mass_apart
                          : 0.0),
      impedance_(rs.derived.membrane.impedance_rate > 0),
      penetration_tolerance_(0.25 * rs.derived.dx),
      dt_over_limit_(rs.derived.dt / rs.derived.dt_limit),
      dt_limited_by_(rs.derived.dt_limited_by),
      geom_(std::move(g)) {}

std::optional<Diagnosis> StabilityGuard::check_leaflets(const ParticleSet& ps, const std::string& when) const {
  if (!flexible_leaflets_) return std::nullopt;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::wall || ps.face(i) == 0.0) continue;  // leaflet copies only
    const double speed = std::hypot(ps.vx[i], ps.vy[i]);
    const bool finite = std::isfinite(ps.x[i]) && std::isfinite(ps.y[i]) && std::isfinite(speed);
    if (finite && speed <= c0_) continue;
    const int leaflet = (static_cast<int>(ps.face(i)) - 1) / 4;
    return Diagnosis{
        finite ? fmt::format("leaflet blow-up: a leaflet particle moves at {:.3g} m/s, faster than the sound speed "
                             "c0 = {:.4g} m/s",
                             speed, c0_)
               : "leaflet blow-up: non-finite leaflet position or velocity",
        fmt::format("leaflet {} ({}), particle at (x, y) = ({:.6g}, {:.6g}) m", leaflet, leaflet == 0 ? "upper" : "lower",
                    ps.x[i], ps.y[i]),
        when,
        leaflet_cause(),
        "leaflet blow-up",
        "added mass"};
  }
  return std::nullopt;
}

std::string StabilityGuard::leaflet_cause() const {
  const std::string apart =
      apart_dt_omega_ > 0
          ? fmt::format(" within the film gap; apart, the step follows numerics.leaflet_gap_step with dt omega_1 = {:.3g}, "
                        "omega_1 = omega / sqrt(2) (false keeps the film step throughout)",
                        apart_dt_omega_)
          : std::string();
  return fmt::format("the explicitly coupled leaflet is unstable when it is light against the fluid it moves (added "
                     "mass): dt omega = {:.3g} here{}, omega = c0 sqrt(2 rho_f / (dx rho_s d)) (the derived step keeps "
                     "it at {:g}{}) -- lower numerics.dt_factor, raise membrane.density, or check "
                     "the chain's sub-steps and dashpots in `dmhs check`",
                     coupling_dt_omega_, apart, kAddedMassStepFactor,
                     impedance_ ? " with the impedance step too; its film runs failed from 0.34"
                                : "; runs failed from 0.34; numerics.leaflet_impedance holds light leaflets apart "
                                  "far beyond");
}

StabilityGuard::Cause StabilityGuard::likely_cause(const ParticleSet& ps, const std::string& kind) const {
  double vmax = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid && std::isfinite(ps.vx[i]) && std::isfinite(ps.vy[i]))
      vmax = std::max(vmax, std::hypot(ps.vx[i], ps.vy[i]));
  const double mach = vmax / c0_;
  // A leaflet far faster than the fluid around it is blowing up (below the sound
  // speed check_leaflets uses); whatever failed first, that is the cause.
  if (flexible_leaflets_) {
    double vleaf = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.phase[i] == Phase::wall && ps.face(i) != 0.0 && std::isfinite(ps.vx[i]) && std::isfinite(ps.vy[i]))
        vleaf = std::max(vleaf, std::hypot(ps.vx[i], ps.vy[i]));
    if (vleaf > std::max(2.0 * vmax, u_max_))
      return {"added mass",
              fmt::format("the leaflets move at up to {:.3g} m/s, {:.3g} x the fastest fluid particle and above the "
                          "scene's velocity scale u_max = {:.3g} m/s: a leaflet blow-up -- {}",
                          vleaf, vmax > 0 ? vleaf / vmax : 0.0, u_max_, leaflet_cause())};
  }
  if (dt_over_limit_ > 1.0 + 1e-9)
    return {"time step", fmt::format("the time step is {:.3g} x its stability limit, the {} criterion's "
                                     "(numerics.beyond_limits): lower numerics.dt_factor to 1 or less",
                                     dt_over_limit_, dt_limited_by_)};
  if (mach > 0.2 || mach_design_ > 0.2)
    return {"Mach", fmt::format("sound speed too low for the observed velocity: max |v| = {:.4g} m/s gives Mach "
                                "{:.3g} with c0 = {:.4g} m/s (design Mach {:.3g}); weak compressibility needs Mach "
                                "<= 0.1 -- raise numerics.sound_speed or leave it to be derived",
                                vmax, mach, c0_, mach_design_)};
  if (kind == "wall")
    return {"wall penetration", "wall penetration: the wall pressure could not stop the particle -- check the wall "
                                "thickness (numerics.wall_layers) and lower numerics.dt_factor"};
  if (kind == "nan")
    return {"time step", "numerical blow-up with Mach and time step inside their limits -- lower numerics.dt_factor "
                         "and check the forcing for impulsive changes"};
  return {"tensile instability or resolution",
          "density drift with Mach and time step inside their limits: tensile instability or under-resolved "
          "flow -- add numerics.background_pressure, refine the resolution or lower numerics.dt_factor"};
}

std::optional<Diagnosis> StabilityGuard::check(const ParticleSet& ps, double t, long long step) const {
  const std::string when = fmt::format("step {}, t = {:.6g} s", step, t);
  if (auto d = check_leaflets(ps, when)) return d;
  // Three parallel scans with the serial loop's outcome: the first fluid particle (in
  // index order) that is non-finite or behind a wall, else the first of the densest.
  // (Chunks dealt round the threads: the particles next to the curved walls, whose
  // distance costs most, are not all one thread's.)
  const std::size_t n = ps.size();
  auto finite = [&](std::size_t i) {
    return std::isfinite(ps.x[i]) && std::isfinite(ps.y[i]) && std::isfinite(ps.vx[i]) && std::isfinite(ps.vy[i]) &&
           std::isfinite(ps.rho[i]) && std::isfinite(ps.p[i]);
  };
  // The SPH wall surface lies half a spacing in front of the first wall layer; a
  // fluid particle may graze it at a sharp corner. It has gone through once it is
  // more than a quarter spacing behind the surface (halfway to the first layer).
  // The valve's distance costs two nearest-point searches per particle. It is
  // 1-Lipschitz, d(r) >= d(r_seen) - |r - r_seen|: a particle whose last evaluated
  // distance, less the way it has moved since, still lies in front of the tolerance by
  // a margin is not behind the wall, and is not evaluated again (most of the fluid: it
  // moves ~1e-4 m between checks); every particle the full test would find behind is
  // still evaluated. (The plane channel's distance costs less than the test.)
  const bool prefilter = geom_.valve() != nullptr;
  if (prefilter) {
    std::int32_t max_id = -1;
    for (auto id : ps.id) max_id = std::max(max_id, id);
    if (seen_.size() < static_cast<std::size_t>(max_id) + 1)
      seen_.resize(static_cast<std::size_t>(max_id) + 1, SeenDistance{0.0, 0.0, -std::numeric_limits<double>::infinity()});
  }
  auto behind_wall = [&](std::size_t i) {
    if (!prefilter) return geom_.signed_distance(ps.x[i], ps.y[i]) < -penetration_tolerance_;
    SeenDistance& seen = seen_[static_cast<std::size_t>(ps.id[i])];  // (ids are distinct: no two threads share one)
    const double room = seen.d + penetration_tolerance_ - 1e-9 * (1.0 + std::abs(seen.d));  // [m] (margin: rounding)
    const double mx = ps.x[i] - seen.x, my = ps.y[i] - seen.y;
    if (room > 0 && mx * mx + my * my < room * room) return false;
    const double d = geom_.signed_distance(ps.x[i], ps.y[i]);
    seen = {ps.x[i], ps.y[i], d};
    return d < -penetration_tolerance_;
  };
  std::size_t first_bad = n;
#pragma omp parallel for schedule(static, 512) reduction(min : first_bad)
  for (std::size_t i = 0; i < n; ++i)
    if (ps.phase[i] == Phase::fluid && (!finite(i) || behind_wall(i))) first_bad = std::min(first_bad, i);
  if (first_bad < n) {
    const std::size_t i = first_bad;
    if (!finite(i)) {
      const Cause c = likely_cause(ps, "nan");
      return Diagnosis{"non-finite value (NaN or inf) in position, velocity, density or pressure",
                       fmt::format("fluid particle id {}", ps.id[i]), when, c.text, "NaN", c.tag};
    }
    const Cause c = likely_cause(ps, "wall");
    return Diagnosis{geom_.valve() ? "fluid particle left the fluid domain through a wall or a leaflet"
                                   : "fluid particle left the fluid domain through a wall",
                     fmt::format("fluid particle id {} at (x, y) = ({:.6g}, {:.6g}) m, {:.3g} m inside the solid",
                                 ps.id[i], ps.x[i], ps.y[i], -geom_.signed_distance(ps.x[i], ps.y[i])),
                     when, c.text, "wall penetration", c.tag};
  }
  auto deviation = [&](std::size_t i) { return std::abs(ps.rho[i] / rho0_ - 1.0); };
  double worst_dev = 0;
#pragma omp parallel for schedule(static) reduction(max : worst_dev)
  for (std::size_t i = 0; i < n; ++i)
    if (ps.phase[i] == Phase::fluid) worst_dev = std::max(worst_dev, deviation(i));
  std::size_t worst = n;
  if (worst_dev > limit_) {
#pragma omp parallel for schedule(static) reduction(min : worst)
    for (std::size_t i = 0; i < n; ++i)
      if (ps.phase[i] == Phase::fluid && deviation(i) == worst_dev) worst = std::min(worst, i);
  }
  if (worst_dev > limit_) {
    const Cause c = likely_cause(ps, "density");
    return Diagnosis{fmt::format("density deviation {:.3g} % above the {:.3g} % limit "
                                 "(numerics.max_density_deviation)",
                                 100 * worst_dev, 100 * limit_),
                     fmt::format("fluid particle id {} at (x, y) = ({:.6g}, {:.6g}) m", ps.id[worst], ps.x[worst],
                                 ps.y[worst]),
                     when, c.text, "density blow-up", c.tag};
  }
  return std::nullopt;
}

}  // namespace dmhs
