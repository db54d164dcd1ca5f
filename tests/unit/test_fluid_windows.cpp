// The fluid windows of the neighbour list (neighbors/neighbor_list.hpp, FLUID WINDOWS)
// and the window sweeps of the plain pair terms (neighbors/window_sweep.hpp): on an
// irregular channel set the windows must hold exactly the pairs the rows list, and the
// continuity and momentum sums through them must equal the rows' sums up to the
// order of the additions (a few units of round-off relative to the largest sum).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <set>
#include <utility>

#include "integrator/simulation.hpp"
#include "neighbors/window_sweep.hpp"
#include "neighbors/window_weights.hpp"
#include "physics/physics_term.hpp"
#include "scene/scene_reader.hpp"

using namespace dmhs;

namespace {

// The plain physics of issue 8's benchmark (Lucy kernel, no normalisation, no density
// diffusion), with or without the transport velocity (continuity then sees the drift
// velocity v + dt/2 b).
ResolvedScene plain_scene(double length, bool transport) {
  return resolve(read_scene_file(std::string(DMHS_SCENES) + "/poiseuille.toml",
                                 {"numerics.kernel=\"lucy\"", "numerics.gradient_normalization=false",
                                  "numerics.density_diffusion=0.0",
                                  std::string("numerics.transport_velocity=") + (transport ? "1.0" : "0.0"),
                                  "geometry.length=" + std::to_string(length)}));
}

// The numerics dmhs derives (Wendland C2, tensor-normalised operators, density
// diffusion in the sweep), with the transport velocity on as at cell Reynolds numbers
// above 1.
ResolvedScene derived_scene(double length) {
  return resolve(read_scene_file(std::string(DMHS_SCENES) + "/poiseuille.toml",
                                 {"numerics.transport_velocity=1.0", "geometry.length=" + std::to_string(length)}));
}

NeighborList list_for(const ResolvedScene& rs, const ParticleSet& ps) {
  double ymax = 0;
  for (double y : ps.y) ymax = std::max(ymax, std::abs(y));
  ymax += rs.derived.dx + rs.derived.support;
  return NeighborList(rs.derived.length, -ymax, ymax, rs.derived.support, rs.derived.skin);
}

// The channel's particles moved off their lattice by up to 0.3 dx, with random
// velocities, drifts, densities and pressures (seeded).
ParticleSet disordered(const ResolvedScene& rs) {
  const Simulation sim(rs, [](double) { return 0.0; });
  ParticleSet ps = sim.particles();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double dx = rs.derived.dx, L = rs.derived.length, Z = rs.scene.channel.half_width;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::fluid) continue;
    ps.x[i] = std::fmod(ps.x[i] + 0.3 * dx * u(rng) + L, L);
    ps.y[i] = std::clamp(ps.y[i] + 0.3 * dx * u(rng), -Z + 0.2 * dx, Z - 0.2 * dx);
    ps.vx[i] = 1e-5 * u(rng);
    ps.vy[i] = 1e-5 * u(rng);
    ps.ux[i] = 1e-5 * u(rng);
    ps.uy[i] = 1e-5 * u(rng);
    ps.bx[i] = 1e-3 * u(rng);
    ps.by[i] = 1e-3 * u(rng);
    ps.rho[i] = rs.scene.fluid.density * (1.0 + 0.01 * u(rng));
    ps.p[i] = 10.0 * u(rng);
  }
  return ps;
}

