// Plane Poiseuille flow against its exact solutions. Tolerances are the project's
// accuracy requirements (issue 2): steady relative L2 <= 0.5 % at 40 particles
// across; start-up <= 1 % at five times in [0.1, 2] D^2/nu; friction balance 1 %.
#include <gtest/gtest.h>

#include <cmath>

#include "run/run_scene.hpp"
#include "sph/kernels.hpp"
#include "sph/lattice_moment.hpp"
#include "scene_paths.hpp"

using namespace dmhs;

namespace {
RunResult run(const ResolvedScene& rs, int threads = 0) {
  RunOptions o;
  o.threads = threads;
  return run_scene(rs, o);
}
double steady_error(int across) {
  const RunResult r = run(load_scene("poiseuille.toml", {"resolution.particles_across=" + std::to_string(across)}));
  EXPECT_TRUE(r.ok);
  return r.metrics["reference"]["profiles"].back()["rel_l2"].get<double>();
}
}  // namespace

TEST(Poiseuille, SteadyProfileWithinHalfPercentAt40Across) {
  const RunResult r = run(load_scene("poiseuille.toml"));
  ASSERT_TRUE(r.ok);
  const auto& ref = r.metrics["reference"];
  EXPECT_LE(ref["profiles"].back()["rel_l2"].get<double>(), 0.005);
  // Wall shear stress (traction on the wall particles) against rho g Z.
  EXPECT_NEAR(ref["profiles"].back()["wall_shear_rel_error"].get<double>(), 0.0, 0.01);
  // Friction on the walls balances the body force on the fluid within 1 %.
  EXPECT_NEAR(ref["friction_balance"]["relative_imbalance"].get<double>(), 0.0, 0.01);
  // Mass is conserved exactly: same particles, same masses.
  EXPECT_EQ(r.metrics["mass"]["fluid_particles_final"], r.metrics["mass"]["fluid_particles_initial"]);
  EXPECT_EQ(r.metrics["mass"]["final_kg_per_m"].get<double>(), r.metrics["mass"]["initial_kg_per_m"].get<double>());
}

TEST(Poiseuille, StartupConvergesAtSecondOrder) {
  // The steady profile is a parabola, which the normalised operators and the quadratic
  // wall extension reproduce exactly (steady error ~1.2e-4 at 20, 40 and 80 across:
  // no resolution dependence left to measure). The early start-up, t = 0.05 D^2/nu,
  // has thin layers near the walls, so its error does depend on dx. Measured
  // 2026-12-14: 2.30e-3, 5.70e-4, 1.42e-4 at 20/40/80 across, observed order 2.01 and
  // 2.00. Asserted: order >= 1.8 (second order expected from operators exact for
  // quadratics; 1.8 leaves room for the 1e-4 floor at the finest level).
  auto err = [](int across) {
    const RunResult r = run(load_scene("poiseuille_startup.toml", {"resolution.particles_across=" + std::to_string(across),
                                                                   "run.end_time=0.05", "reference.times=[0.05]"}));
    EXPECT_TRUE(r.ok);
    return r.metrics["reference"]["profiles"].back()["rel_l2"].get<double>();
  };
  const double e20 = err(20), e40 = err(40), e80 = err(80);
  const double order1 = std::log2(e20 / e40), order2 = std::log2(e40 / e80);
  RecordProperty("errors", std::to_string(e20) + " " + std::to_string(e40) + " " + std::to_string(e80));
  EXPECT_GE(order1, 1.8) << e20 << " " << e40;
  EXPECT_GE(order2, 1.8) << e40 << " " << e80;
}

TEST(Poiseuille, SteadyErrorIsAtItsFloorAtEveryResolution) {
  // Exact-for-parabolas operators: the steady error must stay below 0.05 % from 20
  // across up (measured 1.0e-4, 1.2e-4, 1.3e-4 at 20/40/80; the Adami wall extension
  // gave 6.2e-3, 2.1e-3, 8.5e-4).
  for (int across : {20, 80}) EXPECT_LE(steady_error(across), 5e-4) << across << " across";
}

TEST(Poiseuille, StartupWithinOnePercentAtFiveTimes) {
  const RunResult r = run(load_scene("poiseuille_startup.toml"));
  ASSERT_TRUE(r.ok);
  const auto& profiles = r.metrics["reference"]["profiles"];
  ASSERT_EQ(profiles.size(), 5u);
  for (const auto& p : profiles) EXPECT_LE(p["rel_l2"].get<double>(), 0.01) << "t = " << p["time_s"];
}

