// Particle set-up of the valve: the wall particles sit where the exported boundary
// curves say the walls are, and the fluid next to the curved chamber wall has the
// summation density of the complete lattice.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <limits>
#include <map>

#include "geometry/valve_geometry.hpp"
#include "neighbors/pair_visitor.hpp"
#include "particles/density_equalisation.hpp"
#include "particles/valve_particles.hpp"
#include "sph/kernels.hpp"

using namespace dmhs;

namespace {
const ValveGeometry g{ValveSpec{}};
const double dx = 0.025 / 50;  // level 1: 50 particles across 2Z (leaflet 2 spacings thick)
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
  const ParticleSet ps = make_valve_particles(g, dx, layers, support, 1056.0, &c);
  EXPECT_GT(c.fluid, 1000);
  EXPECT_GT(c.wall, 100);
  EXPECT_GT(c.leaflet, 10);
  const auto curves = g.boundary_curves(dx / 20);  // polyline chords sag < dx/1000 on the arcs
  int checked = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::wall || ps.wall_depth(i) < 0 || ps.wall_depth(i) > 0.75 * dx) continue;
    if (ps.face(i) != 0) continue;  // leaflet copies: see the next test
    // Skip the junction corners, where the nearest curve point is the corner itself.
    if (std::abs(std::abs(ps.x[i] - g.chamber_x()) - g.junction_half_span()) < 2 * dx) continue;
    ++checked;
    EXPECT_NEAR(distance_to_curves(curves, ps.x[i], ps.y[i]), 0.5 * dx, 0.1 * dx) << ps.x[i] << " " << ps.y[i];
  }
  EXPECT_GT(checked, 200);
}

// The first wall layer is the one that stops the fluid. At 100 across the seam where
// a root fillet meets the chamber arc had a hole in it (first-layer neighbours 1.6 dx
// apart, the nearest wall particles 0.79 dx from its centre, 0.44 dx behind the arc),
// and at 0.9 m/s a fluid particle went through it within 200 steps; at 110 and 120
// across the same seam (the fillet's tangent point T2 on the chamber circle) kept a
// hole of 1.67 dx (nearest wall particle 0.83 dx from its centre) after the gap
// filling, and at 0.2 m/s a fluid particle went 0.25 dx into the wall there within
// 200 steps. Walk the chamber circle and both fillet arcs 0.45 dx behind their
// surface, wherever that is wall, and return the largest distance from such a point
// to the nearest wall particle [m] (with where it is).
struct LayerGap {
  double distance = 0;
  Vec2 at;
  int checked = 0;
};
LayerGap first_layer_gap(const ValveGeometry& geo, const ParticleSet& ps, double dxf) {
  std::vector<Vec2> walls;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::wall && ps.face(i) == 0) walls.push_back({ps.x[i], ps.y[i]});
  LayerGap gap;
  auto probe = [&](double x, double y) {
    const auto q = geo.query(x, y);
    if (q.region != Region::wall || q.distance < -0.5 * dxf) return;  // behind the first layer only
    if (geo.leaflet_distance(0, x, y) < 0.5 * dxf || geo.leaflet_distance(1, x, y) < 0.5 * dxf) return;
    double nearest = 1.0;
    for (const Vec2& w : walls) nearest = std::min(nearest, std::hypot(w.x - geo.wrap_x(x), w.y - y));
    ++gap.checked;
    if (nearest > gap.distance) gap.distance = nearest, gap.at = {x, y};
  };
  const double r = geo.spec().chamber_radius + 0.45 * dxf;
  for (int k = 0; k < 20000; ++k) {
    const double phi = 2 * std::numbers::pi * k / 20000;
    probe(geo.chamber_x() + r * std::cos(phi), r * std::sin(phi));
  }
  const double rf = geo.spec().root_fillet_radius + 0.45 * dxf;
  for (int f = 0; f < 2; ++f)
    for (int k = 0; k < 4000; ++k) {
      const double phi = 2 * std::numbers::pi * k / 4000;
      probe(geo.fillet_centre(f).x + rf * std::cos(phi), geo.fillet_centre(f).y + rf * std::sin(phi));
    }
  return gap;
}