double largest(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// The term's sums on the same set through each list. drho_floor: an absolute
// tolerance of drho beside the relative one (the split diffusion, below).
void expect_same_sums(const ResolvedScene& rs, const std::string& term, const ParticleSet& ps, const NeighborList& a,
                      const NeighborList& b, double drho_floor = 0.0) {
  ParticleSet pa = ps, pb = ps;
  for (ParticleSet* q : {&pa, &pb})
    for (std::size_t i = 0; i < q->size(); ++i) q->drho[i] = q->ax[i] = q->ay[i] = 0.0;
  builtin_terms().create(term, rs)->apply(pa, StepContext{0, rs.derived.dt, 0, 0, a});
  builtin_terms().create(term, rs)->apply(pb, StepContext{0, rs.derived.dt, 0, 0, b});
  using Field = std::vector<double> ParticleSet::*;
  const std::pair<const char*, Field> fields[] = {{"drho", &ParticleSet::drho},       {"ax", &ParticleSet::ax},
                                                  {"ay", &ParticleSet::ay},           {"bx", &ParticleSet::bx},
                                                  {"by", &ParticleSet::by},           {"norm_xx", &ParticleSet::norm_xx},
                                                  {"norm_xy", &ParticleSet::norm_xy}, {"norm_yy", &ParticleSet::norm_yy}};
  for (const auto& [name, field] : fields) {
    const std::vector<double>& fa = pa.*field;
    const std::vector<double>& fb = pb.*field;
    const double scale = largest(fb);
    double worst = 0;
    for (std::size_t i = 0; i < fa.size(); ++i)
      if (ps.phase[i] == Phase::fluid) worst = std::max(worst, std::abs(fa[i] - fb[i]));
    // Sums of ~20 terms in another order: a few ulps of the largest sum (the tensor A
    // is solved from such sums).
    EXPECT_LE(worst, 1e-13 * scale + (field == &ParticleSet::drho ? drho_floor : 0.0)) << term << ": " << name;
  }
}

}  // namespace

TEST(FluidWindows, HoldTheRowsPairsAndGiveTheirSums) {
  int parities = 0;  // odd and even numbers of cell columns (the last strip is two columns wide when odd)
  for (double length : {5.0e-4, 5.5e-4}) {
    const ResolvedScene rs = plain_scene(length, false), derived = derived_scene(length);
    ASSERT_EQ(derived.derived.diffusion_stages, 1);
    ASSERT_GT(derived.derived.density_diffusion, 0.0);
    ParticleSet ps = disordered(rs);
    NeighborList windows = list_for(rs, ps), rows = list_for(rs, ps);
    windows.set_fluid_windows(true, true);
    ps.permute(windows.cell_order(ps));  // by column, and by y within each
    windows.build(ps);
    rows.build(ps);
    ASSERT_TRUE(windows.has_windows());
    ASSERT_FALSE(windows.fluid_pairs_in_rows());
    ASSERT_FALSE(rows.has_windows());
    ASSERT_GE(rows.strips(), 4);
    parities |= 1 << (windows.grid().ncx % 2);
    // The same pairs: (i, j) with i the handler, inside the search radius r_s = r_c +
    // skin (what the rows list and the windows must hold for the list to stay valid
    // until the skin runs out), and so inside the support too.
    const double rs2 = std::pow(rs.derived.support + rs.derived.skin, 2);
    std::set<std::pair<std::uint32_t, std::uint32_t>> in_windows, in_rows;
    std::size_t wall_entries = 0;
    for (std::uint32_t i = 0; i < ps.size(); ++i) {
      if (ps.phase[i] != Phase::fluid) continue;
      for_each_handled_fluid(ps, windows, i, rs2, [&](std::uint32_t j, double, double, double) { in_windows.insert({i, j}); });
      for_each_handled_fluid(ps, rows, i, rs2, [&](std::uint32_t j, double, double, double) { in_rows.insert({i, j}); });
      // The windows-only rows keep the walls, entry for entry.
      EXPECT_EQ(windows.ahead_end(i), windows.begin(i));
      ASSERT_EQ(windows.wall_end(i) - windows.ahead_end(i), rows.wall_end(i) - rows.ahead_end(i));
      for (std::uint32_t k = 0; k < windows.wall_end(i) - windows.ahead_end(i); ++k)
        EXPECT_EQ(windows.neighbor(i, windows.ahead_end(i) + k), rows.neighbor(i, rows.ahead_end(i) + k));
      wall_entries += windows.wall_end(i) - windows.ahead_end(i);
    }
    EXPECT_GT(in_rows.size(), 12 * ps.count(Phase::fluid));  // ~14 handled pairs per particle within r_s
    EXPECT_EQ(in_windows, in_rows);
    EXPECT_GT(wall_entries, 0u);
    expect_same_sums(rs, "continuity", ps, windows, rows);
    expect_same_sums(rs, "sph_fluid", ps, windows, rows);
    // The derived numerics' terms on the same set and lists (normalisation tensors
    // from a first continuity sweep, so that the momentum pairs are weighted by them).
    ParticleSet normalised = ps;
    builtin_terms().create("continuity", derived)->apply(normalised, StepContext{0, derived.derived.dt, 0, 0, rows});
    for (std::size_t i = 0; i < ps.size(); ++i) ps.norm_xx[i] = normalised.norm_xx[i], ps.norm_xy[i] = normalised.norm_xy[i],
                                                ps.norm_yy[i] = normalised.norm_yy[i];
    expect_same_sums(derived, "continuity", ps, windows, rows);
    expect_same_sums(derived, "sph_fluid_transport", ps, windows, rows);
  }
  EXPECT_EQ(parities, 3) << "both parities of the column count";
}

