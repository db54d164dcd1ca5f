// Checks of the fluid-leaflet coupling (membrane/leaflet_coupling.hpp) and of the
// pieces that keep fluid and leaflets apart:
//  * momentum: a free leaflet (no clamp) in a closed box of fluid (periodic in x,
//    free surfaces, no walls, no body force) exchanges momentum with the fluid only
//    through the pair forces and their exact opposites, so the total momentum of
//    fluid and beads must stay what it was to round-off;
//  * the copies follow the chain: on a bent chain each copy keeps its offset s from
//    the centre line along the local normal;
//  * the tip cap: a copy beyond the tip bead sits on the extrapolated end segment but
//    moves with the tip bead and pushes it alone (no lever of the end pair's weights);
//  * contact: two leaflets driven at each other stop short of touching and part
//    again without sticking (elastic rebound);
//  * sub-cycling: a chain whose own stability limit is below the fluid step stays
//    bounded only with the sub-steps the resolver derives;
//  * crossings: a particle going through a leaflet is counted, one going round its
//    tip is not; fluid pairs across the centre line are cut from the neighbour list.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>

#include "geometry/valve_geometry.hpp"
#include "integrator/leaflet_crossings.hpp"
#include "integrator/simulation.hpp"
#include "membrane/leaflet_coupling.hpp"
#include "neighbors/leaflet_faces.hpp"
#include "scene/scene_reader.hpp"

using namespace dmhs;
using namespace dmhs::membrane;

namespace {

/// A free (unclamped) straight chain along +x from x0 at height y0: beads at x0 + i l.
MassSpringChain free_chain(double x0, double y0, int beads, double l, double mass_per_length, ChainStiffness k) {
  MassSpringChain c;
  c.k = k;
  for (int i = 0; i < beads; ++i) {
    c.x.push_back(x0 + i * l);
    c.y.push_back(y0);
  }
  const std::size_t n = c.x.size();
  c.vx.assign(n, 0.0);
  c.vy.assign(n, 0.0);
  c.fx.assign(n, 0.0);
  c.fy.assign(n, 0.0);
  c.mass.assign(n, mass_per_length * l);
  c.mass.front() = c.mass.back() = 0.5 * mass_per_length * l;
  c.fixed.assign(n, 0);
  c.bond_rest.assign(n - 1, l);
  c.hinge_rest.assign(n - 2, 0.0);
  return c;
}

/// Fluid on the lattice of spacing dx in [0, Lx) x [-H, H] around a plate of thickness
/// 2 dx from x = a0 to a0 + Lp on y = 0, with one copy per face of every plate site
/// (upper, lower; tip and root within `reach` of the ends) as the valve builder does.
ParticleSet box_with_plate(double dx, double Lx, double H, double a0, double Lp, double rho0, int layers) {
  ParticleSet ps;
  const double h = dx, reach = layers * dx;
  auto add = [&](double x, double y, Phase ph, double face, double nx, double ny, double depth) {
    const std::size_t k = ps.size();
    ps.resize(k + 1);
    ps.x[k] = x;
    ps.y[k] = y;
    ps.m[k] = rho0 * dx * dx;
    ps.rho[k] = rho0;
    ps.set_isotropic_norm(k, 1.0);
    ps.phase[k] = ph;
    if (ph == Phase::wall) ps.set_wall_fields(k, nx, ny, depth, face);
    ps.id[k] = static_cast<std::int32_t>(k);
  };
  const int nx = static_cast<int>(std::lround(Lx / dx)), ny = static_cast<int>(std::lround(2 * H / dx));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = (i + 0.5) * dx, y = -H + (j + 0.5) * dx;
      if (std::abs(y) < h && x > a0 - 0.5 * dx && x < a0 + Lp + 0.5 * dx) continue;  // the plate
      add(x, y, Phase::fluid, 0, 0, 0, 0);
    }
  const int ns = static_cast<int>(std::lround(Lp / dx));
  for (int i = 0; i < ns; ++i)
    for (double s : {-0.5 * dx, 0.5 * dx}) {
      const double a = (i + 0.5) * dx, x = a0 + a;
      add(x, s, Phase::wall, leaflet_face_code(0, LeafletFace::upper), 0, 1, h - s);
      add(x, s, Phase::wall, leaflet_face_code(0, LeafletFace::lower), 0, -1, h + s);
      if (a > Lp - reach) add(x, s, Phase::wall, leaflet_face_code(0, LeafletFace::tip), 0, 0, -1);
      if (a < reach) add(x, s, Phase::wall, leaflet_face_code(0, LeafletFace::root), 0, 0, -1);
    }
  return ps;
}

ResolvedScene box_scene() {
  // The plane channel's numbers at 0.2 m/s (Womersley-free), no forcing. The step is
  // Monaghan's acoustic 0.25 h / (c0 + u_max): the hand-made chain below keeps its two
  // sub-steps (resolve_membrane is not asked) and the 300 steps their time span.
  ResolvedScene rs = resolve(read_scene_file(std::string(DMHS_SCENES) + "/poiseuille.toml",
                                             {"forcing.acceleration=0", "resolution.particles_across=20",
                                              "numerics.max_velocity=0.3", "numerics.cfl_acoustic=0.25"}));
  rs.scene.membrane.model = MembraneModel::mass_spring;  // the fluid term gives the copies their reaction
  return rs;
}