TEST(ValveParticles, FirstWallLayerHasNoHolesAlongTheChamberAndTheFillets) {
  for (int across : {50, 100, 110, 120, 125}) {
    const double dxf = 0.025 / across;
    ValveSpec spec;
    spec.length = static_cast<double>(std::lround(spec.length / dxf)) * dxf;  // whole columns, as resolve does
    const ValveGeometry geo{spec};
    const ParticleSet ps = make_valve_particles(geo, dxf, layers, 2.6 * dxf, 1056.0);
    const LayerGap gap = first_layer_gap(geo, ps, dxf);
    EXPECT_GT(gap.checked, 5000) << across << " across";
    EXPECT_LE(gap.distance, 0.75 * dxf) << across << " across: largest gap " << gap.distance / dxf << " dx at ("
                                        << gap.at.x * 1e3 << ", " << gap.at.y * 1e3 << ") mm";
  }
}

TEST(ValveParticles, LeafletFaceCopiesLieTheirDepthBehindTheExportedOutline) {
  const ParticleSet ps = make_valve_particles(g, dx, layers, support, 1056.0);
  const auto curves = g.boundary_curves(dx / 20);
  const double h = 0.5 * g.spec().leaflet_thickness;
  int checked = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.face(i) == 0 || ps.wall_depth(i) < 0 || ps.wall_depth(i) > h) continue;  // face copies, own half
    // Away from the caps, where the nearest outline point is on the rounded end.
    const int k = static_cast<int>(ps.face(i) - 1) / 4;
    const Vec2 r0 = g.leaflet_root(k), r1 = g.leaflet_tip(k);
    const double a = ((ps.x[i] - r0.x) * (r1.x - r0.x) + (ps.y[i] - r0.y) * (r1.y - r0.y)) / 0.016;
    if (a < 2 * h || a > 0.016 - 2 * h) continue;
    ++checked;
    EXPECT_NEAR(distance_to_curves(curves, ps.x[i], ps.y[i]), ps.wall_depth(i), 0.1 * dx);
    // The copy's normal points out of its own face.
    const double side = ps.face(i) - 1 - 4 * k;  // 0 upper, 1 lower
    EXPECT_NEAR(ps.wall_ny(i), side == 0 ? 1.0 : -1.0, 1e-12);
  }
  EXPECT_GT(checked, 100);
}

TEST(ValveParticles, NoFluidParticleInsideAWallOrLeaflet) {
  const ParticleSet ps = make_valve_particles(g, dx, layers, support, 1056.0);
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid) {
      const auto q = g.query(ps.x[i], ps.y[i]);
      EXPECT_EQ(q.region, Region::fluid);
      EXPECT_GE(q.distance, 0.5 * dx * (1 - 1e-9));
    }
}

// Summation density of the fluid next to the chamber wall, relative to the value on
// the complete square lattice (what a fluid particle next to a flat wall has, and
// what the bulk has: Wendland C2 at 2.6 dx sums to 1.0105 rho0 there), so that the
// kernel's own lattice error (1 %) is not counted as a defect of the set-up.
double worst_next_to_arc(const ParticleSet& p, bool corners, std::string* where = nullptr) {
  const auto rho = summation_density(p, g, support);
  const WendlandC2 k(support);
  double lattice = 0;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) {
      const double r = dx * std::hypot(i, j);
      if (r < support) lattice += 1056.0 * dx * dx * k.W(r);
    }
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.phase[i] != Phase::fluid) continue;
    const double r = std::hypot(p.x[i] - g.chamber_x(), p.y[i]);
    const bool near_arc = std::abs(p.y[i]) > g.spec().half_width && g.spec().chamber_radius - r < support;
    const bool near_leaflet =
        std::min(g.leaflet_distance(0, p.x[i], p.y[i]), g.leaflet_distance(1, p.x[i], p.y[i])) < support;
    const bool near_corner =
        std::abs(std::abs(p.x[i] - g.chamber_x()) - g.junction_half_span()) < 2 * support;
    if (near_arc && !near_leaflet && near_corner == corners && std::abs(rho[i] / lattice - 1.0) > worst) {
      worst = std::abs(rho[i] / lattice - 1.0);
      if (where)
        *where = "fluid particle at (" + std::to_string(p.x[i] - g.chamber_x()) + ", " + std::to_string(p.y[i]) +
                 ") m from the chamber centre, rho/lattice - 1 = " + std::to_string(rho[i] / lattice - 1.0);
    }
  }
  return worst;
}

