#pragma once
// Initial state from an earlier run (initial.velocity = "file"): the fluid velocity
// of a particle snapshot written by `dmhs run` (any resolution, same geometry),
// interpolated onto the new fluid particles by Shepard interpolation at their
// positions (analysis/point_sampler.hpp) with a support of 2.6 spacings of the
// coarser of the two sets. Every new fluid particle must have snapshot fluid within
// that support; otherwise the geometries differ and the run is refused.
#include <string>

#include "integrator/simulation.hpp"

namespace dmhs {

struct InitialStateReport {
  long long source_fluid_particles = 0;
  double source_spacing = 0;  // [m], from the particle mass
  double min_coverage = 0;    // smallest Shepard weight sum_j V_j W at a new particle
};

/// Throws std::runtime_error naming the file for an unreadable snapshot or one that
/// does not cover the new particles.
InitialStateReport apply_initial_file(Simulation& sim, const std::string& path);

}  // namespace dmhs
