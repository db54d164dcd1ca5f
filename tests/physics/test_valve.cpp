// A coarse fixed-valve run (issue 3): a few thousand steps of the paper's 0.2 m/s
// scene at the default resolution. No fluid particle may get through a wall or a
// leaflet (the stability guard's criterion: more than dx/4 behind the surface),
// mass is conserved exactly, the guard stays quiet, and the flux controller holds
// the mean channel velocity within 1 % of the target (the tolerance).
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/flow_measures.hpp"
#include "integrator/simulation.hpp"
#include "integrator/stability_guard.hpp"
#include "particles/initial_particles.hpp"
#include "analysis/channel_reference.hpp"
#include "run/run_scene.hpp"
#include "scene_paths.hpp"

#include <filesystem>

using namespace dmhs;

TEST(Valve, CoarseFixedValveRunIsCleanAndHoldsTheFlux) {
  const ResolvedScene rs = with_counted_particles(load_scene("valve_fixed_0.2.toml", {"run.end_time=0.1", "averaging.window=0.05"}));
  ASSERT_EQ(rs.scene.geometry, GeometryKind::valve);
  Simulation sim(rs, initial_profile(rs));
  StabilityGuard guard(rs, sim.geometry());
  const double U = rs.scene.forcing.mean_velocity, dx = rs.derived.dx;
  const FlowMeasures initial = measure_flow(sim.particles(), rs.scene.fluid.density, dx);
  const long long steps = 2000;
  double worst_penetration = 0, worst_flux = 0, flux_sum = 0;
  long long flux_samples = 0;
  for (long long k = 1; k <= steps; ++k) {
    sim.step(rs.derived.dt);
    if (k % 10 != 0) continue;
    const auto diag = guard.check(sim.particles(), sim.time(), sim.steps());
    ASSERT_FALSE(diag.has_value()) << diag->message();
    const ParticleSet& ps = sim.particles();
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.phase[i] == Phase::fluid)
        worst_penetration = std::max(worst_penetration, -sim.geometry().signed_distance(ps.x[i], ps.y[i]));
    if (k > steps / 4) {  // after the controller's first response time
      const double f = sim.flux_velocity();
      worst_flux = std::max(worst_flux, std::abs(f / U - 1.0));
      flux_sum += f;
      ++flux_samples;
    }
  }
  EXPECT_LE(worst_penetration, 0.25 * dx);
  const FlowMeasures final_state = measure_flow(sim.particles(), rs.scene.fluid.density, dx);
  EXPECT_EQ(final_state.fluid_particles, initial.fluid_particles);
  EXPECT_NEAR(final_state.mass / initial.mass - 1.0, 0.0, 1e-12);  // same particles and masses; only the summation order changes
  EXPECT_LE(worst_flux, 0.01);
  EXPECT_NEAR(flux_sum / static_cast<double>(flux_samples) / U, 1.0, 0.01);
  RecordProperty("worst_flux_deviation", std::to_string(worst_flux));
  RecordProperty("worst_penetration_over_dx", std::to_string(worst_penetration / dx));
}

// A coarser run mapped onto a finer one (initial.velocity = "file"): the mapped
// state carries the same flow rate (Shepard interpolation conserves it to the
// interpolation error, here bounded by the 1 % flux tolerance of issue 3).
TEST(Valve, CoarseRunMappedOntoAFinerOneKeepsTheFlowRate) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "dmhs_test_valve_map";
  std::filesystem::remove_all(dir);
  RunOptions o;
  o.quiet = true;
  o.out_dir = dir / "coarse";
  const RunResult a = run_scene(with_counted_particles(load_scene(
                                    "valve_fixed_0.2.toml", {"run.end_time=0.01", "averaging.window=0.005",
                                                             "run.checkpoint_interval=0", "output.snapshots=1"})),
                                o);
  ASSERT_TRUE(a.ok);
  const double flux_a = a.probes.series("flux_velocity_m_per_s").back();
  o.out_dir = dir / "fine";
  const std::string file = (dir / "coarse" / "snapshots" / "particles_00001.vtp").string();
  const RunResult b = run_scene(
      with_counted_particles(load_scene("valve_fixed_0.2.toml",
                                        {"resolution.particles_across=75", "initial.velocity=\"file\"",
                                         "initial.file=\"" + file + "\"", "run.end_time=2e-4",
                                         "averaging.window=1e-4", "run.checkpoint_interval=0"})),
      o);
  ASSERT_TRUE(b.ok);
  ASSERT_TRUE(b.metrics.contains("initial_state"));
  EXPECT_GT(b.metrics["initial_state"]["min_coverage"].get<double>(), 0.3);
  const double flux_b = b.probes.series("flux_velocity_m_per_s").front();
  EXPECT_NEAR(flux_b / flux_a, 1.0, 0.01);
  std::filesystem::remove_all(dir);
}