// Along the chamber arc the fluid continues the concentric wall arcs (body-fitted
// layers), so it meets the curved wall as the lattice meets a flat one. Measured
// 2026-12-14 at 50 across: 0.17 % worst deviation from the lattice density,
// without any relaxation.
TEST(ValveParticles, BodyFittedFluidHasLatticeDensityAlongTheCurvedWall) {
  const ParticleSet ps = make_valve_particles(g, dx, layers, support, 1056.0);
  EXPECT_LE(worst_next_to_arc(ps, false), 0.01);
}

// The default set-up relaxation: 500 shifting steps (relax_fluid_lattice), then 200
// density-equalisation steps (equalise_fluid_density); computed once per spacing.
// The set-up's default relaxation: 500 shifting steps, then 200 of density
// equalisation.
ParticleSet relaxed(const ValveGeometry& geo, int across) {
  const double d = 0.025 / across, rc = 2.6 * d;
  ParticleSet ps = make_valve_particles(geo, d, layers, rc, 1056.0);
  relax_fluid_lattice(ps, geo, d, rc, 500);
  equalise_fluid_density(ps, geo, d, rc, 200);
  return ps;
}

const ParticleSet& relaxed_set(int across) {
  static std::map<int, ParticleSet> sets;
  auto it = sets.find(across);
  if (it == sets.end()) it = sets.emplace(across, relaxed(g, across)).first;
  return it->second;
}

// At the four junction corners and in the pockets between the leaflets' outer faces
// and the chamber arc the seams of the set-up (arcs meeting the square lattice) left
// the chamber 1.9 % short of particles on average (19 % holes): 9.1 % at the corners
// unrelaxed, and the relaxation spread the shortage along the arc (4.1 %). The gap
// filling (fill_chamber_gaps) brings the count right; then the default 500 shifting
// steps give, measured 2026-12-14 at 50 across: corners 6.6 / 2.1 / 1.4 / 0.85 % and
// arc 0.17 / 1.6 / 1.1 / 0.88 % after 0 / 50 / 200 / 500 steps (the worst particle sits
// in the pocket under the upper leaflet). Asserted: the 1 %.
TEST(ValveParticles, RelaxedFluidHasLatticeDensityAtTheJunctionCorners) {
  const ParticleSet& ps = relaxed_set(50);
  std::string where;
  EXPECT_LE(worst_next_to_arc(ps, true, &where), 0.01) << where;
  EXPECT_LE(worst_next_to_arc(ps, false, &where), 0.01) << where;
}

// Every fluid particle within one support of any boundary -- flat walls, chamber arc,
// junction corners, root fillets (concave, radius 2 / 3 / 4 dx at 50 / 75 / 100
// across), the leaflets' faces and round tips (convex, radius 1 / 1.5 / 2 dx) --
// against the complete-lattice summation density, after the default set-up
// relaxation. Before the fillet seam point and the body-fitted tip arcs the worst were
// -2.6 % (fillet seam, 50 across), -3.7 % and -1.8 % (front of the tip, 75 and 100
// across); with both, after the shifting alone, +1.14 / +1.03 / +1.11 % at 50 / 75 /
// 100 across (one particle in the fillet pocket, narrower than the kernel support at
// 50 across, 1.1 % over and its neighbours 0.9 % under); the density equalisation
// then gives 0.29 / 0.58 / 0.38 % (measured 2026-12-16). Asserted: the 1 %.
// And the equalisation moves particles without packing them: no two fluid particles
// closer than half a spacing (the lattice has dx), none closer than 0.4 dx to a
// boundary (the update refuses such moves).
TEST(ValveParticles, RelaxedFluidNextToEveryBoundaryHasLatticeDensity) {
  for (const int across : {50, 75}) {  // 100 across: 0.38 % measured, not in the suite (40 s of set-up)
    const double d = 0.025 / across, rc = 2.6 * d;
    const ParticleSet& ps = relaxed_set(across);
    NeighborList nl = valve_neighbor_list(ps, g, rc);
    nl.build(ps);
    double closest = d;
    const auto rho = summation_density(ps, g, rc);
    const double lattice = lattice_summation_density(1056.0, d, rc);
    double worst = 0;
    std::string where;
    int checked = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.phase[i] != Phase::fluid) continue;
      for_each_in_support(ps, nl, i, rc * rc, [&](std::uint32_t j, double, double, double r2) {
        if (ps.phase[j] == Phase::fluid) closest = std::min(closest, std::sqrt(r2));
      });
      EXPECT_GE(g.query(ps.x[i], ps.y[i]).distance, 0.4 * d * (1 - 1e-9));
      if (g.query(ps.x[i], ps.y[i]).distance >= rc) continue;
      ++checked;
      const double dev = rho[i] / lattice - 1.0;
      if (std::abs(dev) > worst)
        worst = std::abs(dev), where = std::to_string(ps.x[i]) + ", " + std::to_string(ps.y[i]);
    }
    EXPECT_GT(checked, 25 * across);  // about two kernel supports of wall per side, 2 sides, 2 leaflets
    EXPECT_LE(worst, 0.01) << across << " across: worst at (" << where << ")";
    EXPECT_GE(closest, 0.5 * d) << across << " across";
  }
}


