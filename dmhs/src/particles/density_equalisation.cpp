#include "particles/density_equalisation.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "neighbors/pair_visitor.hpp"
#include "particles/valve_particles.hpp"
#include "sph/kernels.hpp"

namespace dmhs {

double equalise_fluid_density(ParticleSet& ps, const ValveGeometry& g, double dx, double support, int iterations,
                              double gamma) {
  const WendlandC2 k(support);
  const double rho0 = ps.rho.empty() ? 1.0 : ps.rho[0];
  const double lattice = lattice_summation_density(rho0, dx, support), cap = 0.05 * dx;
  NeighborList nl = valve_neighbor_list(ps, g, support);
  std::vector<double> sx(ps.size()), sy(ps.size());
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(ps.size());
  for (int it = 0; it < iterations; ++it) {
    // One build per iteration serves both the densities and their gradient.
    nl.build(ps);
    const std::vector<double> rho = summation_density(ps, nl, support);
    // (each particle's shift from its own sum: the same for any thread count)
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      sx[i] = sy[i] = 0;
      if (ps.phase[i] != Phase::fluid) continue;
      // grad P_i = sum_{j fluid} V_j (P_j - P_i) F(r_ij) r_ij   (grad_i W_ij = F r_ij)
      const double Pi = rho[i] / lattice;
      double gx = 0, gy = 0;
      for_each_in_support(ps, nl, i, support * support, [&](std::uint32_t j, double rx, double ry, double r2) {
        if (ps.phase[j] != Phase::fluid) return;
        const double w = ps.m[j] / rho0 * (rho[j] / lattice - Pi) * k.F(std::sqrt(r2));
        gx += w * rx;
        gy += w * ry;
      });
      // dr_i = -gamma dx^2 grad P_i, at most dx/20 per step
      store_capped_shift(sx, sy, i, -gamma * dx * dx * gx, -gamma * dx * dx * gy, cap);
    }
    apply_fluid_shifts(ps, g, dx, sx, sy);
  }
  return worst_density_near_boundaries(ps, g, dx, support);
}

}  // namespace dmhs
