// Full time steps of the periodic Poiseuille channel used for the speed figures:
// 40 Z long, 50 particles across 2Z (50,000 fluid particles + 6,000 wall
// particles), blood (rho 1056, mu 0.0035), Z = 12.5 mm, u_max = 0.01 m/s,
// c0 = 10 u_max, kernel support 2.6 dx. Run with 1 and 2 threads; reports
// particle-steps per second, pair interactions (pairs within the support) per
// second, and simulated seconds per wall-clock second.
//   * Default: the numerics dmhs derives for the scene (Wendland C2, normalised
//     operators, density diffusion and transport velocity where the cell Reynolds
//     number asks for them).
//   * Plain: the plain physics of the usual fast codes (Lucy kernel, continuity,
//     Morris viscosity; no normalisation, density diffusion or transport velocity).
//   * PeakMemory: peak resident memory per particle of a 1-million-particle channel
//     (set-up and ten steps), the memory figure of bench/NOTES.md.
//   build/bench/bench_channel_step [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <omp.h>

#include <cmath>
#include <fstream>
#include <string>

#include "integrator/simulation.hpp"
#include "neighbors/window_sweep.hpp"
#include "scene/scene_reader.hpp"

using namespace dmhs;

namespace {

ResolvedScene bench_scene(const std::string& kernel, bool normalized, bool plain = false, int across = 50,
                          double length = 0.5) {
  const double Z = 0.0125, nu = 0.0035 / 1056.0, umax = 0.01;
  const double g = 2.0 * nu * umax / (Z * Z);
  const std::string toml = "[fluid]\ndensity = 1056.0\nviscosity = 0.0035\n"
                           "[geometry]\nhalf_width = 0.0125\nlength = " + std::to_string(length) + "\n"
                           "[forcing]\ntype = \"constant\"\nacceleration = " + std::to_string(g) + "\n"
                           "[resolution]\nparticles_across = " + std::to_string(across) + "\n"
                           "[numerics]\nsound_speed = 0.1\nkernel = \"" + kernel + "\"\n"
                           "gradient_normalization = " + (normalized ? "true" : "false") + "\n" +
                           (plain ? "density_diffusion = 0.0\ntransport_velocity = 0.0\n" : "") +
                           "[initial]\nvelocity = \"developed\"\n"
                           "[run]\nend_time = 1.0\n";
  return resolve(read_scene_string(toml));
}

void run_steps(benchmark::State& state, const std::string& kernel, bool normalized, bool plain) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  const ResolvedScene rs = bench_scene(kernel, normalized, plain);
  Simulation sim(rs, [&](double y) { return 0.01 * (1 - y * y / (0.0125 * 0.0125)); });
  for (int i = 0; i < 20; ++i) sim.step(rs.derived.dt);  // warm up
  // Neighbours within the support (not the skin) of every fluid particle, summed: a
  // fluid pair counts for both particles (its row lists it once, in the handler's
  // segment), a wall neighbour for the fluid particle.
  const auto& ps = sim.particles();
  const auto& nl = sim.neighbors();
  double pairs = 0;
  const double rc2 = rs.derived.support * rs.derived.support, L = rs.derived.length;
  for (std::uint32_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid) {
      for_each_handled_fluid(ps, nl, i, rc2, [&](std::uint32_t, double, double, double) { pairs += 2; });
      for (auto k = nl.ahead_end(i); k < nl.wall_end(i); ++k) {
        const auto j = nl.neighbor(i, k);
        double dx = ps.x[i] - ps.x[j];
        dx -= L * std::round(dx / L);
        const double dy = ps.y[i] - ps.y[j];
        pairs += dx * dx + dy * dy < rc2 ? 1 : 0;
      }
    }
  // The fluid windows' octets per fluid particle (neighbors/window_sweep.hpp): all of
  // them, and those that hold a pair (the others are skipped after their distances).
  double octets = 0, octets_with_pairs = 0;
  if (nl.has_windows())
    for (std::uint32_t i = 0; i < ps.size(); ++i) {
      if (ps.phase[i] != Phase::fluid) continue;
      const WindowOctets win(ps, nl, i, rc2);
      for (int w = 0; w < 2; ++w)
        for (std::uint32_t j = win.first(w); j < win.last(w); j += 8) {
          simd::Mask8 in;
          simd::D8 dx, dy, r2;
          octets += 1;
          octets_with_pairs += win.octet(j, win.last(w), in, dx, dy, r2) ? 1 : 0;
        }
    }
  for (auto _ : state) sim.step(rs.derived.dt);
  const double steps = static_cast<double>(state.iterations());
  state.counters["window_octets_per_fluid_particle"] = octets / static_cast<double>(rs.derived.n_fluid);
  state.counters["octets_with_pairs_per_fluid_particle"] = octets_with_pairs / static_cast<double>(rs.derived.n_fluid);
  state.counters["particles"] = static_cast<double>(rs.n_particles());
  state.counters["threads"] = static_cast<double>(state.range(0));
  state.counters["neighbors_per_fluid_particle"] = pairs / static_cast<double>(rs.derived.n_fluid);
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(steps * static_cast<double>(rs.n_particles()), benchmark::Counter::kIsRate);
  state.counters["pair_interactions_per_s"] = benchmark::Counter(steps * pairs, benchmark::Counter::kIsRate);
  state.counters["sim_seconds_per_s"] = benchmark::Counter(steps * rs.derived.dt, benchmark::Counter::kIsRate);
  std::string terms;
  for (const auto& t : sim.term_names()) terms += " " + t;
  state.SetLabel("double precision, dt = " + std::to_string(rs.derived.dt) + " s (" + rs.derived.dt_limited_by +
                 "), terms:" + terms);
}

