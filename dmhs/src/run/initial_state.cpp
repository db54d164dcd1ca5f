#include "run/initial_state.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/point_sampler.hpp"
#include "io/vtk_snapshot.hpp"

namespace dmhs {

InitialStateReport apply_initial_file(Simulation& sim, const std::string& path) {
  const ResolvedScene& rs = sim.scene();
  ParticleSet all = read_particles_vtp(path);
  // Keep the snapshot's fluid; its spacing from the particle mass m = rho0 dx^2.
  ParticleSet src;
  const double rho0 = rs.scene.fluid.density;
  double mass = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all.phase[i] != Phase::fluid) continue;
    const std::size_t k = src.size();
    src.resize(k + 1);
    src.x[k] = all.x[i];
    src.y[k] = all.y[i];
    src.vx[k] = all.vx[i];
    src.vy[k] = all.vy[i];
    src.rho[k] = all.rho[i] > 0 ? all.rho[i] : rho0;
    src.m[k] = all.m[i] > 0 ? all.m[i] : rho0 * rs.derived.dx * rs.derived.dx;
    src.phase[k] = Phase::fluid;
    mass = src.m[k];
  }
  if (src.size() == 0) throw std::runtime_error(fmt::format("initial.file {}: no fluid particles", path));
  InitialStateReport r;
  r.source_fluid_particles = static_cast<long long>(src.size());
  r.source_spacing = std::sqrt(mass / rho0);
  const double support = rs.scene.numerics.support_factor * std::max(r.source_spacing, rs.derived.dx);

  const ParticleSet& ps = sim.particles();
  std::vector<double> x, y;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid) {
      x.push_back(ps.x[i]);
      y.push_back(ps.y[i]);
    }
  const PointSampler sampler(x, y, rs.derived.length, support);
  const SampledFields f = sampler.sample(src);
  r.min_coverage = *std::min_element(f.weight.begin(), f.weight.end());
  long long uncovered = 0;
  for (double w : f.weight) uncovered += w < 0.3;
  if (uncovered > 0)
    throw std::runtime_error(fmt::format(
        "initial.file {}: {} of the {} new fluid particles have no snapshot fluid within {:.3g} m (same geometry "
        "and periodic length needed)",
        path, uncovered, x.size(), support));
  // The sampler's points are the fluid particles in storage order.
  std::vector<double> u(ps.size(), 0.0), v(ps.size(), 0.0);
  std::size_t k = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid) {
      u[i] = f.u[k];
      v[i] = f.v[k];
      ++k;
    }
  sim.set_fluid_velocity(u, v);
  return r;
}

}  // namespace dmhs