TEST(FluidWindows, CarryTheDiffusionStages) {
  // The density diffusion in Runge-Kutta-Legendre stages (the Womersley scene's numerics,
  // 2 stages): the sweep's pair weights kept per window octet (neighbors/window_weights.hpp)
  // for the stages' sweeps through the windows, per row entry for the rows'. The stages return drho = (Y_s - rho) / tau,
  // Y_s rounded to the ulps of rho in each stage: beside the sums' relative round-off,
  // an absolute floor of 4 stages' worth of rho's half-ulp over the step.
  const ResolvedScene rs = resolve(read_scene_file(std::string(DMHS_SCENES) + "/womersley.toml"));
  ASSERT_GT(rs.derived.diffusion_stages, 1);
  ASSERT_GT(rs.derived.density_diffusion, 0.0);
  ParticleSet ps = disordered(rs);
  NeighborList windows = list_for(rs, ps), rows = list_for(rs, ps);
  windows.set_fluid_windows(true, true);
  ps.permute(windows.cell_order(ps));
  windows.build(ps);
  rows.build(ps);
  ASSERT_TRUE(windows.has_windows());
  ASSERT_FALSE(rows.has_windows());
  double rho_max = 0;
  for (double r : ps.rho) rho_max = std::max(rho_max, r);
  const double floor = 4.0 * rs.derived.diffusion_stages * 0.5 * std::numeric_limits<double>::epsilon() * rho_max / rs.derived.dt;
  expect_same_sums(rs, "continuity", ps, windows, rows, floor);
  // The same with the normalisation tensors of a first sweep (the stages' weights carry them).
  ParticleSet normalised = ps;
  builtin_terms().create("continuity", rs)->apply(normalised, StepContext{0, rs.derived.dt, 0, 0, rows});
  ps.norm_xx = normalised.norm_xx;
  ps.norm_xy = normalised.norm_xy;
  ps.norm_yy = normalised.norm_yy;
  expect_same_sums(rs, "continuity", ps, windows, rows, floor);
}

