// The valve with flexible leaflets run end to end for a short time (the coupled
// integrator, the crossing monitor, leaflets.csv, the chain's sub-steps), and a
// stopped-and-resumed coupled run ending where the uninterrupted one ends (the bead
// state is in the checkpoint), and a restore that forgets which face each fluid
// particle was on before (a resume sees a state far from the start). The hard membrane is the one whose chain limit is
// below the fluid step, so these runs sub-cycle it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "integrator/simulation.hpp"
#include "io/checkpoint.hpp"
#include "neighbors/leaflet_faces.hpp"
#include "run/run_scene.hpp"
#include "scene_paths.hpp"

using namespace dmhs;
namespace fs = std::filesystem;

namespace {
// The scene's own start (fluid at rest, cos forcing) and numerics, 0.01 s.
const std::vector<std::string> kShort = {"resolution.particles_across=50", "run.end_time=0.01",
                                         "output.probe_interval=0.0005", "output.snapshots=2",
                                         "run.checkpoint_interval=0.0025"};

std::vector<std::string> csv_lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}
}  // namespace

TEST(FlexibleValve, ShortCoupledRunSubCyclesTheChainAndWritesTheLeafletSeries) {
  const fs::path dir = fs::temp_directory_path() / "dmhs_flexible_valve_run";
  fs::remove_all(dir);
  // The hard chain's limit (F = 3e-3 N m, d = 1 mm) is below the fluid step of the
  // scene's own numerics, so the chain is sub-cycled.
  const ResolvedScene rs = load_scene("valve_hard.toml", kShort);
  ASSERT_GT(rs.derived.membrane.substeps, 1) << "the hard membrane's chain limit is below the fluid step";
  RunOptions o;
  o.out_dir = dir;
  const RunResult r = run_scene(rs, o);
  ASSERT_TRUE(r.ok) << (r.failure ? r.failure->message() : "");
  const auto& L = r.metrics["leaflets"];
  EXPECT_EQ(L["crossings"].get<long long>(), 0);
  EXPECT_EQ(L["step_limited_by"], "chain");
  EXPECT_EQ(r.metrics["valve"]["leaflet_crossings"].get<long long>(), 0);
  // One row per probe time (t = 0 included), header first.
  const auto lines = csv_lines(dir / "leaflets.csv");
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0].rfind("time_s,upper_tip_x_m,upper_tip_y_m", 0), 0u);
  EXPECT_EQ(static_cast<long long>(lines.size()) - 1, L["samples"].get<long long>());
  EXPECT_GE(L["samples"].get<long long>(), 20);
  // The tips move, by less than the distance the fastest fluid covers in 0.01 s, and
  // mirror-symmetrically (the scene and its start are symmetric about the axis).
  const double dy = L["upper"]["tip_y_max_m"].get<double>() - L["upper"]["tip_y_min_m"].get<double>();
  EXPECT_GT(dy, 1e-7);
  EXPECT_LT(dy, 0.01 * 2.0 * rs.derived.u_max);
  EXPECT_LT(L["tip_asymmetry_max_m"].get<double>(), 1e-3 * rs.derived.dx);
  fs::remove_all(dir);
}

// With the explicit half kicks and with the impedance step, whose seen velocities and
// impulses in transit are in the checkpoint too.
class ResumedCoupledRun : public ::testing::TestWithParam<bool> {};

TEST_P(ResumedCoupledRun, StoppedAndResumedCoupledRunEndsWhereTheUninterruptedRunEnds) {
  const std::string tag = GetParam() ? "_impedance" : "";
  const fs::path a = fs::temp_directory_path() / ("dmhs_flexible_valve_straight" + tag);
  const fs::path b = fs::temp_directory_path() / ("dmhs_flexible_valve_resumed" + tag);
  fs::remove_all(a);
  fs::remove_all(b);
  std::vector<std::string> sets = kShort;
  sets.push_back(std::string("numerics.leaflet_impedance=") + (GetParam() ? "true" : "false"));
  const ResolvedScene rs = load_scene("valve_hard.toml", sets);
  RunOptions o;
  o.out_dir = a;
  const RunResult straight = run_scene(rs, o);
  ASSERT_TRUE(straight.ok);
  o.out_dir = b;
  o.stop_at = 0.005;
  const RunResult first = run_scene(rs, o);
  EXPECT_EQ(first.metrics["status"], "stopped");
  EXPECT_FALSE(read_checkpoint(b / "checkpoint.bin").leaflet_state.empty());
  o.stop_at = 1e300;
  o.resume = true;
  const RunResult resumed = run_scene(rs, o);
  ASSERT_TRUE(resumed.ok);
  EXPECT_EQ(resumed.metrics["steps"], straight.metrics["steps"]);
  // The last rows of leaflets.csv: tip positions agree to round-off (the resumed run
  // re-sorts its particles, so sums run in another order).
  const auto la = csv_lines(a / "leaflets.csv"), lb = csv_lines(b / "leaflets.csv");
  ASSERT_EQ(la.size(), lb.size());
  auto cells = [](const std::string& line) {
    std::vector<double> v;
    std::size_t p = 0;
    while (p < line.size()) {
      const std::size_t q = line.find(',', p);
      v.push_back(std::stod(line.substr(p, q == std::string::npos ? std::string::npos : q - p)));
      if (q == std::string::npos) break;
      p = q + 1;
    }
    return v;
  };
  const auto va = cells(la.back()), vb = cells(lb.back());
  for (std::size_t k = 1; k <= 4; ++k) EXPECT_NEAR(va[k], vb[k], 1e-9) << "tip coordinate column " << k;
  fs::remove_all(a);
  fs::remove_all(b);
}

