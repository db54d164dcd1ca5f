#include "particles/initial_particles.hpp"

#include <random>

#include "particles/channel_lattice.hpp"
#include "particles/density_equalisation.hpp"
#include "particles/valve_particles.hpp"

namespace dmhs {

void jitter_fluid_positions(ParticleSet& ps, const DomainShape& shape, double amplitude, std::uint64_t seed,
                            double dx) {
  if (!(amplitude > 0)) return;
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  // Distance to the nearest solid at the set-up (the leaflets' rest shape included).
  auto clearance = [&](double x, double y) {
    return shape.valve() ? shape.valve()->query(x, y).distance : shape.signed_distance(x, y);
  };
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::fluid) continue;
    const double x = shape.wrap_x(ps.x[i] + amplitude * (2.0 * uniform() - 1.0));
    const double y = ps.y[i] + amplitude * (2.0 * uniform() - 1.0);
    if (clearance(x, y) < std::min(clearance(ps.x[i], ps.y[i]), 0.5 * dx)) continue;  // no closer to a solid
    ps.x[i] = x;
    ps.y[i] = y;
  }
}

ParticleSet make_initial_particles(const ResolvedScene& rs, const DomainShape& shape,
                                   const std::function<double(double)>& initial_u, InitialParticleReport* report) {
  InitialParticleReport r;
  if (!shape.valve()) {
    ParticleSet ps = make_channel_lattice(rs, initial_u);
    jitter_fluid_positions(ps, shape, rs.scene.initial.position_jitter * rs.derived.dx, rs.scene.run.seed,
                           rs.derived.dx);
    r.fluid = static_cast<long long>(ps.count(Phase::fluid));
    r.wall = static_cast<long long>(ps.count(Phase::wall));
    if (report) *report = r;
    return ps;
  }
  const auto& d = rs.derived;
  const double rho0 = rs.scene.fluid.density, Z = shape.half_width();
  ValveParticleCounts c;
  ParticleSet ps = make_valve_particles(*shape.valve(), d.dx, d.wall_layers, d.support, rho0, &c);
  jitter_fluid_positions(ps, shape, rs.scene.initial.position_jitter * d.dx, rs.scene.run.seed, d.dx);
  r.fluid = c.fluid;
  r.wall = c.wall;
  r.leaflet = c.leaflet;
  if (d.relaxation_steps > 0)
    r.worst_density_near_curved_wall =
        relax_fluid_lattice(ps, *shape.valve(), d.dx, d.support, d.relaxation_steps);
  if (d.density_relaxation_steps > 0)
    r.worst_density_near_curved_wall =
        equalise_fluid_density(ps, *shape.valve(), d.dx, d.support, d.density_relaxation_steps);
  const double C = rs.scene.numerics.gradient_normalization ? d.lattice_moment : 1.0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.p[i] = rs.derived.background_pressure;
    ps.set_isotropic_norm(i, C);
    if (ps.phase[i] != Phase::fluid) continue;
    const double u = std::abs(ps.y[i]) < Z ? initial_u(ps.y[i]) : 0.0;
    ps.vx[i] = ps.ux[i] = u;
  }
  if (report) *report = r;
  return ps;
}

ResolvedScene with_counted_particles(ResolvedScene rs) {
  if (rs.derived.exact_counts) return rs;
  const DomainShape shape(rs);
  ResolvedScene no_relax = rs;
  no_relax.derived.relaxation_steps = 0;  // counting does not need the relaxed positions
  no_relax.derived.density_relaxation_steps = 0;
  InitialParticleReport r;
  make_initial_particles(no_relax, shape, [](double) { return 0.0; }, &r);
  auto& d = rs.derived;
  d.n_fluid = r.fluid;
  d.n_wall = r.wall;
  d.n_leaflet = r.leaflet;
  d.exact_counts = true;
  d.cost_particle_steps = static_cast<double>(d.steps) * static_cast<double>(d.n_fluid + d.n_wall);
  return rs;
}

}  // namespace dmhs
