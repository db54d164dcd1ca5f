#include "particles/channel_lattice.hpp"

#include "geometry/channel_geometry.hpp"

namespace dmhs {

ParticleSet make_channel_lattice(const ResolvedScene& rs, const std::function<double(double)>& initial_u) {
  const auto& d = rs.derived;
  const double Z = rs.scene.channel.half_width;
  const double rho0 = rs.scene.fluid.density;
  const ChannelGeometry geom{Z, d.length};
  ParticleSet ps;
  ps.resize(static_cast<std::size_t>(d.n_fluid + d.n_wall));
  std::size_t k = 0;
  auto add = [&](double x, double y, Phase ph, double u) {
    ps.x[k] = x;
    ps.y[k] = y;
    ps.vx[k] = ps.ux[k] = u;
    ps.rho[k] = rho0;
    ps.m[k] = d.particle_mass;
    ps.p[k] = rs.derived.background_pressure;
    ps.set_isotropic_norm(k, rs.scene.numerics.gradient_normalization ? d.lattice_moment : 1.0);
    ps.phase[k] = ph;
    ps.id[k] = static_cast<std::int32_t>(k);
    ++k;
  };
  for (int j = 0; j < d.particles_across; ++j) {
    const double y = -Z + (j + 0.5) * d.dx;
    const double u = initial_u(y);
    for (int i = 0; i < d.columns; ++i) add((i + 0.5) * d.dx, y, Phase::fluid, u);
  }
  for (int l = 0; l < d.wall_layers; ++l)
    for (int side = 0; side < 2; ++side) {
      const double y = side == 0 ? -Z - (l + 0.5) * d.dx : Z + (l + 0.5) * d.dx;
      for (int i = 0; i < d.columns; ++i) {
        const double x = (i + 0.5) * d.dx;
        double nx, ny;
        geom.wall_normal(x, y, nx, ny);
        ps.set_wall_fields(k, nx, ny, -geom.signed_distance(x, y));
        add(x, y, Phase::wall, 0.0);
      }
    }
  return ps;
}

}  // namespace dmhs
