// The stability guard stops a run that cannot be stable with a diagnosis.
#include <gtest/gtest.h>

#include <limits>

#include "geometry/domain_shape.hpp"
#include "integrator/simulation.hpp"
#include "integrator/stability_guard.hpp"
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

TEST(StabilityGuard, NonFiniteStateIsNamedAsNaN) {
  // The NaN failure mode of the stability maps: a non-finite velocity anywhere in the
  // fluid is diagnosed as such (mode "NaN") with the particle, before any other check
  // can misread it. (Until 2026-12-17 the channel map produced it naturally at Mach
  // 0.02 and twice the time-step limit; with the tensor-normalised viscosity that
  // point fails by wall penetration first.)
  const ResolvedScene rs = load_scene("poiseuille.toml");
  Simulation sim(rs, [](double) { return 0.0; });
  const StabilityGuard guard(rs, DomainShape(rs));
  ASSERT_FALSE(guard.check(sim.particles(), 0.0, 0).has_value());
  ParticleSet ps = sim.particles();
  std::size_t k = 0;
  while (ps.phase[k] != Phase::fluid) ++k;
  ps.vx[k] = std::numeric_limits<double>::quiet_NaN();
  const auto d = guard.check(ps, 0.5, 7);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->mode, "NaN");
  EXPECT_NE(d->what.find("non-finite"), std::string::npos) << d->message();
  EXPECT_NE(d->where.find("particle id " + std::to_string(ps.id[k])), std::string::npos) << d->message();
  EXPECT_NE(d->when.find("step 7"), std::string::npos) << d->message();
}
