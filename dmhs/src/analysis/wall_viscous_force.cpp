#include "analysis/wall_viscous_force.hpp"

#include <cmath>

#include "neighbors/pair_visitor.hpp"
#include "sph/moment_tensor.hpp"
#include "sph/pair_momentum.hpp"
#include "sph/with_kernel.hpp"

namespace dmhs {

std::vector<double> wall_viscous_force(const ResolvedScene& rs, const ParticleSet& ps, const NeighborList& nl) {
  std::vector<double> out(2 * ps.size(), 0.0);
  with_kernel(rs.scene.numerics.kernel, rs.derived.support, [&](auto k) {
    const double mu = rs.scene.fluid.viscosity;
    const bool normalize = rs.scene.numerics.gradient_normalization;
    const double rc2 = k.rc * k.rc;
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (ps.phase[i] != Phase::fluid) continue;
      double fx = 0, fy = 0;
      // The row's wall segment (neighbors/neighbor_list.hpp): every wall neighbour of i.
      for_each_in_segment(ps, nl, i, nl.ahead_end(i), nl.wall_end(i), rc2, [&](std::uint32_t w, double dx, double dy, double r2) {
        const double F0 = k.F(std::sqrt(r2));
        const NormalisedPair F =
            normalize ? normalised_pair(F0, ps.norm_xx.data(), ps.norm_xy.data(), ps.norm_yy.data(), i, w, dx, dy, r2)
                      : NormalisedPair{F0, F0};
        // the viscous part of the pair: pressure factors zero
        const auto a = pair_momentum(F.Fp, F.Fv, dx, dy, 0.0, 0.0, ps.m[w], 2.0 * mu / ps.rho[i], ps.m[w] / ps.rho[w],
                                     ps.ux[i] - ps.ux[w], ps.uy[i] - ps.uy[w]);
        fx += ps.m[i] * a.ax;
        fy += ps.m[i] * a.ay;
      });
      out[2 * i] = fx;
      out[2 * i + 1] = fy;
    }
    return 0;
  });
  return out;
}

}  // namespace dmhs
