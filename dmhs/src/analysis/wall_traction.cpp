#include "analysis/wall_traction.hpp"

#include <cmath>

#include "neighbors/pair_visitor.hpp"
#include "sph/moment_tensor.hpp"
#include "sph/pair_momentum.hpp"
#include "sph/with_kernel.hpp"

namespace dmhs {

WallTraction wall_traction(const ResolvedScene& rs, const ParticleSet& ps, const NeighborList& nl) {
  return with_kernel(rs.scene.numerics.kernel, rs.derived.support, [&](auto k) {
    const double mu = rs.scene.fluid.viscosity;
    const bool normalize = rs.scene.numerics.gradient_normalization;
    const double L = nl.length(), rc2 = k.rc * k.rc;
    double lower = 0, upper = 0;
    for (std::size_t w = 0; w < ps.size(); ++w) {
      if (ps.phase[w] != Phase::wall) continue;
      double fx = 0;
      for_each_in_support(ps, nl, w, rc2, [&](std::uint32_t f, double dx_wf, double dy_wf, double r2) {
        const double dx = -dx_wf, dy = -dy_wf;  // r_f - r_w
        // Acceleration of fluid particle f due to wall particle w; the wall feels -m_f times it.
        const double F0 = k.F(std::sqrt(r2));
        const NormalisedPair F =
            normalize ? normalised_pair(F0, ps.norm_xx.data(), ps.norm_xy.data(), ps.norm_yy.data(), f, w, dx, dy, r2)
                      : NormalisedPair{F0, F0};
        const auto a = pair_momentum(F.Fp, F.Fv, dx, dy, ps.p[f] / (ps.rho[f] * ps.rho[f]),
                                     ps.p[w] / (ps.rho[w] * ps.rho[w]), ps.m[w], 2.0 * mu / ps.rho[f],
                                     ps.m[w] / ps.rho[w], ps.ux[f] - ps.ux[w], ps.uy[f] - ps.uy[w]);
        fx -= ps.m[f] * a.ax;
      });
      (ps.y[w] < 0 ? lower : upper) += fx;
    }
    return WallTraction{lower / L, upper / L, lower + upper};
  });
}

}  // namespace dmhs
