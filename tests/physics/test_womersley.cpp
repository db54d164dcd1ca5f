// Oscillatory channel flow at alpha = 17 (the paper's fluid, Z and f) at the default
// resolution that `dmhs check` reports. Requirements (issue 2): centreline amplitude
// within 2 %, phase within 2 degrees, wall shear stress amplitude within 5 %.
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
