#pragma once
// The initial particle set of a resolved scene, whichever geometry it uses, with
// the initial velocity u(y) along x given to every fluid particle (zero in the
// chamber of a valve, |y| > Z), masses rho0 x (area each particle stands for), the
// lattice kernel moment and the background pressure.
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

/// The resolved scene with its particle counts taken from the particle set itself.
ResolvedScene with_counted_particles(ResolvedScene rs);

}  // namespace dmhs