namespace {
// The coarse flexible valve of the ctests (25 across): its leaflets cut fluid pairs.
ResolvedScene coarse_valve(bool windows) {
  return resolve(read_scene_file(std::string(DMHS_TEST_SCENES) + "/valve_mass_spring.toml",
                                 {"resolution.particles_across=25", "valve.leaflet_thickness=0.002", std::string("numerics.fluid_windows=") + (windows ? "true" : "false")}));
}
// Unordered fluid pairs {id, id} within r2 through a list's handled pairs.
std::set<std::pair<long long, long long>> pairs_by_id(const ParticleSet& ps, const NeighborList& nl, double r2) {
  std::set<std::pair<long long, long long>> out;
  for (std::uint32_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::fluid) continue;
    for_each_handled_fluid(ps, nl, i, r2, [&](std::uint32_t j, double, double, double) {
      const long long a = ps.id[i], b = ps.id[j];
      EXPECT_TRUE(out.insert({std::min(a, b), std::max(a, b)}).second) << "a pair twice";
    });
  }
  return out;
}
// The largest differences between two runs' particles, matched by identity (the two
// sets are sorted differently: the windows' also by y within a column): positions,
// velocities, fluid densities; and the largest speed of the second run.
struct RunDifference {
  double x = 0, u = 0, rho = 0, u_max = 0;
};
RunDifference run_difference(const ParticleSet& pa, const ParticleSet& pb) {
  RunDifference d;
  EXPECT_EQ(pa.size(), pb.size());
  if (pa.size() != pb.size()) return {1e300, 1e300, 1e300, 0};
  std::vector<std::uint32_t> ia(pa.size()), ib(pb.size());
  for (std::uint32_t i = 0; i < pa.size(); ++i) {
    ia[static_cast<std::size_t>(pa.id[i])] = i;
    ib[static_cast<std::size_t>(pb.id[i])] = i;
  }
  for (std::size_t k = 0; k < ia.size(); ++k) {
    const std::uint32_t i = ia[k], j = ib[k];
    d.x = std::max({d.x, std::abs(pa.x[i] - pb.x[j]), std::abs(pa.y[i] - pb.y[j])});
    d.u = std::max({d.u, std::abs(pa.vx[i] - pb.vx[j]), std::abs(pa.vy[i] - pb.vy[j])});
    if (pa.phase[i] == Phase::fluid) d.rho = std::max(d.rho, std::abs(pa.rho[i] - pb.rho[j]));
    d.u_max = std::max(d.u_max, std::hypot(pb.vx[j], pb.vy[j]));
  }
  return d;
}
}  // namespace

TEST(FluidWindows, NextToACuttingLeafletTheRowsHoldThePairs) {
  // The flexible valve: the particles with a pair across a leaflet's centre line keep
  // their pairs in the rows (NeighborList CUT PAIRS), the others sweep their windows.
  // Together they must hold exactly the pairs of a list without windows, cut pairs left
  // out, and give its sums.
  const ResolvedScene rs = coarse_valve(true);
  const Simulation sim(rs, [](double) { return 0.0; });
  const NeighborList& windows = sim.neighbors();
  ASSERT_TRUE(windows.has_windows());
  ASSERT_FALSE(windows.fluid_pairs_in_rows());
  const ParticleSet& ps = sim.particles();
  double ymax = rs.scene.channel.half_width;
  for (double y : ps.y) ymax = std::max(ymax, std::abs(y));
  ymax += rs.derived.dx + rs.derived.support;
  NeighborList rows(rs.derived.length, -ymax, ymax, rs.derived.support, rs.derived.skin, windows.leaflets());
  std::vector<LeafletFrame> not_cutting = windows.leaflets();
  for (LeafletFrame& f : not_cutting) f.cut_through = false;
  NeighborList uncut(rs.derived.length, -ymax, ymax, rs.derived.support, rs.derived.skin, not_cutting);
  rows.build(ps);
  uncut.build(ps);
  ASSERT_FALSE(rows.has_windows());
  const double rs2 = std::pow(rs.derived.support + rs.derived.skin, 2);
  const auto in_windows = pairs_by_id(ps, windows, rs2), in_rows = pairs_by_id(ps, rows, rs2), all = pairs_by_id(ps, uncut, rs2);
  EXPECT_LT(in_rows.size(), all.size()) << "the leaflets cut pairs";
  EXPECT_EQ(in_windows, in_rows);
  // Only a thin band next to the leaflets is in the rows, with empty windows.
  std::size_t in_band = 0;
  for (std::uint32_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::fluid || windows.window_row_end(i) == windows.begin(i)) continue;
    ++in_band;
    EXPECT_EQ(windows.window_same_end(i), i + 1);
    EXPECT_EQ(windows.window_next_begin(i), windows.window_next_end(i));
  }
  EXPECT_GT(in_band, 0u);
  EXPECT_LT(in_band, ps.count(Phase::fluid) / 5);
  // The sums (the split diffusion's floor as above).
  ASSERT_GT(rs.derived.diffusion_stages, 1);
  double rho_max = 0;
  for (double r : ps.rho) rho_max = std::max(rho_max, r);
  const double floor = 4.0 * rs.derived.diffusion_stages * 0.5 * std::numeric_limits<double>::epsilon() * rho_max / rs.derived.dt;
  expect_same_sums(rs, "continuity", ps, windows, rows, floor);
  expect_same_sums(rs, "sph_fluid", ps, windows, rows);
}

