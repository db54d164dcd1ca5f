#include "particles/initial_particles.hpp"

#include "particles/channel_lattice.hpp"
#include "particles/density_equalisation.hpp"
#include "particles/valve_particles.hpp"

namespace dmhs {

ParticleSet make_initial_particles(const ResolvedScene& rs, const DomainShape& shape,
                                   const std::function<double(double)>& initial_u, InitialParticleReport* report) {
  InitialParticleReport r;
  if (!shape.valve()) {
    ParticleSet ps = make_channel_lattice(rs, initial_u);
    r.fluid = static_cast<long long>(ps.count(Phase::fluid));
    r.wall = static_cast<long long>(ps.count(Phase::wall));
    if (report) *report = r;
    return ps;
  }
  const auto& d = rs.derived;
  const double rho0 = rs.scene.fluid.density, Z = shape.half_width();
  ValveParticleCounts c;
  ParticleSet ps = make_valve_particles(*shape.valve(), d.dx, d.wall_layers, d.support, rho0, &c);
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
    ps.moment[i] = C;
    if (ps.phase[i] != Phase::fluid) continue;
    const double u = std::abs(ps.y[i]) < Z ? initial_u(ps.y[i]) : 0.0;
    ps.vx[i] = ps.ux[i] = ps.wx[i] = u;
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
