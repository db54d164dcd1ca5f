// The leaflet chain against LAMMPS (Debian's lmp, MOLECULE package): the same
// chain, perturbed from rest by a seeded random displacement, is written by
// io/lammps_export and run 1 000 steps by LAMMPS (bond harmonic, angle harmonic,
// fix nve) and by membrane::verlet_step. Both trajectories must agree to 1e-8
// relative: displacements from the start relative to the largest displacement,
// velocities relative to the largest velocity. A pre-curved leaflet (every hinge
// turned by 0.75 degrees at rest, 30 degrees over the leaflet) keeps every hinge on
// its rest side and clear of LAMMPS' sin(theta) >= 0.001 clamp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>

#include "io/lammps_export.hpp"
#include "membrane/chain_stiffness.hpp"
#include "membrane/mass_spring_chain.hpp"

using namespace dmhs;
using namespace dmhs::membrane;
namespace fs = std::filesystem;

namespace {
struct Frame {
  std::vector<double> x, y, vx, vy;
};

// The last frame of a LAMMPS custom dump "id x y vx vy" sorted by id.
Frame last_frame(const fs::path& dump, std::size_t n) {
  std::ifstream in(dump);
  std::string line;
  Frame f;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: ATOMS", 0) != 0) continue;
    f = Frame{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
    for (std::size_t k = 0; k < n && std::getline(in, line); ++k) {
      std::istringstream s(line);
      std::size_t id;
      double x, y, vx, vy;
      s >> id >> x >> y >> vx >> vy;
      f.x.at(id - 1) = x, f.y.at(id - 1) = y, f.vx.at(id - 1) = vx, f.vy.at(id - 1) = vy;
    }
  }
  return f;
}
}  // namespace

TEST(LammpsCrossCheck, ThousandStepsFromThePerturbedStartAgreeToOneInTenToTheEight) {
  ClampedChainSpec s;
  s.free_beads = 40;
  s.spacing = 0.016 / 40.5;
  s.mass_per_length = 1056.0 * 1e-3;
  s.k = stiffness_of(plate_section(1e6, 1e-3), s.spacing);
  s.rest_turn = 0.75 * M_PI / 180.0;
  s.angle = 0.3;
  MassSpringChain c = clamped_chain(s);
  std::mt19937_64 rng(20261216);  // the seed of the perturbation
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.fixed[i]) continue;
    c.x[i] += 1e-3 * s.spacing * u(rng);
    c.y[i] += 1e-3 * s.spacing * u(rng);
  }
  const Frame start{c.x, c.y, c.vx, c.vy};
  const double dt = 0.5 * stable_time_step(c);
  const int steps = 1000;

  const fs::path dir = fs::temp_directory_path() / ("dmhs_lammps_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  io::write_lammps_leaflet(c, dir, {dt, steps, "trajectory.txt"});
  const std::string cmd = "cd '" + dir.string() + "' && lmp -in in.leaflet -log log.lammps -screen none";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "lmp failed: see " << (dir / "log.lammps");

  compute_forces(c);
  double max_angle_offset = 0;
  for (int k = 0; k < steps; ++k) {
    verlet_step(c, dt);
    for (std::size_t h = 0; h + 2 < c.size(); ++h) {
      const double b1x = c.x[h + 1] - c.x[h], b1y = c.y[h + 1] - c.y[h];
      const double b2x = c.x[h + 2] - c.x[h + 1], b2y = c.y[h + 2] - c.y[h + 1];
      const double phi = std::atan2(b1x * b2y - b1y * b2x, b1x * b2x + b1y * b2y);
      max_angle_offset = std::max(max_angle_offset, std::abs(phi - s.rest_turn));
    }
  }
  ASSERT_LT(max_angle_offset, 0.5 * s.rest_turn) << "a hinge came near the straight state";
  const Frame l = last_frame(dir / "trajectory.txt", c.size());
  ASSERT_EQ(l.x.size(), c.size());
  double dmax = 0, vmax = 0, ddiff = 0, vdiff = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    dmax = std::max(dmax, std::hypot(l.x[i] - start.x[i], l.y[i] - start.y[i]));
    vmax = std::max(vmax, std::hypot(l.vx[i], l.vy[i]));
    ddiff = std::max(ddiff, std::hypot(c.x[i] - l.x[i], c.y[i] - l.y[i]));
    vdiff = std::max(vdiff, std::hypot(c.vx[i] - l.vx[i], c.vy[i] - l.vy[i]));
  }
  ASSERT_GT(dmax, 1e-3 * s.spacing * 0.1) << "the chain hardly moved: not a test";
  EXPECT_LT(ddiff / dmax, 1e-8);
  EXPECT_LT(vdiff / vmax, 1e-8);
  std::printf("after %d steps: displacement difference / largest displacement %.3g, velocity %.3g\n", steps,
              ddiff / dmax, vdiff / vmax);
  fs::remove_all(dir);
}
