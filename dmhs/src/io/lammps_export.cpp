#include "io/lammps_export.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <cmath>
#include <stdexcept>

namespace dmhs::io {

namespace fs = std::filesystem;

void write_lammps_leaflet(const membrane::MassSpringChain& c, const fs::path& dir, const LammpsRun& run) {
  const std::size_t n = c.size();
  if (n < 3) throw std::invalid_argument("write_lammps_leaflet: a chain needs at least 3 beads");
  for (double l : c.bond_rest)
    if (std::abs(l - c.bond_rest[0]) > 1e-14 * l)
      throw std::invalid_argument("write_lammps_leaflet: bonds of different rest lengths");
  const double phi0 = c.hinge_rest[0];
  for (double a : c.hinge_rest)
    if (a != phi0) throw std::invalid_argument("write_lammps_leaflet: hinges of different rest turns");
  if (!(run.dt > 0) || run.steps < 1) throw std::invalid_argument("write_lammps_leaflet: need dt > 0 and steps >= 1");
  // Masses by type: type k+1 for the k-th distinct mass.
  std::vector<double> masses;
  std::vector<int> type(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t k = 0;
    while (k < masses.size() && masses[k] != c.mass[i]) ++k;
    if (k == masses.size()) masses.push_back(c.mass[i]);
    type[i] = static_cast<int>(k) + 1;
  }
  double xlo = c.x[0], xhi = c.x[0], ylo = c.y[0], yhi = c.y[0];
  for (std::size_t i = 0; i < n; ++i) {
    xlo = std::min(xlo, c.x[i]), xhi = std::max(xhi, c.x[i]);
    ylo = std::min(ylo, c.y[i]), yhi = std::max(yhi, c.y[i]);
  }
  const double pad = 10 * c.bond_rest[0];
  fs::create_directories(dir);
  {
    auto f = fmt::output_file((dir / "leaflet.data").string());
    f.print("LAMMPS data file: dmhs leaflet chain (units si, per unit depth)\n\n");
    f.print("{} atoms\n{} bonds\n{} angles\n{} atom types\n1 bond types\n1 angle types\n\n", n, n - 1, n - 2,
            masses.size());
    f.print("{:.17g} {:.17g} xlo xhi\n{:.17g} {:.17g} ylo yhi\n-0.5 0.5 zlo zhi\n\nMasses\n\n", xlo - pad, xhi + pad,
            ylo - pad, yhi + pad);
    for (std::size_t k = 0; k < masses.size(); ++k) f.print("{} {:.17g}\n", k + 1, masses[k]);
    f.print("\nAtoms # angle\n\n");
    for (std::size_t i = 0; i < n; ++i) f.print("{} 1 {} {:.17g} {:.17g} 0\n", i + 1, type[i], c.x[i], c.y[i]);
    f.print("\nVelocities\n\n");
    for (std::size_t i = 0; i < n; ++i) f.print("{} {:.17g} {:.17g} 0\n", i + 1, c.vx[i], c.vy[i]);
    f.print("\nBonds\n\n");
    for (std::size_t b = 0; b + 1 < n; ++b) f.print("{} 1 {} {}\n", b + 1, b + 1, b + 2);
    f.print("\nAngles\n\n");
    for (std::size_t h = 0; h + 2 < n; ++h) f.print("{} 1 {} {} {}\n", h + 1, h + 1, h + 2, h + 3);
  }
  std::string free_ids;
  for (std::size_t i = 0; i < n; ++i)
    if (!c.fixed[i]) free_ids += fmt::format(" {}", i + 1);
  auto f = fmt::output_file((dir / "in.leaflet").string());
  f.print("# dmhs leaflet chain: bond harmonic, angle harmonic, nve on the free beads (clamped beads fixed)\n");
  if (std::abs(phi0) < 0.01)
    f.print("# note: straight at rest; LAMMPS' angle harmonic clamps sin(theta) at 0.001, so hinges within\n"
            "# 1 mrad of straight are weaker here than in dmhs (whose hinge uses the signed turning angle)\n");
  f.print("units si\ndimension 2\nboundary s s p\natom_style angle\natom_modify map array\n");
  f.print("read_data leaflet.data\n");
  f.print("bond_style harmonic\nbond_coeff 1 {:.17g} {:.17g}\n", c.k.k_bond, c.bond_rest[0]);
  f.print("angle_style harmonic\nangle_coeff 1 {:.17g} {:.17g}\n", c.k.k_hinge, 180.0 - std::abs(phi0) * 180.0 / M_PI);
  f.print("comm_modify cutoff {:.17g}\n", 4 * c.bond_rest[0]);
  f.print("group free id{}\n", free_ids);
  f.print("fix integrate free nve\nfix plane all enforce2d\n");
  f.print("timestep {:.17g}\n", run.dt);
  f.print("dump traj all custom {} {} id x y vx vy\n", run.steps, run.dump);
  f.print("dump_modify traj sort id format float %.17g\n");
  f.print("thermo {}\nrun {}\n", run.steps, run.steps);
}

}  // namespace dmhs::io