/// The closed box of the momentum test with a free leaflet: its transverse kick, the
/// fluid's seeded random field, and the coupling with or without the impedance step.
struct BoxRun {
  ResolvedScene rs;
  std::unique_ptr<Simulation> sim;
  double scale = 0;  // sum of |m v| over the fluid at the start
};

BoxRun box_run(double leaflet_density_ratio, bool impedance, double leaflet_velocity = 0.05, double U = 0.1) {
  BoxRun out;
  ResolvedScene& rs = out.rs;
  rs = box_scene();
  const double dx = rs.derived.dx, Lx = rs.derived.length, H = rs.scene.channel.half_width;
  rs.scene.valve.leaflet_thickness = 2 * dx;  // the plate below (the crossing monitor's thickness)
  const double a0 = 0.3 * Lx, Lp = 0.4 * Lx, rho0 = rs.scene.fluid.density;
  ParticleSet ps = box_with_plate(dx, Lx, H, a0, Lp, rho0, rs.derived.wall_layers);
  // A seeded random velocity field in the fluid and a transverse kick to the leaflet.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid) {
      ps.vx[i] = ps.ux[i] = U * (std::sin(2 * M_PI * ps.y[i] / H) + 0.3 * n01(rng));
      ps.vy[i] = ps.uy[i] = 0.3 * U * n01(rng);
    }
  const int beads = static_cast<int>(std::lround(Lp / dx)) + 1;
  // A soft leaflet of the plate's size, denser than the fluid displaced (1/4 of it).
  const double m_s = leaflet_density_ratio * rho0 * 2 * dx;  // [kg/m^2]
  MassSpringChain c = free_chain(a0, 0.0, beads, Lp / (beads - 1), m_s, {200.0, 1e-5});
  for (std::size_t i = 0; i < c.size(); ++i)
    c.vy[i] = leaflet_velocity * std::sin(M_PI * static_cast<double>(i) / (beads - 1));
  LeafletCouplingParams p;
  p.period = Lx;
  p.substeps = 2;
  // zeta = 2 rho_f c0 / m_s (scene/resolve.cpp)
  if (impedance) p.impedance_rate = 2.0 * rho0 * rs.derived.sound_speed / m_s;
  const auto frame = straight_leaflet_frame(a0, 0.0, 1.0, 0.0, Lp);
  LeafletCoupling coupling({c}, {frame}, ps, p);
  out.sim = std::make_unique<Simulation>(rs, std::move(ps), std::move(coupling));
  const ParticleSet& q = out.sim->particles();
  for (std::size_t i = 0; i < q.size(); ++i)
    if (q.phase[i] == Phase::fluid) out.scale += q.m[i] * std::hypot(q.vx[i], q.vy[i]);
  return out;
}

}  // namespace

// A soft leaflet of the plate's size, denser than the fluid it displaces (1/4 of it),
// with the explicit half kicks and with the impedance step (whose impedance term's
// impulse goes back to the fluid: momentum exact too).
class MomentumInTheBox : public ::testing::TestWithParam<bool> {};

TEST_P(MomentumInTheBox, TotalMomentumOfFluidAndFreeLeafletIsConservedToRoundOff) {
  BoxRun run = box_run(0.25, GetParam(), 0.05, 0.1);
  Simulation& sim = *run.sim;
  const ResolvedScene& rs = run.rs;
  const double scale = run.scale;
  const auto p0 = sim.momentum();
  double exchanged = 0;  // momentum the fluid gave the leaflet, to show the test has teeth
  const auto q0 = sim.leaflets()->momentum();
  for (int s = 0; s < 300; ++s) {
    sim.step(rs.derived.dt);
    const auto q = sim.leaflets()->momentum();
    exchanged = std::max(exchanged, std::hypot(q[0] - q0[0], q[1] - q0[1]));
  }
  const auto p1 = sim.momentum();
  EXPECT_GT(exchanged, 1e-4 * scale) << "the fluid and the leaflet must actually exchange momentum";
  EXPECT_LT(std::abs(p1[0] - p0[0]), 1e-12 * scale);
  EXPECT_LT(std::abs(p1[1] - p0[1]), 1e-12 * scale);
  // The copies moved with the leaflet.
  EXPECT_EQ(sim.crossings().total(), 0);
}

INSTANTIATE_TEST_SUITE_P(LeafletCoupling, MomentumInTheBox, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& p) { return p.param ? std::string("ImpedanceStep") : std::string("ExplicitKicks"); });