TEST(FluidWindows, WindowsBesideRows) {
  // A list with both (a term that reads the rows beside those that sweep the windows):
  // the plain terms with the transport velocity (continuity's w = v + dt/2 b, the fused
  // momentum term) give the same sums through the windows.
  const ResolvedScene rs = plain_scene(5.0e-4, true);
  ParticleSet ps = disordered(rs);
  NeighborList both = list_for(rs, ps), rows = list_for(rs, ps);
  both.set_fluid_windows(true, false);
  ps.permute(both.cell_order(ps));
  both.build(ps);
  rows.build(ps);
  ASSERT_TRUE(both.has_windows());
  ASSERT_TRUE(both.fluid_pairs_in_rows());
  expect_same_sums(rs, "continuity", ps, both, rows);
  expect_same_sums(rs, "sph_fluid_transport", ps, both, rows);
}

TEST(FluidWindows, TheSimulationMakesThemForTheTermsThatSweepThem) {
  auto lists = [](const ResolvedScene& rs) {
    const Simulation sim(rs, [](double) { return 0.0; });
    return std::pair(sim.neighbors().has_windows(), sim.neighbors().fluid_pairs_in_rows());
  };
  auto load = [](const std::string& file, const std::vector<std::string>& sets = {}) {
    return resolve(read_scene_file(std::string(DMHS_SCENES) + "/" + file, sets));
  };
  // Continuity and momentum through the windows, the rows without fluid pairs: the
  // plain physics, with the transport velocity too, and the derived numerics.
  EXPECT_EQ(lists(plain_scene(5.0e-4, false)), std::pair(true, false));
  EXPECT_EQ(lists(plain_scene(5.0e-4, true)), std::pair(true, false));
  EXPECT_EQ(lists(derived_scene(5.0e-4)), std::pair(true, false));
  // The diffusion in Runge-Kutta-Legendre stages (Womersley flow) too.
  const ResolvedScene womersley = load("womersley.toml");
  ASSERT_GT(womersley.derived.diffusion_stages, 1);
  EXPECT_EQ(lists(womersley), std::pair(true, false));
  // Summation density reads whole rows: both.
  EXPECT_EQ(lists(load("poiseuille.toml", {"numerics.density=\"summation\""})), std::pair(true, true));
  // Switched off: rows only.
  EXPECT_EQ(lists(load("poiseuille.toml", {"numerics.fluid_windows=false"})), std::pair(false, true));
  // Leaflets cut fluid pairs across their centre lines, flexible and rigid ones: the
  // windows, the cut particles' pairs in the rows (fluid_pairs_in_rows() is false: no
  // consumer may read the rows alone).
  EXPECT_EQ(lists(coarse_valve(true)), std::pair(true, false));
  EXPECT_EQ(lists(load("valve_fixed_0.2.toml", {"resolution.particles_across=25", "valve.leaflet_thickness=0.002"})), std::pair(true, false));
  // ... unless a term reads the rows: rows only.
  EXPECT_EQ(lists(load("valve_fixed_0.2.toml", {"resolution.particles_across=25", "valve.leaflet_thickness=0.002", "numerics.density=\"summation\""})),
            std::pair(false, true));
}