TEST(Poiseuille, ResultsIndependentOfThreadCount) {
  // Fixed-chunk reductions and per-particle accumulation: 1 and 2 threads agree to round-off
  // (in fact bit for bit; allow 1e-12 relative).
  const ResolvedScene rs = load_scene("poiseuille.toml", {"run.end_time=0.2", "reference.times=[0.2]"});
  const RunResult a = run(rs, 1), b = run(rs, 2);
  const auto ua = a.probes.series("centreline_velocity_m_per_s"), ub = b.probes.series("centreline_velocity_m_per_s");
  ASSERT_EQ(ua.size(), ub.size());
  for (std::size_t i = 0; i < ua.size(); ++i) EXPECT_NEAR(ua[i], ub[i], 1e-12 * std::abs(ua.back()));
  EXPECT_EQ(a.metrics["reference"]["profiles"][0]["rel_l2"].get<double>(),
            b.metrics["reference"]["profiles"][0]["rel_l2"].get<double>());
}

TEST(Poiseuille, LucyKernelMeetsTheSameRequirement) {
  // The paper's (LAMMPS) kernel with the same normalised operators: <= 0.5 % at 40 across.
  const RunResult r = run(load_scene("poiseuille.toml", {"numerics.kernel=\"lucy\""}));
  ASSERT_TRUE(r.ok);
  EXPECT_LE(r.metrics["reference"]["profiles"].back()["rel_l2"].get<double>(), 0.005);
}

TEST(Poiseuille, PlainOperatorsCarryTheirLatticeBias) {
  // The plain physics of issue 8's benchmark (Lucy kernel, no normalisation, no density
  // diffusion), whose pair terms sweep the fluid windows (neighbors/window_sweep.hpp).
  // On the lattice the plain Morris Laplacian is C0 times the exact one (C0 = 1.0061
  // for Lucy at 2.6 dx, sph/lattice_moment.hpp), so the steady profile under the same
  // body force is the exact one over C0: relative error 1 - 1/C0 = 0.61 % in the
  // interior. Asserted within a quarter of it (the rows within a support of the walls
  // see the wall extension instead); a sweep that lost or doubled pairs would be far off.
  const ResolvedScene rs = load_scene("poiseuille.toml", {"numerics.kernel=\"lucy\"", "numerics.gradient_normalization=false",
                                                          "numerics.density_diffusion=0.0"});
  const RunResult r = run(rs);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.metrics["fluid_pairs"], "windows");
  const double C0 = lattice_moment(LucyKernel(rs.derived.support), rs.derived.dx);
  const double expected = 1.0 - 1.0 / C0;
  RecordProperty("plain_steady_rel_l2", std::to_string(r.metrics["reference"]["profiles"].back()["rel_l2"].get<double>()));
  EXPECT_NEAR(r.metrics["reference"]["profiles"].back()["rel_l2"].get<double>(), expected, 0.25 * expected);
}

TEST(Poiseuille, ProfileHoldsAtTheValveCellReynoldsNumber) {
  // The valve's numbers in a plane channel (cell Reynolds number 45: transport velocity
  // and density diffusion on), started in the exact steady state: the profile must stay
  // within steady Poiseuille's 0.5 % (the viscous time is 47 s, so any drift within a
  // second is numerical). Measured 2026-12-15: 0.02 % after 2 s; a uniform pressure
  // level of 28 Pa gave 1.6 % at 0.5 s and 4.2 % at 2 s.
  const RunResult r = run(load_scene("poiseuille_valve_reynolds.toml", {"run.end_time=1.0", "reference.times=[0.5, 1.0]"}));
  ASSERT_TRUE(r.ok);
  const auto& profiles = r.metrics["reference"]["profiles"];
  ASSERT_EQ(profiles.size(), 2u);
  for (const auto& p : profiles) EXPECT_LE(p["rel_l2"].get<double>(), 0.005) << "t = " << p["time_s"];
  // The same scene with that level must fail the requirement (the test can fail).
  const RunResult bad = run(load_scene("poiseuille_valve_reynolds.toml",
                                       {"run.end_time=0.5", "reference.times=[0.5]", "numerics.background_pressure=28"}));
  ASSERT_TRUE(bad.ok);
  EXPECT_GT(bad.metrics["reference"]["profiles"].back()["rel_l2"].get<double>(), 0.005);
}

TEST(Poiseuille, SlidingRowsKeepTheViscosityAcrossThem) {
  // Rows of particles sliding past each other (Re 10, 24 dx of relative offset next to
  // the walls over the run) see every row offset s dx; averaged over s, the kernel
  // moment across the rows is 0.47 % below the isotropic moment, so that a scalar
  // normalisation leaves the profile ~0.5 % above Poiseuille's (sph/moment_tensor.hpp;
  // measured in the 50-across benchmark channel: +0.45 % at the centreline after 100 s).
  // With the tensor normalisation the remaining error is the O(dx^2) start-up and noise
  // error of the developed state. Asserted: below a quarter of that bias at one and at
  // three viscous times.
  const RunResult r = run(load_scene("poiseuille_sliding_rows.toml"));
  ASSERT_TRUE(r.ok);
  const auto& profiles = r.metrics["reference"]["profiles"];
  ASSERT_EQ(profiles.size(), 2u);
  for (const auto& p : profiles) EXPECT_LE(p["rel_l2"].get<double>(), 0.0012) << "t = " << p["time_s"];
}