TEST(LeafletCoupling, CopiesKeepTheirOffsetAlongTheNormalOfABentChain) {
  // Copies at s = +-0.5 mm of a chain bent into a quarter circle of radius R: each
  // must sit at distance R -+ s from the circle's centre (the bead-normal
  // interpolation is exact at beads, second order between them).
  const double l = 1e-3, R = 0.02, s = 5e-4;
  const int beads = 17;
  MassSpringChain c = free_chain(0.0, 0.0, beads, l, 1.0, {1.0, 1.0});
  ParticleSet ps;
  for (int i = 0; i < 2 * (beads - 1); ++i) {
    ps.resize(ps.size() + 1);
    const std::size_t k = ps.size() - 1;
    ps.x[k] = (i / 2 + 0.5) * l;
    ps.y[k] = (i % 2 ? -s : s);
    ps.phase[k] = Phase::wall;
    ps.set_wall_fields(k, 0, 0, 0, leaflet_face_code(0, i % 2 ? LeafletFace::lower : LeafletFace::upper));
    ps.id[k] = static_cast<std::int32_t>(k);
  }
  LeafletCouplingParams p;
  p.period = 1.0;
  LeafletCoupling coupling({c}, {straight_leaflet_frame(0, 0, 1, 0, (beads - 1) * l)}, ps, p);
  // Bend: bead i to the arc of length i l on the circle centred at (0, R).
  std::vector<double> st = coupling.state();
  const std::size_t n = c.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double phi = static_cast<double>(i) * l / R;
    st[i] = R * std::sin(phi);
    st[n + i] = R - R * std::cos(phi);
  }
  coupling.set_state(st);
  coupling.place_copies(ps);
  // Copy k sits halfway between beads k/2 and k/2 + 1: on the chord of the circle of
  // radius R -+ s, at (R -+ s) cos(phi/2), phi = l/R, when both bead normals are exact
  // (interior beads: the central difference of a circular arc is its tangent); the
  // end beads' one-sided normals are off by phi/2, an error s phi/2 at most.
  const double phi = l / R;
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const double r = std::hypot(ps.x[k], ps.y[k] - R);
    const double off = ps.face(k) == leaflet_face_code(0, LeafletFace::upper) ? -s : s;
    const std::size_t pair = k / 2;
    const bool interior = pair >= 1 && pair + 2 < static_cast<std::size_t>(beads);
    EXPECT_NEAR(r, (R + off) * std::cos(0.5 * phi), interior ? 1e-12 * R : 0.5 * s * phi) << "copy " << k;
  }
}

TEST(LeafletCoupling, TipCapCopiesMoveWithTheTipBeadAndPushItAloneWithoutALever) {
  // A straight free chain of 5 beads (spacing l) whose end segment rotates: tip bead
  // at (0, v), its neighbour at rest. A copy halfway along the first segment moves
  // with the mean of its two beads; a cap copy 1.5 l beyond the tip bead (the end
  // pair's weights would be w = 2.5 and 1 - w = -1.5) sits on the extrapolated end
  // segment but moves with the tip bead alone, and its force goes to the tip bead
  // alone: with the extrapolated weights the fluid would see the cap at 2.5 v and the
  // tip bead would take 2.5 x the cap's force, -1.5 x on its neighbour (header).
  const double l = 1e-3, v = 0.2, F = 1e-3;
  const int beads = 5;
  MassSpringChain c = free_chain(0.0, 0.0, beads, l, 1.0, {1.0, 1.0});
  ParticleSet ps;
  const double a_copy[2] = {0.5 * l, (beads - 1) * l + 1.5 * l};
  for (double a : a_copy) {
    const std::size_t k = ps.size();
    ps.resize(k + 1);
    ps.x[k] = a;
    ps.phase[k] = Phase::wall;
    ps.m[k] = 1.0;
    ps.set_wall_fields(k, 0, 0, 0, leaflet_face_code(0, a > (beads - 1) * l ? LeafletFace::tip : LeafletFace::upper));
    ps.id[k] = static_cast<std::int32_t>(k);
  }
  LeafletCouplingParams p;
  p.period = 1.0;
  LeafletCoupling coupling({c}, {straight_leaflet_frame(0, 0, 1, 0, (beads - 1) * l)}, ps, p);
  std::vector<double> st = coupling.state();
  const std::size_t n = c.size();  // state: x, y, vx, vy, fluid fx, fluid fy per bead
  st[3 * n + (n - 1)] = v;         // vy of the tip bead
  coupling.set_state(st);
  coupling.place_copies(ps);
  EXPECT_NEAR(ps.x[1], a_copy[1], 1e-15) << "the cap sits on the extrapolated end segment";
  EXPECT_NEAR(ps.vy[0], 0.0, 1e-15) << "interior copy between two beads at rest";
  EXPECT_NEAR(ps.vx[1], 0.0, 1e-15);
  // Tip bead's velocity plus s dN/dt (s = 0 here): v, not the extrapolated 2.5 v.
  EXPECT_NEAR(ps.vy[1], v, 1e-15);
  ps.ay[0] = 0.0;
  ps.ay[1] = F;  // the fluid's force on the cap copy, F = m a with m = 1
  coupling.gather_fluid_forces(ps);
  const std::vector<double> s1 = coupling.state();
  for (std::size_t b = 0; b < n; ++b)
    EXPECT_NEAR(s1[5 * n + b], b + 1 == n ? F : 0.0, 1e-18) << "fluid force on bead " << b;
  EXPECT_NEAR(coupling.fluid_force(0)[1], F, 1e-18);
}

