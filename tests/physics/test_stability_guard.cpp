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

TEST(StabilityGuard, ValveWallTestSeesAParticleThatWentBehindTheWallSinceTheLastCheck) {
  // The valve's wall test skips a particle whose last evaluated wall distance, less the
  // way it has moved since, clears the tolerance (stability_guard.cpp). A guard that
  // has checked before must find exactly what a fresh guard finds: here a fluid
  // particle next to the flat lower wall is walked through it in steps of dx/16 and
  // both guards check every step; another jumps from the channel's centre to behind
  // the upper wall between two checks.
  const ResolvedScene rs =
      load_scene("valve_hard.toml", {"resolution.particles_across=25", "valve.leaflet_thickness=0.002"});
  Simulation sim(rs, [](double) { return 0.0; });
  const StabilityGuard warm(rs, DomainShape(rs));
  ParticleSet ps = sim.particles();
  ASSERT_FALSE(warm.check(ps, 0.0, 0).has_value());
  const double Z = rs.scene.channel.half_width, dx = rs.derived.dx;
  // The fluid particle nearest the lower wall, upstream of the chamber (x < L/4), and
  // one near the centre line.
  std::size_t low = ps.size(), mid = ps.size();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::fluid || ps.x[i] > 0.25 * rs.derived.length) continue;
    if (low == ps.size() || ps.y[i] < ps.y[low]) low = i;
    if (mid == ps.size() || std::abs(ps.y[i]) < std::abs(ps.y[mid])) mid = i;
  }
  ASSERT_LT(low, ps.size());
  ASSERT_LT(ps.y[low], -Z + 1.5 * dx);
  int first_found = -1;
  for (int s = 1; s <= 24; ++s) {
    ps.y[low] -= dx / 16;
    const auto w = warm.check(ps, 1e-3 * s, s);
    const auto f = StabilityGuard(rs, DomainShape(rs)).check(ps, 1e-3 * s, s);
    ASSERT_EQ(w.has_value(), f.has_value()) << "step " << s << ", y = " << ps.y[low];
    if (w) {
      EXPECT_EQ(w->message(), f->message());
      EXPECT_EQ(w->mode, "wall penetration");
      if (first_found < 0) first_found = s;
    }
  }
  // Behind by more than dx/4: the wall surface is dx/2 in front of the first layer.
  EXPECT_GT(first_found, 0) << "walked 1.5 dx through the wall and never found";
  ps.y[low] = -Z + dx;  // back in the fluid
  ASSERT_FALSE(warm.check(ps, 0.1, 100).has_value());
  ps.y[mid] = Z + 0.5 * dx;
  const auto w = warm.check(ps, 0.2, 200);
  ASSERT_TRUE(w.has_value());
  EXPECT_NE(w->where.find("particle id " + std::to_string(ps.id[mid])), std::string::npos) << w->message();
  EXPECT_EQ(w->message(), StabilityGuard(rs, DomainShape(rs)).check(ps, 0.2, 200)->message());
}
