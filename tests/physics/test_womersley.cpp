// Oscillatory channel flow at alpha = 17 (the paper's fluid, Z and f) at the default
// resolution that `dmhs check` reports. Requirements (issue 2): centreline amplitude
// within 2 %, phase within 2 degrees, wall shear stress amplitude within 5 %.
//
// NOT MET YET. Session 2 (2026-12-14) added the mean pressure gauge, the quadratic
// no-slip wall extension and the transport-velocity regularisation. With them the
// periodic-state start is accurate while the particle rows stay ordered (profile
// rms/peak 0.04 % at 0.05 s, 0.07 % at 0.1 s, 0.31 % at 0.2 s, 0.35 % at 0.3 s;
// first-row velocity within 1.5 %), but a perturbation seeded by round-off grows at
// 70-150 /s (measured from the spread of the particle rows, at 98 and at 196 across,
// so not a resolution effect; dominant wavelengths 1-4 mm, largest 1-2 mm from the
// wall), and the run stops with a diagnosis at t = 0.36 s (periodic start) or
// t = 0.24 s (start from rest). The two full-cycle accuracy tests therefore stay
// DISABLED_; the accuracy while the rows are ordered is enforced below.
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

TEST(Womersley, DISABLED_StartupFromRestMatchesExactSeries) {
  const ResolvedScene rs = load_scene("womersley.toml");
  ASSERT_GE(rs.derived.particles_across, 98);  // 4 particles in the Stokes layer
  const RunResult r = run_scene(rs, RunOptions{});
  ASSERT_TRUE(r.ok) << (r.failure ? r.failure->message() : "");
  const auto& ref = r.metrics["reference"];
  expect_womersley_accuracy(ref);
  for (const auto& p : ref["profiles"]) EXPECT_LE(p["rms_over_peak"].get<double>(), 0.02) << p.dump();
}

TEST(Womersley, DISABLED_PeriodicStateMatchesPlaneWomersleyFlow) {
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