TEST(LeafletCoupling, ContactStopsTwoLeafletsShortOfTouchingAndTheyPartWithoutSticking) {
  // Two free chains 2 r_c apart approach at v each; with k_c = 2 M (2 v)^2 / r_c^2
  // (the resolver's rule for u_max = v) a bead must stop within r_c / 2 of the contact
  // distance, and the rebound must be elastic (no attraction, no damping).
  const double l = 5e-4, rc = 1.5e-3, v = 1.0, mu = 0.2;
  const int beads = 12;
  MassSpringChain a = free_chain(0.0, 0.5 * rc + rc, beads, l, mu, {10.0, 1e-6});
  MassSpringChain b = free_chain(0.0, -0.5 * rc - rc, beads, l, mu, {10.0, 1e-6});
  for (std::size_t i = 0; i < a.size(); ++i) {
    a.vy[i] = -v;
    b.vy[i] = v;
  }
  const double M = mu * l;
  LeafletCouplingParams p;
  p.period = 1.0;
  p.contact_distance = rc;
  p.contact_stiffness = 2.0 * M * (2 * v) * (2 * v) / (rc * rc);
  p.substeps = 1;
  ParticleSet none;
  LeafletCoupling cp({a, b}, {straight_leaflet_frame(0, a.y[0], 1, 0, (beads - 1) * l),
                              straight_leaflet_frame(0, b.y[0], 1, 0, (beads - 1) * l)},
                     none, p);
  const double dt = 1e-6;
  double gap_min = 1e300;
  for (int s = 0; s < 6000; ++s) {
    cp.advance(dt);
    gap_min = std::min(gap_min, cp.minimum_gap());
  }
  EXPECT_GT(gap_min, 0.5 * rc);
  EXPECT_LT(gap_min, rc);  // they did touch
  const auto& A = cp.chains()[0];
  double vy = 0;
  for (double x : A.vy) vy += x;
  vy /= static_cast<double>(A.size());
  // Elastic: no attraction, no damping; a few per cent of the energy stays in the
  // chains' own vibrations (the end beads carry half masses and are hit first).
  EXPECT_NEAR(vy, v, 0.05 * v) << "upper leaflet must leave at about its arrival speed, upwards";
  EXPECT_GT(cp.minimum_gap(), rc) << "the leaflets must have parted";
}

TEST(LeafletCoupling, WallContactPrefilterMissesNoBeadInRange) {
  // The bead-wall contact skips a bead whose last evaluated wall distance, less the way
  // it has moved since, clears its range (leaflet_coupling.cpp, chain_forces). A free
  // chain above the valve's flat lower wall is driven down into contact and bounces:
  // after every step the contacts counted (forces at the final positions) must be the
  // beads whose wall distance, evaluated here, is below their range.
  ValveSpec spec;
  spec.length = 0.086;
  const ValveGeometry walls{spec};
  const double l = 5e-4, mu = 0.2, v = 0.5, Z = spec.half_width;
  const int beads = 12;
  MassSpringChain c = free_chain(0.002, -Z + 0.002, beads, l, mu, {10.0, 1e-6});
  for (std::size_t i = 0; i < c.size(); ++i) c.vy[i] = -v * (1.0 + 0.05 * static_cast<double>(i));  // (each its own onset)
  LeafletCouplingParams p;
  p.period = spec.length;
  p.contact_distance = 1.5e-3;
  p.contact_stiffness = 2.0 * mu * l * (2 * v) * (2 * v) / (1.5e-3 * 1.5e-3);
  p.wall_clearance = 7.5e-4;
  p.walls = &walls;
  ParticleSet none;
  std::vector<double> range(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) range[i] = std::min(p.wall_clearance, 0.9 * walls.wall_distance(c.x[i], c.y[i]));
  LeafletCoupling cp({c}, {straight_leaflet_frame(0.002, c.y[0], 1, 0, (beads - 1) * l)}, none, p);
  int steps_in_contact = 0, onsets = 0;
  long long before = 0;
  for (int s = 0; s < 1500; ++s) {
    cp.advance(1e-5);
    const auto& b = cp.chains()[0];
    long long expected = 0;
    for (std::size_t i = 0; i < b.size(); ++i) expected += walls.wall_distance(b.x[i], b.y[i]) < range[i] ? 1 : 0;
    ASSERT_EQ(cp.contact_events(), expected) << "step " << s;
    if (expected > before) ++onsets;
    before = expected;
    steps_in_contact += expected > 0 ? 1 : 0;
  }
  EXPECT_GT(steps_in_contact, 10) << "the chain must have reached the wall";
  EXPECT_GE(onsets, 5) << "beads must have come into range one after another";
  EXPECT_GT(cp.chains()[0].vy[0], 0.0) << "and bounced off";
}

