// Full time steps of the periodic Poiseuille channel used for the speed figures:
// 40 Z long, 50 particles across 2Z (50,000 fluid particles + 6,000 wall
// particles), blood (rho 1056, mu 0.0035), Z = 12.5 mm, u_max = 0.01 m/s,
// c0 = 10 u_max, kernel support 2.6 dx. Run with 1 and 2 threads; reports
// particle-steps per second, pair interactions (pairs within the support) per
// second, and simulated seconds per wall-clock second.
//   build/bench/bench_channel_step [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>

#include "integrator/simulation.hpp"
#include "scene/scene_reader.hpp"

using namespace dmhs;

namespace {

ResolvedScene bench_scene(const std::string& kernel, bool normalized) {
  const double Z = 0.0125, nu = 0.0035 / 1056.0, umax = 0.01;
  const double g = 2.0 * nu * umax / (Z * Z);
  const std::string toml = "[fluid]\ndensity = 1056.0\nviscosity = 0.0035\n"
                           "[geometry]\nhalf_width = 0.0125\nlength = 0.5\n"
                           "[forcing]\ntype = \"constant\"\nacceleration = " + std::to_string(g) + "\n"
                           "[resolution]\nparticles_across = 50\n"
                           "[numerics]\nsound_speed = 0.1\nkernel = \"" + kernel + "\"\n"
                           "gradient_normalization = " + (normalized ? "true" : "false") + "\n"
                           "[initial]\nvelocity = \"developed\"\n"
                           "[run]\nend_time = 1.0\n";
  return resolve(read_scene_string(toml));
}

void run_steps(benchmark::State& state, const std::string& kernel, bool normalized) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  const ResolvedScene rs = bench_scene(kernel, normalized);
  Simulation sim(rs, [&](double y) { return 0.01 * (1 - y * y / (0.0125 * 0.0125)); });
  for (int i = 0; i < 20; ++i) sim.step(rs.derived.dt);  // warm up
  // Pairs within the support (not the skin) per step.
  const auto& ps = sim.particles();
  const auto& nl = sim.neighbors();
  double pairs = 0;
  const double rc2 = rs.derived.support * rs.derived.support, L = rs.derived.length;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid)
      for (auto k = nl.begin(i); k < nl.end(i); ++k) {
        const auto j = nl.neighbors()[k];
        double dx = ps.x[i] - ps.x[j];
        dx -= L * std::round(dx / L);
        const double dy = ps.y[i] - ps.y[j];
        pairs += dx * dx + dy * dy < rc2 ? 1 : 0;
      }
  for (auto _ : state) sim.step(rs.derived.dt);
  const double steps = static_cast<double>(state.iterations());
  state.counters["particles"] = static_cast<double>(rs.n_particles());
  state.counters["threads"] = static_cast<double>(state.range(0));
  state.counters["neighbors_per_fluid_particle"] = pairs / static_cast<double>(rs.derived.n_fluid);
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(steps * static_cast<double>(rs.n_particles()), benchmark::Counter::kIsRate);
  state.counters["pair_interactions_per_s"] = benchmark::Counter(steps * pairs, benchmark::Counter::kIsRate);
  state.counters["sim_seconds_per_s"] = benchmark::Counter(steps * rs.derived.dt, benchmark::Counter::kIsRate);
  state.SetLabel("double precision, dt = " + std::to_string(rs.derived.dt) + " s (" + rs.derived.dt_limited_by + ")");
}

void BM_ChannelStep_Wendland(benchmark::State& s) { run_steps(s, "wendland_c2", true); }
void BM_ChannelStep_LucyPlain(benchmark::State& s) { run_steps(s, "lucy", false); }

}  // namespace

BENCHMARK(BM_ChannelStep_Wendland)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_ChannelStep_LucyPlain)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK_MAIN();