INSTANTIATE_TEST_SUITE_P(FlexibleValve, ResumedCoupledRun, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& p) {
                           return p.param ? std::string("ImpedanceStep") : std::string("ExplicitKicks");
                         });

// A restored state is watched afresh: a particle that faced the upper face of a
// leaflet at t = 0 and faces the lower one in the restored state (in a real run: it
// went round the tip in between) has not gone through the leaflet. Here two fluid
// particles on either side of the upper leaflet, within 0.9 support of its centre line and
// clear of the plate, exchange places in the restored state; no crossing may be counted.
TEST(FlexibleValve, RestoredStateIsWatchedAfreshByTheCrossingMonitor) {
  const ResolvedScene rs = load_scene("valve_hard.toml", kShort);
  Simulation sim(rs, [](double) { return 0.0; });
  ASSERT_NE(sim.leaflets(), nullptr);
  const LeafletFrame f = sim.leaflets()->frames()[0];
  const double period = rs.derived.length, h = 0.5 * rs.scene.valve.leaflet_thickness;
  const ParticleSet& ps0 = sim.particles();
  std::size_t above = ps0.size(), below = ps0.size();
  for (std::size_t i = 0; i < ps0.size(); ++i) {
    if (ps0.phase[i] != Phase::fluid) continue;
    // Distance along the (straight, rest) centre segment and across it.
    const double rx = ps0.x[i] - f.x0, ry = ps0.y[i] - f.y0;
    const double along = rx * f.ex + ry * f.ey, across = std::abs(rx * f.ey - ry * f.ex);
    if (along < 0.3 * f.length || along > 0.7 * f.length) continue;
    if (across < h + 0.25 * rs.derived.dx || across > 0.9 * rs.derived.support) continue;
    const auto face = nearest_leaflet_face(f, ps0.x[i], ps0.y[i], period);
    if (face == LeafletFace::upper && above == ps0.size()) above = i;
    if (face == LeafletFace::lower && below == ps0.size()) below = i;
  }
  ASSERT_LT(above, ps0.size());
  ASSERT_LT(below, ps0.size());
  ParticleSet ps = ps0;
  std::swap(ps.x[above], ps.x[below]);
  std::swap(ps.y[above], ps.y[below]);
  sim.restore(std::move(ps), 0.5, 1000, sim.leaflets()->state());
  sim.step(rs.derived.dt);
  EXPECT_EQ(sim.crossings().total(), 0) << "a restored state was judged against the faces of the start";
}

// The step regime (numerics.leaflet_gap_step, integrator/simulation.hpp): the valve at
// rest (surface gap 4.4 mm between the tips, film gap 2 r_c + dx = 3.1 mm at 50
// across) steps at dt_apart; with the lower leaflet's beads moved up until the
// surfaces are half the film gap apart it steps at the film step dt, and the step
// counts as one.
TEST(FlexibleValve, TheFilmStepHoldsOnlyWhileTwoLeafletsAreWithinTheFilmGap) {
  const ResolvedScene rs = load_scene("valve_hard.toml", kShort);
  const DerivedParameters& d = rs.derived;
  ASSERT_GT(d.film_gap, 0.0);
  ASSERT_GT(d.dt_apart, d.dt);
  Simulation sim(rs, [](double) { return 0.0; });
  ASSERT_NE(sim.leaflets(), nullptr);
  const double t = rs.scene.valve.leaflet_thickness;
  ASSERT_GT(sim.leaflets()->minimum_gap() - t, d.film_gap) << "the valve must rest open wider than the film gap";
  EXPECT_EQ(sim.next_step_size(), d.dt_apart);
  sim.step(d.dt_apart);
  EXPECT_EQ(sim.film_steps(), 0);
  // Leaflet state: per chain x, y, vx, vy, fx, fy and the impedance step's seen
  // velocities and impulses in transit (six more arrays; LeafletCoupling::state); raise
  // the lower chain (k = 1) rigidly.
  std::vector<double> state = sim.leaflets()->state();
  const std::size_t n0 = sim.leaflets()->chains()[0].size(), n1 = sim.leaflets()->chains()[1].size();
  const double lift = sim.leaflets()->minimum_gap() - (t + 0.5 * d.film_gap);
  for (std::size_t i = 0; i < n1; ++i) state[12 * n0 + n1 + i] += lift;
  sim.restore(sim.particles(), sim.time(), sim.steps(), state);
  EXPECT_NEAR(sim.leaflets()->minimum_gap() - t, 0.5 * d.film_gap, 1e-9);
  EXPECT_EQ(sim.next_step_size(), d.dt);
  sim.step(d.dt);
  EXPECT_EQ(sim.film_steps(), 1);
  // Off: the film step throughout.
  std::vector<std::string> off = kShort;
  off.push_back("numerics.leaflet_gap_step=false");
  const ResolvedScene rs_off = load_scene("valve_hard.toml", off);
  Simulation sim_off(rs_off, [](double) { return 0.0; });
  EXPECT_EQ(sim_off.next_step_size(), rs_off.derived.dt);
  EXPECT_EQ(rs_off.derived.dt, d.dt);
}

