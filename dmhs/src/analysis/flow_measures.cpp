#include "analysis/flow_measures.hpp"

#include <cmath>

#include "core/deterministic_reduce.hpp"

namespace dmhs {

FlowMeasures measure_flow(const ParticleSet& ps, double rho0, double dx) {
  FlowMeasures f;
  const std::size_t n = ps.size();
  auto fluid = [&](std::size_t i) { return ps.phase[i] == Phase::fluid; };
  f.mass = deterministic_sum(n, [&](std::size_t i) { return fluid(i) ? ps.m[i] : 0.0; });
  f.momentum_x = deterministic_sum(n, [&](std::size_t i) { return fluid(i) ? ps.m[i] * ps.vx[i] : 0.0; });
  f.kinetic_energy = deterministic_sum(n, [&](std::size_t i) {
    return fluid(i) ? 0.5 * ps.m[i] * (ps.vx[i] * ps.vx[i] + ps.vy[i] * ps.vy[i]) : 0.0;
  });
  f.bulk_velocity = f.momentum_x / f.mass;
  f.transverse_velocity_rms =
      std::sqrt(deterministic_sum(n, [&](std::size_t i) { return fluid(i) ? ps.m[i] * ps.vy[i] * ps.vy[i] : 0.0; }) /
                f.mass);
  for (std::size_t i = 0; i < n; ++i) {
    if (!fluid(i)) continue;
    ++f.fluid_particles;
    f.max_speed = std::max(f.max_speed, std::hypot(ps.vx[i], ps.vy[i]));
    f.max_density_deviation = std::max(f.max_density_deviation, std::abs(ps.rho[i] / rho0 - 1.0));
  }
  f.centreline_velocity = centreline_mean(ps, dx, [&](std::size_t i) { return ps.vx[i]; });
  return f;
}

}  // namespace dmhs