class WholeRun : public ::testing::TestWithParam<bool> {};

TEST_P(WholeRun, ThroughTheWindowsFollowsTheRowsRun) {
  // Issue 8's benchmark channel, 4 Z long, from the developed profile, with its plain
  // physics or the derived numerics (normalised operators, density diffusion, transport
  // velocity at its cell Reynolds number 1.5): 300 steps of shear flow, the rows 36
  // spacings past each other, so that the list and its windows are rebuilt and reused
  // many times. Through the windows and through the rows the run must stay the same up
  // to round-off: the velocities within 1e-9 of u_max (the order of the sums differs;
  // nothing else).
  const bool plain = GetParam();
  auto toml = [plain](bool windows) {
    return std::string("[fluid]\ndensity = 1056.0\nviscosity = 0.0035\n"
                       "[geometry]\nhalf_width = 0.0125\nlength = 0.05\n"
                       "[forcing]\ntype = \"constant\"\nacceleration = 4.24e-4\n"
                       "[resolution]\nparticles_across = 50\n[numerics]\nsound_speed = 0.1\n") +
           (plain ? "kernel = \"lucy\"\ngradient_normalization = false\ndensity_diffusion = 0.0\ntransport_velocity = 0.0\n"
                  : "") +
           "fluid_windows = " + (windows ? "true" : "false") +
           "\n[initial]\nvelocity = \"developed\"\n[run]\nend_time = 2.0\n";
  };
  const ResolvedScene with = resolve(read_scene_string(toml(true))), without = resolve(read_scene_string(toml(false)));
  ASSERT_EQ(with.derived.transport_factor > 0, !plain);
  auto u = [](double y) { return 0.01 * (1 - y * y / (0.0125 * 0.0125)); };
  Simulation a(with, u), b(without, u);
  ASSERT_TRUE(a.neighbors().has_windows());
  ASSERT_FALSE(b.neighbors().has_windows());
  for (int s = 0; s < 300; ++s) {
    a.step(with.derived.dt);
    b.step(without.derived.dt);
  }
  EXPECT_GT(a.neighbors().builds(), 10);
  EXPECT_EQ(a.neighbors().builds(), b.neighbors().builds());
  const RunDifference d = run_difference(a.particles(), b.particles());
  // (Measured: at most 1.2e-16 m, 6.8e-16 m/s and 9.5e-12 kg/m^3 after 31-34 builds.)
  EXPECT_LE(d.x, 1e-9 * with.derived.dx);
  EXPECT_LE(d.u, 1e-9 * 0.01);
  EXPECT_LE(d.rho, 1e-12 * 1056.0);
}

INSTANTIATE_TEST_SUITE_P(FluidWindows, WholeRun, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& p) { return p.param ? "PlainPhysics" : "DerivedNumerics"; });