TEST(LeafletCoupling, SubCyclingKeepsAStiffChainStableWhereOneStepPerFluidStepIsNot) {
  // A chain whose own Verlet limit is a quarter of the step: with the resolver's
  // sub-steps ceil(dt / (limit / 2)) its energy stays within velocity Verlet's
  // bounded oscillation, (omega h)^2 / 8 <= 1/8 for the fastest mode at h = limit / 2;
  // with one step per fluid step it explodes.
  const double l = 5e-4;
  MassSpringChain c = free_chain(0.0, 0.0, 20, l, 0.1, {1e4, 1e-3});
  for (std::size_t i = 0; i < c.size(); ++i) c.y[i] = 1e-5 * std::sin(3.0 * static_cast<double>(i));
  const double limit = stable_time_step(c), dt = 4.0 * limit;
  auto energy_growth = [&](int substeps, double chain_dt_limit = 0.0) {
    LeafletCouplingParams p;
    p.period = 1.0;
    p.substeps = substeps;
    p.chain_dt_limit = chain_dt_limit;
    ParticleSet none;
    LeafletCoupling cp({c}, {straight_leaflet_frame(0, 0, 1, 0, 19 * l)}, none, p);
    auto energy = [&]() {
      MassSpringChain k = cp.chains()[0];
      return internal_forces(k) + kinetic_energy(k);
    };
    const double e0 = energy();
    for (int s = 0; s < 400; ++s) cp.advance(dt);
    return energy() / e0;
  };
  const int resolver_substeps = static_cast<int>(std::ceil(dt / (0.5 * limit) - 1e-9));
  EXPECT_NEAR(energy_growth(resolver_substeps), 1.0, 0.125);
  const double unstable = energy_growth(1);
  EXPECT_FALSE(unstable < 1e3) << "one chain step per fluid step must blow up, energy x" << unstable;
  // A fluid step longer than the one the sub-steps were derived for (the leaflets-apart
  // regime): with the chain's limit given, advance() takes the sub-steps that step needs.
  EXPECT_NEAR(energy_growth(1, 0.5 * limit), 1.0, 0.125);
}

TEST(LeafletCoupling, BeadsWithinAgreesWithTheSmallestBeadDistance) {
  // beads_within(r) (the step regime's test, bounding boxes first) must say exactly
  // whether minimum_gap() < r, for chains far apart, overlapping in x only, and
  // crossing each other.
  const double l = 5e-4;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-2e-4, 2e-4);
  for (double offset : {5e-3, 2e-3, 1e-3, 4e-4, 0.0}) {
    MassSpringChain a = free_chain(0.0, offset, 16, l, 0.2, {10.0, 1e-6});
    MassSpringChain b = free_chain(3e-3, -offset, 16, l, 0.2, {10.0, 1e-6});
    for (std::size_t i = 0; i < a.size(); ++i) {
      a.y[i] += jitter(rng);
      b.y[i] += jitter(rng);
    }
    LeafletCouplingParams p;
    p.period = 1.0;
    ParticleSet none;
    LeafletCoupling cp({a, b}, {straight_leaflet_frame(0, offset, 1, 0, 15 * l), straight_leaflet_frame(3e-3, -offset, 1, 0, 15 * l)},
                       none, p);
    const double g = cp.minimum_gap();
    for (double f : {0.5, 0.99, 1.01, 2.0})
      EXPECT_EQ(cp.beads_within(f * g), f * g > g) << "offset " << offset << ", r = " << f << " x the gap " << g;
    EXPECT_FALSE(cp.beads_within(g));  // strictly closer than r
  }
}

