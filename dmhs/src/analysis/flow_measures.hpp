#pragma once
// Scalar measures of the fluid state, with thread-count independent reductions.
#include "particles/particle_set.hpp"

namespace dmhs {

struct FlowMeasures {
  double mass = 0;                // total fluid mass per unit depth [kg/m]
  double momentum_x = 0;          // [kg/s per m depth]
  double bulk_velocity = 0;       // mass-weighted mean x-velocity [m/s]
  double centreline_velocity = 0; // mean x-velocity of particles with |y| < dx [m/s]
  double kinetic_energy = 0;      // [J/m]
  double max_speed = 0;           // [m/s]
  double transverse_velocity_rms = 0;  // mass-weighted rms of u_y [m/s]: zero in any 1D channel flow
  double max_density_deviation = 0;  // max |rho/rho0 - 1|
  std::size_t fluid_particles = 0;
};

FlowMeasures measure_flow(const ParticleSet& ps, double rho0, double dx);

/// Mean of f(i) over the centreline particles (fluid with |y| < dx).
template <class F>
double centreline_mean(const ParticleSet& ps, double dx, F&& f) {
  double s = 0;
  std::size_t c = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid && ps.y[i] < dx && ps.y[i] > -dx) {
      s += f(i);
      ++c;
    }
  return c ? s / static_cast<double>(c) : 0.0;
}

}  // namespace dmhs