// The set-up's shifting steps run over the particles in parallel; each particle's
// shift is its own sum, in its row's order, so the relaxed set is the same bit for bit
// on one thread and on two (a shared accumulator, or a shift applied while another
// thread still reads the positions, would differ at round-off or worse).
TEST(ValveParticles, SetUpRelaxationIsTheSameForAnyThreadCount) {
  auto relax_on = [&](int threads) {
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    ParticleSet ps = make_valve_particles(g, dx, layers, support, 1056.0);
    relax_fluid_lattice(ps, g, dx, support, 20);
    equalise_fluid_density(ps, g, dx, support, 10);
    omp_set_num_threads(before);
    return ps;
  };
  const ParticleSet one = relax_on(1), two = relax_on(2);
  const ParticleSet start = make_valve_particles(g, dx, layers, support, 1056.0);
  ASSERT_EQ(one.size(), two.size());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < one.size(); ++i) {
    ASSERT_EQ(one.x[i], two.x[i]) << i;
    ASSERT_EQ(one.y[i], two.y[i]) << i;
    if (one.x[i] != start.x[i] || one.y[i] != start.y[i]) ++moved;
  }
  EXPECT_GT(moved, one.size() / 10);  // the steps did move the fluid
}

// The rest shape of the flexible-valve scenes: leaflets inclined 36 degrees, no
// fillet, the solid continued behind each root into the wedge under its inner face
// (geometry/valve_geometry.hpp). A bare root face had left an acute corner at the
// junction through which the fluid went into the wall within 0.01-0.05 s at 25
// across (measured 2026-12-16). After the default set-up relaxation no fluid
// particle is inside a solid or closer than 0.4 dx to one, and the fluid within a
// support of every boundary -- the wedge's face, the outer root corner on the
// junction, the round tips 4.4 mm apart -- has the complete lattice's summation
// density within the 1 % (measured: see the message).
TEST(ValveParticles, InclinedLeafletsWithBuriedRootsGiveLatticeDensity) {
  ValveSpec s;
  s.opening_angle = 36.0 * std::numbers::pi / 180.0;
  s.root_fillet_radius = 0;
  const ValveGeometry gi(s);
  const double d = 0.025 / 50, rc = 2.6 * d;
  const ParticleSet ps = relaxed(gi, 50);
  const auto rho = summation_density(ps, gi, rc);
  const double lattice = lattice_summation_density(1056.0, d, rc);
  double worst = 0;
  std::string where;
  int near_root = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::fluid) continue;
    const auto q = gi.query(ps.x[i], ps.y[i]);
    EXPECT_EQ(q.region, Region::fluid);
    EXPECT_GE(q.distance, 0.4 * d * (1 - 1e-9));
    if (q.distance >= rc) continue;
    for (int k = 0; k < 2; ++k)
      if (std::hypot(ps.x[i] - gi.leaflet_root(k).x, ps.y[i] - gi.leaflet_root(k).y) < gi.root_extension() + rc)
        ++near_root;
    const double dev = rho[i] / lattice - 1.0;
    if (std::abs(dev) > worst) worst = std::abs(dev), where = std::to_string(ps.x[i]) + ", " + std::to_string(ps.y[i]);
  }
  EXPECT_GT(near_root, 20);  // both wedges and both junction corners are in the count
  EXPECT_LE(worst, 0.01) << "worst at (" << where << "): " << worst;
  std::printf("inclined valve at 50 across: worst summation-density deviation next to a boundary %.4f at (%s)\n", worst,
              where.c_str());
}
