// The stability guard stops a run that cannot be stable with a diagnosis.
#include <gtest/gtest.h>

#include "run/run_scene.hpp"
#include "scene_paths.hpp"

using namespace dmhs;

TEST(StabilityGuard, SoundSpeedFarTooLowIsDiagnosed) {
  // c0 = u_max / 20 (Mach 20): weak compressibility is violated by two orders.
  const ResolvedScene rs = load_scene("poiseuille.toml", {"numerics.sound_speed=6.25e-7", "run.end_time=1.5"});
  const RunResult r = run_scene(rs, RunOptions{});
  ASSERT_FALSE(r.ok);
  ASSERT_TRUE(r.failure.has_value());
  EXPECT_NE(r.failure->cause.find("sound speed too low"), std::string::npos) << r.failure->message();
  EXPECT_NE(r.failure->when.find("step"), std::string::npos);
  EXPECT_NE(r.failure->where.find("particle id"), std::string::npos);
  EXPECT_EQ(r.metrics["status"], "failed");
  // No NaN reached the recorded series.
  for (const auto& row : r.probes.rows)
    for (double v : row) EXPECT_TRUE(std::isfinite(v));
}