// The pressure level of a valve at rest. Continuity density drifts off the area the
// particles fill (measured without the hold: the mean pressure of this scene fell from
// 2000 Pa to 1652 Pa in 0.02 s); the volume hold keeps sum m/rho = M/rho0, so that with
// rho = rho0 (1 + delta) the mass-weighted mean of delta is mean(delta^2) + O(delta^3),
// and the Tait pressure p - p_b = rho0 c0^2 (delta + (gamma - 1)/2 delta^2 + ...) has the
// mass-weighted mean rho0 c0^2 (1 + (gamma - 1)/2) mean(delta^2) <= 4 rho0 c0^2 max
// delta^2 (gamma = 7; the factor 5 covers the cubic terms).
TEST(FlexibleValve, ValveAtRestKeepsItsPressureLevel) {
  const ResolvedScene rs =
      load_scene("valve_hard.toml", {"resolution.particles_across=25", "valve.leaflet_thickness=0.002",
                                     "forcing.peak_velocity=0.001", "run.end_time=0.02"});
  ASSERT_TRUE(rs.derived.hold_volume);
  ASSERT_GT(rs.derived.background_pressure, 0.0);
  Simulation sim(rs, [](double) { return 0.0; });
  for (long long s = 0; s < rs.derived.steps; ++s) sim.step(rs.derived.dt);
  const ParticleSet& ps = sim.particles();
  const double rho0 = rs.scene.fluid.density, c0 = rs.derived.sound_speed;
  double mass = 0, volume = 0, mp = 0, worst = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.phase[i] != Phase::fluid) continue;
    mass += ps.m[i];
    volume += ps.m[i] / ps.rho[i];
    mp += ps.m[i] * (ps.p[i] - rs.derived.background_pressure);
    worst = std::max(worst, std::abs(ps.rho[i] / rho0 - 1.0));
  }
  EXPECT_NEAR(volume, mass / rho0, 1e-12 * volume);
  EXPECT_GT(worst, 0.0);
  EXPECT_LE(std::abs(mp / mass), 5.0 * rho0 * c0 * c0 * worst * worst)
      << "mean pressure " << mp / mass + rs.derived.background_pressure << " Pa, level "
      << rs.derived.background_pressure << " Pa, largest density deviation " << worst;
}

// The half sweep (neighbors/strip_sweep.hpp) with the leaflets: moving leaflet
// copies, chain sub-steps, walls and the valve's strips of cell columns. Every sum
// keeps its order for any thread count, so 1 and 2 threads give the same leaflet
// series and probes to the last printed digit.
TEST(FlexibleValve, CoupledRunIsIndependentOfThreadCount) {
  const ResolvedScene rs = load_scene("valve_hard.toml", {"resolution.particles_across=25", "valve.leaflet_thickness=0.002",
                                                          "run.end_time=0.02", "output.probe_interval=0.001",
                                                          "output.snapshots=1"});
  std::vector<std::vector<std::string>> leaflets, probes;
  for (int threads : {1, 2}) {
    const fs::path dir = fs::temp_directory_path() / ("dmhs_valve_threads_" + std::to_string(threads));
    fs::remove_all(dir);
    RunOptions o;
    o.out_dir = dir;
    o.threads = threads;
    const RunResult r = run_scene(rs, o);
    ASSERT_TRUE(r.ok) << (r.failure ? r.failure->message() : "");
    leaflets.push_back(csv_lines(dir / "leaflets.csv"));
    probes.push_back(csv_lines(dir / "probes.csv"));
    fs::remove_all(dir);
  }
  ASSERT_GE(leaflets[0].size(), 20u);
  EXPECT_EQ(leaflets[0], leaflets[1]);
  EXPECT_EQ(probes[0], probes[1]);
}
