// Particle set-up of the valve: the wall particles sit where the exported boundary
// curves say the walls are, and after a short relaxation the fluid next to the
// curved chamber wall has the right summation density.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry/valve_geometry.hpp"
#include "particles/valve_particles.hpp"

using namespace dmhs;

namespace {
const ValveGeometry g{ValveSpec{}};
const double dx = 0.025 / 40;  // level 1: 40 particles across 2Z
const double support = 2.6 * dx;
const int layers = 3;

double distance_to_curves(const std::vector<BoundaryCurve>& curves, double x, double y) {
  double best = std::numeric_limits<double>::max();
  for (const auto& c : curves) {
    const std::size_t n = c.points.size(), segs = c.closed ? n : n - 1;
    for (std::size_t k = 0; k < segs; ++k) {
      const Vec2 a = c.points[k], b = c.points[(k + 1) % n];
      const double ex = b.x - a.x, ey = b.y - a.y, L2 = ex * ex + ey * ey;
      const double t = std::clamp(((x - a.x) * ex + (y - a.y) * ey) / L2, 0.0, 1.0);
      best = std::min(best, std::hypot(x - a.x - t * ex, y - a.y - t * ey));
    }
  }
  return best;
}
}  // namespace

TEST(ValveParticles, FirstWallLayerLiesHalfASpacingBehindTheExportedCurves) {
  ValveParticleCounts c;
  const ParticleSet ps = make_valve_particles(g, dx, layers, 1056.0, &c);
  EXPECT_GT(c.fluid, 1000);
  EXPECT_GT(c.wall, 100);
  EXPECT_GT(c.leaflet, 10);
  const auto curves = g.boundary_curves(dx / 20);  // polyline chords sag < dx/1000 on the arcs
  int checked = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::wall || ps.wall_depth[i] < 0 || ps.wall_depth[i] > 0.75 * dx) continue;
    // Skip the junction corners, where the nearest curve point is the corner itself.
    if (std::abs(std::abs(ps.x[i] - g.chamber_x()) - g.junction_half_span()) < 2 * dx) continue;
    ++checked;
    EXPECT_NEAR(distance_to_curves(curves, ps.x[i], ps.y[i]), 0.5 * dx, 0.1 * dx) << ps.x[i] << " " << ps.y[i];
  }
  EXPECT_GT(checked, 200);
}

TEST(ValveParticles, NoFluidParticleInsideAWallOrLeaflet) {
  const ParticleSet ps = make_valve_particles(g, dx, layers, 1056.0);
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid) {
      const auto q = g.query(ps.x[i], ps.y[i]);
      EXPECT_EQ(q.region, Region::fluid);
      EXPECT_GE(q.distance, 0.5 * dx * (1 - 1e-9));
    }
}

// NOT MET YET (issue 3): measured 2026-12-14 at 40 across, relative to the bulk
// lattice value (Wendland C2 at 2.6 dx sums to 1.0105 rho0 on the square lattice):
// worst deviation next to the chamber arc 23 % unrelaxed (lattice points up to 1 dx
// from the arc), 9.1 % after 100 shifting steps (beta 0.02), 6.1 % after 300 (0.05),
// 5.2 % after 500 (0.1), while the bulk drifted to 1.02-1.04. The simple shifting
// does not converge to a uniform state; a proper relaxation (background-pressure
// dynamics with damping, or a boundary-fitted first fluid layer) is the next step.
TEST(ValveParticles, DISABLED_RelaxedLatticeHasUniformDensityNextToTheCurvedWall) {
  ParticleSet ps = make_valve_particles(g, dx, layers, 1056.0);
  auto worst_near_arc = [&](const ParticleSet& p) {
    const auto rho = summation_density(p, g.spec().length, support);
    double worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.phase[i] != Phase::fluid) continue;
      const double r = std::hypot(p.x[i] - g.chamber_x(), p.y[i]);
      const bool near_arc = std::abs(p.y[i]) > g.spec().half_width + support &&
                            g.spec().chamber_radius - r < support;
      const bool near_leaflet = std::min(g.leaflet_distance(0, p.x[i], p.y[i]), g.leaflet_distance(1, p.x[i], p.y[i])) < support;
      if (near_arc && !near_leaflet) worst = std::max(worst, std::abs(rho[i] / 1056.0 - 1.0));
    }
    return worst;
  };
  const double before = worst_near_arc(ps);
  relax_fluid_lattice(ps, g, dx, support, 100);
  const double after = worst_near_arc(ps);
  RecordProperty("before", std::to_string(before));
  RecordProperty("after", std::to_string(after));
  EXPECT_LE(after, 0.01) << "before relaxation " << before;
}
