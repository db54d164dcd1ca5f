#pragma once
// The initial particle set of a resolved scene, whichever geometry it uses, with
// the initial velocity u(y) along x given to every fluid particle (zero in the
// chamber of a valve, |y| > Z), masses rho0 x (area each particle stands for), the
// lattice kernel moment and the background pressure.
#include <cstdint>
#include <functional>

#include "geometry/domain_shape.hpp"
#include "particles/particle_set.hpp"
#include "scene/resolved_scene.hpp"

namespace dmhs {

struct InitialParticleReport {
  long long fluid = 0, wall = 0, leaflet = 0;
  double worst_density_near_curved_wall = 0;  // |rho/rho0 - 1| after relaxation (valve), 0 for the channel
};

ParticleSet make_initial_particles(const ResolvedScene& rs, const DomainShape& shape,
                                   const std::function<double(double)>& initial_u,
                                   InitialParticleReport* report = nullptr);

/// initial.position_jitter: fluid particle k moves by a (2 r - 1) per coordinate, r
/// uniform in [0, 1) from the 53 high bits of mt19937_64(seed) draws in particle
/// order (the same numbers on every platform, unlike the standard distributions); a
/// move that would bring a particle closer to a solid than both its old distance
/// and dx / 2 is not made (its draws are still used).
void jitter_fluid_positions(ParticleSet& ps, const DomainShape& shape, double amplitude, std::uint64_t seed,
                            double dx);

/// The resolved scene with its particle counts taken from the particle set itself.
ResolvedScene with_counted_particles(ResolvedScene rs);

}  // namespace dmhs