TEST(FluidWindows, ValveRunThroughTheWindowsFollowsTheRowsRun) {
  // The coarse flexible valve from rest, 300 steps (the flux-controlled inflow starting,
  // the leaflets moving, their frames and the cut particles changing at every build):
  // through the windows (the cut particles' pairs in the rows) and through the rows
  // alone the run must stay the same up to round-off, as the channel's above. Its density
  // diffusion runs in two Runge-Kutta-Legendre stages (derived at 25 across): through the
  // windows the stages and the momentum sweep read the continuity sweep's kept octet
  // weights (neighbors/window_weights.hpp), the rows their per-entry weights.
  const ResolvedScene with = coarse_valve(true), without = coarse_valve(false);
  ASSERT_EQ(with.derived.diffusion_stages, 2);
  auto rest = [](double) { return 0.0; };
  Simulation a(with, rest), b(without, rest);
  ASSERT_TRUE(a.neighbors().has_windows());
  ASSERT_FALSE(b.neighbors().has_windows());
  for (int s = 0; s < 300; ++s) {
    a.step(with.derived.dt);
    b.step(without.derived.dt);
  }
  EXPECT_GT(a.neighbors().builds(), 3);
  EXPECT_EQ(a.neighbors().builds(), b.neighbors().builds());
  const RunDifference d = run_difference(a.particles(), b.particles());
  std::printf("valve through windows vs rows after %lld builds: positions %.2e m, velocities %.2e m/s (of %.3g), "
              "densities %.2e kg/m^3\n", a.neighbors().builds(), d.x, d.u, d.u_max, d.rho);
  EXPECT_GT(d.u_max, 1e-3);  // the flow has started
  EXPECT_LE(d.x, 1e-9 * with.derived.dx);
  EXPECT_LE(d.u, 1e-9 * d.u_max);
  EXPECT_LE(d.rho, 1e-12 * 1056.0);
}

TEST(FluidWindows, KeptWeightsGiveTheMomentumSweepItsOwnNumbers) {
  // With the diffusion in Runge-Kutta-Legendre stages the continuity sweep keeps every
  // window octet's kernel weight and lane mask (neighbors/window_weights.hpp) for the
  // stages and the momentum sweep over the same positions. The momentum sums through
  // the kept weights must be the sums it forms itself, bit for bit (the same values in
  // the same order), and the masks must hold exactly the handled pairs.
  const ResolvedScene rs = resolve(read_scene_file(std::string(DMHS_SCENES) + "/womersley.toml"));
  ASSERT_GT(rs.derived.diffusion_stages, 1);
  const std::string momentum = rs.derived.transport_factor > 0 ? "sph_fluid_transport" : "sph_fluid";
  ParticleSet ps = disordered(rs);
  NeighborList nl = list_for(rs, ps);
  nl.set_fluid_windows(true, true);
  ps.permute(nl.cell_order(ps));
  nl.build(ps);
  ASSERT_TRUE(nl.has_windows());
  WindowWeights kept;
  const StepContext keeping{0, rs.derived.dt, 0, 0, nl, nullptr, 1.0, &kept};
  builtin_terms().create("continuity", rs)->apply(ps, keeping);
  ASSERT_TRUE(kept.fresh(nl));
  // Every handled pair in one mask bit, nothing else.
  long long pairs = 0, bits = 0;
  for (std::uint32_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid)
      for_each_handled_fluid(ps, nl, i, rs.derived.support * rs.derived.support, [&](std::uint32_t, double, double, double) { ++pairs; });
  for (std::uint32_t k = 0; k < kept.octets(); ++k) bits += __builtin_popcount(kept.mask(k));
  EXPECT_GT(pairs, 5 * static_cast<long long>(ps.size()));
  EXPECT_EQ(bits, pairs);
  ParticleSet a = ps, b = ps;
  builtin_terms().create(momentum, rs)->apply(a, keeping);
  builtin_terms().create(momentum, rs)->apply(b, StepContext{0, rs.derived.dt, 0, 0, nl});
  std::size_t differing = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (a.ax[i] != b.ax[i] || a.ay[i] != b.ay[i] || a.bx[i] != b.bx[i] || a.by[i] != b.by[i]) ++differing;
  EXPECT_EQ(differing, 0u) << "particles whose momentum sums differ through the kept weights";
  // Kept weights belong to one build and one set of positions.
  nl.build(ps);
  EXPECT_FALSE(kept.fresh(nl)) << "a rebuilt list";
  kept.lay_out(ps, nl);
  kept.written();
  EXPECT_TRUE(kept.fresh(nl));
  kept.expire();
  EXPECT_FALSE(kept.fresh(nl)) << "expired (the particles moved)";
}