TEST(LeafletCrossings, ThroughTheLeafletCountsRoundTheTipDoesNot) {
  LeafletFrame f;
  f.set_centre_line({0.0, 0.005, 0.01}, {0.0, 0.001, 0.0});  // a bent leaflet, root at the origin
  f.cut_through = true;
  LeafletCrossings watch(1.0, 0.003, 0.0002, 0.0001);
  ParticleSet ps;
  ps.resize(2);
  ps.phase[0] = ps.phase[1] = Phase::fluid;
  ps.id[0] = 0;
  ps.id[1] = 1;
  // Particle 0 goes straight down through the leaflet; particle 1 round the tip.
  const double path0[][2] = {{0.004, 0.0025}, {0.004, 0.0012}, {0.004, 0.0003}, {0.004, -0.0008}};
  const double path1[][2] = {{0.009, 0.0012}, {0.0105, 0.0004}, {0.0105, -0.0004}, {0.009, -0.0012}};
  long long found = 0;
  for (int s = 0; s < 4; ++s) {
    ps.x[0] = path0[s][0];
    ps.y[0] = path0[s][1];
    ps.x[1] = path1[s][0];
    ps.y[1] = path1[s][1];
    found += watch.update(ps, {f}, s);
  }
  EXPECT_EQ(found, 1);
  ASSERT_TRUE(watch.first().has_value());
  EXPECT_EQ(watch.first()->id, 0);
  // A particle grazing the root face at mid-height (a quarter of the tolerance behind
  // it, s changing sign) has not crossed; one pushed a tolerance and more into the
  // plate has.
  LeafletCrossings graze(1.0, 0.003, 0.0002, 0.0001);
  ParticleSet q;
  q.resize(1);
  q.phase[0] = Phase::fluid;
  q.id[0] = 0;
  const double path2[][2] = {{-0.0002, 0.00002}, {0.000025, 0.00001}, {0.000025, -0.00001}, {-0.0002, -0.00002}};
  long long grazed = 0;
  for (int s = 0; s < 4; ++s) {
    q.x[0] = path2[s][0];
    q.y[0] = path2[s][1];
    grazed += graze.update(q, {f}, s);
  }
  EXPECT_EQ(grazed, 0);
  q.x[0] = 0.002;
  q.y[0] = 0.0004 + 0.00002;  // 0.02 mm off the centre line, 0.18 mm behind the face
  EXPECT_EQ(graze.update(q, {f}, 5), 1);
  // A particle that leaves the reach above the leaflet, goes round far beyond the tip
  // and comes back below it has not crossed: out of reach it forgets its side.
  LeafletCrossings far(1.0, 0.003, 0.0002, 0.0001);
  const double path3[][2] = {{0.004, 0.0025}, {0.004, 0.006}, {0.02, 0.0}, {0.004, -0.006}, {0.004, -0.0015}};
  long long went_through = 0;
  for (int s = 0; s < 5; ++s) {
    q.x[0] = path3[s][0];
    q.y[0] = path3[s][1];
    went_through += far.update(q, {f}, s);
  }
  EXPECT_EQ(went_through, 0);
  // The neighbour search's cut: a pair across the line crosses it, a pair beside it does not.
  EXPECT_TRUE(crosses_centre_line(f, 0.004, 0.002, 0.004, -0.001, 1.0));
  EXPECT_FALSE(crosses_centre_line(f, 0.004, 0.002, 0.006, 0.0025, 1.0));
  EXPECT_FALSE(crosses_centre_line(f, 0.0105, 0.0005, 0.0105, -0.0005, 1.0));  // beyond the tip
}

namespace {
// A curved centre line bent both ways: 15 mm along a chord of slope -0.6 / 0.8, with
// one period of a 1.5 mm sine across it (an S-bend), in 40 segments.
LeafletFrame s_bent_frame() {
  LeafletFrame f;
  std::vector<double> x, y;
  for (int k = 0; k <= 40; ++k) {
    const double a = 0.015 * k / 40.0;
    x.push_back(0.02 + 0.8 * a);
    y.push_back(0.012 - 0.6 * a + 0.0015 * std::sin(2.0 * std::numbers::pi * a / 0.015));
  }
  f.set_centre_line(x, y);
  return f;
}
}  // namespace

// The crossing monitor rejects a particle without scanning the line when its distance
// from the chord, less the band, exceeds the reach (LeafletFrame::band): that must be
// a lower bound of the distance to the line itself, for any point, on a line bent
// both ways.
TEST(LeafletFrame, ChordBandBoundsTheDistanceToTheCentreLineFromBelow) {
  const LeafletFrame f = s_bent_frame();
  // band = the largest vertex distance from the chord: 1.5 mm of sine times cos of the
  // chord's slope, within the sampling of the sine.
  EXPECT_NEAR(f.band, 0.0015 * 0.8, 0.0015 * 0.01);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0.0, 0.05), uy(-0.01, 0.03);
  int near_band = 0;
  for (int t = 0; t < 20000; ++t) {
    const double px = ux(rng), py = uy(rng);
    const double line = std::sqrt(nearest_on_centre_line(f, px, py).distance2);
    const double bound = f.distance_to_chord(px, py) - f.band;
    ASSERT_LE(bound, line * (1 + 1e-12) + 1e-15) << "at (" << px << ", " << py << ")";
    near_band += bound > 0.9 * line && line > 0.001;
  }
  EXPECT_GT(near_band, 0) << "the bound is never close: the test does not probe it";
}

// The neighbour build's cut test skips the scan of a curved line's segments for a pair
// whose midpoint is farther than band + half its length from the chord: the answer must
// be the scan's for every pair, on a line bent both ways, with many pairs close to that
// bound and many crossing.
TEST(LeafletFrame, CutTestPrefilterKeepsEveryCrossing) {
  const LeafletFrame f = s_bent_frame();
  // The scan alone: does segment a-b meet any segment of the line (both parameters in [0, 1])?
  auto scan = [&](double xa, double ya, double xb, double yb) {
    for (std::size_t k = 0; k + 1 < f.px.size(); ++k) {
      const double ex = f.px[k + 1] - f.px[k], ey = f.py[k + 1] - f.py[k], dx = xb - xa, dy = yb - ya;
      const double den = dx * ey - dy * ex;
      if (den == 0) continue;
      const double qx = f.px[k] - xa, qy = f.py[k] - ya;
      const double u = (qx * ey - qy * ex) / den, v = (qx * dy - qy * dx) / den;
      if (u >= 0 && u <= 1 && v >= 0 && v <= 1) return true;
    }
    return false;
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.015, 0.037), uy(0.0, 0.018), angle(0.0, 2.0 * std::numbers::pi),
      length(0.0, 0.0008);
  int crossing = 0, near_bound = 0;
  for (int t = 0; t < 40000; ++t) {
    const double xa = ux(rng), ya = uy(rng), phi = angle(rng), l = length(rng);
    const double xb = xa + l * std::cos(phi), yb = ya + l * std::sin(phi);
    const bool expected = scan(xa, ya, xb, yb);
    ASSERT_EQ(crosses_centre_line(f, xa, ya, xb, yb, 1.0), expected) << "pair (" << xa << ", " << ya << ") - (" << xb
                                                                      << ", " << yb << ")";
    crossing += expected;
    const double m = f.distance_to_chord(0.5 * (xa + xb), 0.5 * (ya + yb)) - f.band - 0.5 * l;
    near_bound += std::abs(m) < 0.0002;
  }
  EXPECT_GT(crossing, 200);
  EXPECT_GT(near_bound, 500);
}

