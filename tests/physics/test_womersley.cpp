// Oscillatory channel flow at alpha = 17 (the paper's fluid, Z and f) at the default
// resolution that `dmhs check` reports. Requirements (issue 2): centreline amplitude
// within 2 %, phase within 2 degrees, wall shear stress amplitude within 5 %.
//
// Periodic-state start: MET since session 4 (2026-12-14). Sessions 2-3 found that a
// disturbance seeded by round-off grows at 70-150 /s in the Stokes layers (98 and 196
// across alike) and stopped the run at t = 0.36 s. The linearised Navier-Stokes
// equations about the same flow damp every wavelength that fits the box (measured with
// reports/womersley_linear_stability.py: amplitude decays at 10 /s for 4 mm, 3 /s for
// 8 mm), so the growth is numerical; it is fed by lattice-scale density noise and
// removed by a stronger delta-SPH diffusion (numerics.density_diffusion derived as
// Re_cell / 70, here 1.06; 0.1 stopped at 0.36 s, 0.3 at 0.86 s). Measured over two
// cycles (2 s, 146 s wall on 2 threads, 2.92e6 particle-steps/s): centreline
// amplitude +2e-6, phase 0.000 deg, wall shear amplitude -0.07 %, phase -0.30 deg.
//
// Start from rest: MET since session 7 (2026-12-15). The start-up transient peaks at
// 1.8 m/s (c0 = 18 m/s, cell Reynolds number 139). Until then it stopped at 0.24 s
// (delta 0.1), 0.53 s (delta 1), 1.46 s (delta 1.98, derived): the transport-velocity
// term's momentum correction ((v~ - v) . grad) v amplified velocity differences next
// to the walls (see sph/transport_velocity.cpp). Without it, measured over the full
// two cycles (8.4 min on 2 threads): centreline amplitude -7e-8, phase 0.001 deg;
// wall shear amplitude +0.10 %, phase 0.13 deg; profile rel L2 <= 0.35 % at
// 0.25/0.5/1.25/1.5 s.
#include <gtest/gtest.h>

#include <cmath>

#include "run/run_scene.hpp"
#include "scene_paths.hpp"

using namespace dmhs;

namespace {
void expect_womersley_accuracy(const nlohmann::json& ref) {
  const auto& c = ref["centreline"];
  const auto& w = ref["wall_shear"];
  EXPECT_LE(std::abs(c["amplitude_rel_error"].get<double>()), 0.02) << c.dump();
  EXPECT_LE(std::abs(c["phase_error_deg"].get<double>()), 2.0) << c.dump();
  EXPECT_LE(std::abs(w["amplitude_rel_error"].get<double>()), 0.05) << w.dump();
}
}  // namespace

TEST(Womersley, StartupFromRestMatchesExactSeries) {
  const ResolvedScene rs = load_scene("womersley.toml");
  ASSERT_GE(rs.derived.particles_across, 98);  // 4 particles in the Stokes layer
  const RunResult r = run_scene(rs, RunOptions{});
  ASSERT_TRUE(r.ok) << (r.failure ? r.failure->message() : "");
  const auto& ref = r.metrics["reference"];
  expect_womersley_accuracy(ref);
  for (const auto& p : ref["profiles"]) EXPECT_LE(p["rms_over_peak"].get<double>(), 0.02) << p.dump();
}

TEST(Womersley, PeriodicStateMatchesPlaneWomersleyFlow) {
  const ResolvedScene rs =
      load_scene("womersley.toml", {"initial.velocity=\"developed\"", "run.end_time=1.0", "reference.times=[0.25, 0.5, 1.0]"});
  const RunResult r = run_scene(rs, RunOptions{});
  ASSERT_TRUE(r.ok) << (r.failure ? r.failure->message() : "");
  EXPECT_EQ(r.metrics["reference"]["solution"], "womersley_periodic");
  expect_womersley_accuracy(r.metrics["reference"]);
}

TEST(Womersley, PeriodicStartIsAccurateOverTheFirstFifthOfACycle) {
  // Started in the exact periodic state: the profile must follow plane Womersley flow.
  // Measured 2026-12-14 at the default 98 across: rms error / peak 0.07 % at 0.1 s and
  // 0.31 % at 0.2 s. Asserted 1 %, the level below which the centreline amplitude
  // requirement (2 %) is safe. Before the mean gauge and the quadratic wall this start
  // stopped at t = 0.075 s with a particle in the wall.
  const ResolvedScene rs = load_scene(
      "womersley.toml", {"initial.velocity=\"developed\"", "run.end_time=0.2", "reference.times=[0.1, 0.2]"});
  ASSERT_GE(rs.derived.particles_across, 98);
  const RunResult r = run_scene(rs, RunOptions{});
  ASSERT_TRUE(r.ok) << (r.failure ? r.failure->message() : "");
  EXPECT_LT(r.metrics["max_density_deviation_final"].get<double>(), 0.03);
  for (const auto& p : r.metrics["reference"]["profiles"]) EXPECT_LE(p["rms_over_peak"].get<double>(), 0.01) << p.dump();
}