TEST(FluidWindows, LeafletCopiesListExactlyTheFluidNearestToTheirFace) {
  // A leaflet copy and a fluid particle within the search radius are neighbours only if
  // the copy's face is the leaflet's face nearest to the fluid particle (neighbors/
  // leaflet_faces.hpp); the build finds each fluid particle's nearest face once per
  // leaflet and reuses it for all its copy neighbours, from both rows. Both rows must
  // hold exactly the pairs the face test gives, evaluated pair by pair: the copies'
  // rows their fluid, the fluid rows' wall segments their copies (the intermediate valve
  // at 25 across: two leaflets in a nearly closed V, so that the fluid near the tips is
  // within reach of different faces of both; after 60 steps of motion, listed again at
  // those positions).
  const ResolvedScene rs = resolve(read_scene_file(std::string(DMHS_SCENES) + "/valve_intermediate.toml",
                                                   {"resolution.particles_across=25", "valve.leaflet_thickness=0.002"}));
  Simulation sim(rs, [](double) { return 0.0; });
  for (int s = 0; s < 60; ++s) sim.step(rs.derived.dt);
  const ParticleSet& ps = sim.particles();
  double ymax = 0;
  for (double y : ps.y) ymax = std::max(ymax, std::abs(y));
  ymax += rs.derived.dx + rs.derived.support;
  NeighborList nl(sim.neighbors().length(), -ymax, ymax, rs.derived.support, rs.derived.skin, sim.neighbors().leaflets());
  nl.build(ps);
  ASSERT_EQ(nl.leaflets().size(), 2u);
  const double rs2 = (rs.derived.support + rs.derived.skin) * (rs.derived.support + rs.derived.skin);
  const double L = nl.length(), half_L = 0.5 * L;
  auto r2 = [&](std::uint32_t i, std::uint32_t j) {
    double dx = ps.x[i] - ps.x[j];
    if (dx > half_L) dx -= L;
    else if (dx < -half_L) dx += L;
    const double dy = ps.y[i] - ps.y[j];
    return dx * dx + dy * dy;
  };
  long long pairs = 0, hidden = 0, mismatched = 0, two_faces = 0;
  // fluid particles that see a face of each leaflet, faces of different kinds
  std::vector<int> face_seen(ps.size(), -1);
  for (std::uint32_t w = 0; w < ps.size(); ++w) {
    if (ps.phase[w] != Phase::wall || ps.face(w) == 0.0) continue;
    std::set<std::uint32_t> listed;  // the copy's row
    nl.for_each_entry(w, nl.begin(w), nl.end(w), [&](std::uint32_t, std::uint32_t j) { listed.insert(j); });
    for (std::uint32_t j = 0; j < ps.size(); ++j) {
      if (ps.phase[j] != Phase::fluid || r2(w, j) >= rs2) continue;
      const bool sees = sees_leaflet_copy(nl.leaflets(), ps.face(w), ps.x[j], ps.y[j], L);
      // ... and the fluid particle's wall segment
      bool in_fluid_row = false;
      nl.for_each_entry(j, nl.ahead_end(j), nl.wall_end(j), [&](std::uint32_t, std::uint32_t k) { in_fluid_row |= k == w; });
      mismatched += (listed.count(j) > 0) != sees || in_fluid_row != sees;
      pairs += sees;
      hidden += !sees;
      if (sees) {
        const int code = static_cast<int>(ps.face(w)) - 1;  // 4 leaflet + face
        if (face_seen[j] >= 0 && face_seen[j] / 4 != code / 4 && face_seen[j] % 4 != code % 4) ++two_faces;
        face_seen[j] = code;
      }
    }
  }
  EXPECT_EQ(mismatched, 0);
  EXPECT_GT(pairs, 1000);
  EXPECT_GT(hidden, 1000) << "copies of other faces within reach (the test would not see a wrong face)";
  EXPECT_GT(two_faces, 0) << "fluid within reach of both leaflets through different faces";
}