// nearest_on_centre_line forms the segments' distances in one vectorised pass and picks
// the first smallest in a second: it must return exactly what the plain scan of every
// segment in order returns (the first segment of the smallest distance), bit for bit --
// for random points around a line bent both ways, for points on the line, and for points
// straight out from its inner vertices (where two segments tie).
TEST(LeafletFrame, NearestPointIsTheOrderedScansBitForBit) {
  // The usual line (40 segments) and a long wavy one of 150 (more than one block of the
  // distance pass).
  LeafletFrame wavy;
  {
    std::vector<double> x, y;
    for (int k = 0; k <= 150; ++k) {
      x.push_back(0.02 + 0.012 * k / 150.0);
      y.push_back(0.006 + 0.002 * std::sin(6.0 * std::numbers::pi * k / 150.0));
    }
    wavy.set_centre_line(x, y);
  }
  for (const LeafletFrame& f : {s_bent_frame(), wavy}) {
    auto scan = [&](double x, double y) {
      CentreLinePoint best;
      for (std::size_t k = 0; k + 1 < f.px.size(); ++k) {
        const double sx = f.px[k + 1] - f.px[k], sy = f.py[k + 1] - f.py[k];
        const double qx = x - f.px[k], qy = y - f.py[k];
        const double t = (qx * sx + qy * sy) / (sx * sx + sy * sy);
        const double tc = std::clamp(t, 0.0, 1.0);
        const double rx = qx - tc * sx, ry = qy - tc * sy, d2 = rx * rx + ry * ry;
        if (d2 < best.distance2) best = {k, t, d2, sx * qy - sy * qx};
      }
      return best;
    };
    std::vector<std::pair<double, double>> points;
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> ux(0.015, 0.037), uy(0.0, 0.018), unit(0.0, 1.0), off(-0.002, 0.002);
    for (int t = 0; t < 20000; ++t) points.emplace_back(ux(rng), uy(rng));
    for (std::size_t k = 0; k + 1 < f.px.size(); ++k) {
      const double u = unit(rng);
      points.emplace_back(f.px[k] + u * (f.px[k + 1] - f.px[k]), f.py[k] + u * (f.py[k + 1] - f.py[k]));  // on the line
      points.emplace_back(f.px[k], f.py[k]);                                                               // a vertex
      const double d = off(rng);
      points.emplace_back(f.px[k] + d * 0.6, f.py[k] + d * 0.8);  // out from a vertex
    }
    int ties = 0;
    for (const auto& [x, y] : points) {
      const CentreLinePoint a = nearest_on_centre_line(f, x, y), b = scan(x, y);
      ASSERT_EQ(a.segment, b.segment) << "at (" << x << ", " << y << ")";
      ASSERT_EQ(a.t, b.t);
      ASSERT_EQ(a.distance2, b.distance2);  // (the side follows from the segment and the point)
      // (a tie: the next segment's distance equals the best one's)
      if (b.segment + 2 < f.px.size()) {
        const std::size_t k = b.segment + 1;
        const double sx = f.px[k + 1] - f.px[k], sy = f.py[k + 1] - f.py[k], qx = x - f.px[k], qy = y - f.py[k];
        const double tc = std::clamp((qx * sx + qy * sy) / (sx * sx + sy * sy), 0.0, 1.0);
        ties += (qx - tc * sx) * (qx - tc * sx) + (qy - tc * sy) * (qy - tc * sy) == b.distance2;
      }
    }
    EXPECT_GT(ties, 10);  // the vertex points do probe the tie rule
  }
}