void BM_ChannelStep_Default(benchmark::State& s) { run_steps(s, "wendland_c2", true, false); }
void BM_ChannelStep_Plain(benchmark::State& s) { run_steps(s, "lucy", false, true); }

/// Resident memory of this process from /proc/self/status ("VmHWM" peak, "VmRSS" now) [bytes].
double proc_memory(const std::string& key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + ":", 0) == 0) return 1024.0 * std::stod(line.substr(key.size() + 1));
  return 0;
}

/// Return freed heap to the system and reset the peak resident memory (VmHWM) to the
/// current one (Linux: "5" to clear_refs).
void reset_peak_memory() {
  malloc_trim(0);
  std::ofstream("/proc/self/clear_refs") << "5";
}

// Peak RSS over particle count: 1000 across, 1000 columns (1.0e6 fluid + 1.2e4 wall
// particles), the default numerics, with 1 or 2 threads (the neighbour list is built
// per thread block). The peak includes the set-up's transients; it is reset first, so
// each thread count is measured on its own in one process.
void BM_PeakMemory(benchmark::State& state) {
  omp_set_num_threads(static_cast<int>(state.range(0)));
  double per_particle = 0, n = 0;
  for (auto _ : state) {
    reset_peak_memory();
    const double before = proc_memory("VmRSS");
    const ResolvedScene rs = bench_scene("wendland_c2", true, false, 1000, 0.025);
    Simulation sim(rs, [&](double y) { return 0.01 * (1 - y * y / (0.0125 * 0.0125)); });
    for (int i = 0; i < 10; ++i) sim.step(rs.derived.dt);
    n = static_cast<double>(rs.n_particles());
    per_particle = (proc_memory("VmHWM") - before) / n;
  }
  state.counters["particles"] = n;
  state.counters["threads"] = static_cast<double>(state.range(0));
  state.counters["peak_bytes_per_particle"] = per_particle;
}

}  // namespace

BENCHMARK(BM_ChannelStep_Default)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_ChannelStep_Plain)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);
BENCHMARK(BM_PeakMemory)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_MAIN();