// The neighbour build skips the cut test for a particle that may_reach_centre_line
// says is out of reach: every pair shorter than the reach that crosses the line must
// start at a point it keeps -- on the bent line and on a straight one, across the
// periodic end too (the line near x = 0 of a 0.04 m period, points near x = 0.04), with
// many points just beyond band + reach (where the test must say false for the skip to
// pay).
TEST(LeafletFrame, ReachTestKeepsEveryPointWithACrossingPair) {
  const LeafletFrame bent = s_bent_frame();
  const LeafletFrame straight = straight_leaflet_frame(0.001, -0.002, 0.6, 0.8, 0.01, true);
  const double period = 0.04, reach = 0.0008;
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> ux(0.0, period), uy(-0.01, 0.03), angle(0.0, 2.0 * std::numbers::pi),
      length(0.0, reach);
  for (const LeafletFrame* f : {&bent, &straight}) {
    int crossing = 0, out_of_reach = 0;
    for (int t = 0; t < 400000; ++t) {
      const double xa = ux(rng), ya = uy(rng), phi = angle(rng), l = length(rng);
      const bool kept = may_reach_centre_line(*f, xa, ya, reach, period);
      out_of_reach += !kept;
      if (!crosses_centre_line(*f, xa, ya, xa + l * std::cos(phi), ya + l * std::sin(phi), period)) continue;
      ++crossing;
      ASSERT_TRUE(kept) << "a pair from (" << xa << ", " << ya << ") crosses the line";
    }
    EXPECT_GT(crossing, 300);
    EXPECT_GT(out_of_reach, 200000);  // most of the box is beyond reach: the test skips
  }
}

// The crossing monitor looks only at the particles the neighbour list's cells show
// may be within reach of a leaflet (LeafletCrossings::update with cells): it must
// classify exactly as the scan of the whole set does, step by step, while the fluid
// drifts as the integrator moves it -- a bulk flow that carries every particle many
// cells from where the last build binned it, a common up-and-down motion that takes
// particles through both leaflets (a frame only: nothing stops them), and a little
// noise -- for a bent leaflet across the periodic end and a straight inclined one.
TEST(LeafletCrossings, TheListsCellsFindExactlyWhatTheWholeSetFinds) {
  const double L = 0.02, ylo = -0.006, yhi = 0.006, reach = 0.0008, skin = 0.0002;
  LeafletFrame bent;
  bent.set_centre_line({L - 0.003, L - 0.001, L + 0.001, L + 0.004}, {-0.001, -0.0002, 0.0005, 0.001});
  bent.cut_through = true;
  const std::vector<LeafletFrame> frames{bent, straight_leaflet_frame(0.008, -0.0015, 0.8, 0.6, 0.004)};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(0.0, L), uy(ylo + 0.001, yhi - 0.001), unit(-1.0, 1.0);
  ParticleSet ps;
  ps.resize(4000);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.x[i] = ux(rng);
    ps.y[i] = uy(rng);
    ps.phase[i] = Phase::fluid;  // (walls at rest would end the list once the bulk moved half a skin)
    ps.id[i] = static_cast<int>(i);
  }
  NeighborList nl(L, ylo, yhi, reach, skin);
  ps.permute(nl.cell_order(ps));
  nl.build(ps);
  LeafletCrossings by_cells(L, reach, 0.0001, 0.00005), whole(L, reach, 0.0001, 0.00005);
  const std::size_t n = ps.size();
  long long found = 0;
  double farthest = 0, carried = 0;  // the largest bulk displacement without a build [m]
  for (int step = 0; step < 240; ++step) {
    std::vector<double> tx(n), ty(n);
    double x_lo = 1e9, x_hi = -1e9, y_lo = 1e9, y_hi = -1e9;
    const double up = 2e-4 * std::sin(2.0 * std::numbers::pi * step / 40.0);
    for (std::size_t i = 0; i < n; ++i) {
      if (ps.phase[i] != Phase::fluid) continue;
      tx[i] = 3e-4 + 2e-7 * unit(rng);
      ty[i] = up + 2e-7 * unit(rng);
      x_lo = std::min(x_lo, tx[i]);
      x_hi = std::max(x_hi, tx[i]);
      y_lo = std::min(y_lo, ty[i]);
      y_hi = std::max(y_hi, ty[i]);
    }
    const double cx = 0.5 * (x_lo + x_hi), cy = 0.5 * (y_lo + y_hi);
    double r = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (ps.phase[i] == Phase::fluid) {
        r = std::max(r, std::hypot(tx[i] - cx, ty[i] - cy));
        double x = ps.x[i] + tx[i];
        if (x >= L) x -= L;
        ps.x[i] = x;
        ps.y[i] += ty[i];
      }
    nl.add_fluid_drift(1.0, cx, cy, r);
    carried += cx;
    farthest = std::max(farthest, carried);
    if (nl.needs_rebuild(ps)) {
      ps.permute(nl.cell_order(ps));
      nl.build(ps);
      carried = 0;
    }
    const long long a = by_cells.update(ps, frames, step, &nl), b = whole.update(ps, frames, step);
    ASSERT_EQ(a, b) << "step " << step;
    found += a;
  }
  EXPECT_GT(found, 100) << "particles must go through the leaflets for the test to have teeth";
  EXPECT_GT(farthest, 4 * nl.grid().length / nl.grid().ncx) << "the bulk flow must carry particles cells away from their build's cells";
  ASSERT_TRUE(by_cells.first().has_value());
  EXPECT_EQ(by_cells.first()->id, whole.first()->id);
  EXPECT_EQ(by_cells.total(), whole.total());
}
