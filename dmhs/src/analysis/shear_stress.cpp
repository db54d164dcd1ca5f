#include "analysis/shear_stress.hpp"

#include <cmath>

#include "neighbors/pair_visitor.hpp"
#include "sph/with_kernel.hpp"

namespace dmhs {

void compute_shear_stress(const ResolvedScene& rs, ParticleSet& ps, const NeighborList& nl) {
  with_kernel(rs.scene.numerics.kernel, rs.derived.support, [&](auto k) {
    const double mu = rs.scene.fluid.viscosity;
    const double rc2 = k.rc * k.rc;
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (ps.phase[i] != Phase::fluid) {
        ps.tau[i] = 0;
        continue;
      }
      // M = sum V (v_j - v_i) (x) gradW ;  B = sum V (r_j - r_i) (x) gradW
      double M[2][2] = {{0, 0}, {0, 0}}, B[2][2] = {{0, 0}, {0, 0}};
      for_each_in_support(ps, nl, i, rc2, [&](std::uint32_t j, double dx, double dy, double r2) {
        const double F = k.F(std::sqrt(r2));
        const double V = ps.m[j] / ps.rho[j];
        const double gx = F * dx, gy = F * dy;  // grad_i W_ij
        const double dvx = ps.ux[j] - ps.ux[i], dvy = ps.uy[j] - ps.uy[i];
        M[0][0] += V * dvx * gx; M[0][1] += V * dvx * gy;
        M[1][0] += V * dvy * gx; M[1][1] += V * dvy * gy;
        B[0][0] -= V * dx * gx; B[0][1] -= V * dx * gy;
        B[1][0] -= V * dy * gx; B[1][1] -= V * dy * gy;
      });
      const double det = B[0][0] * B[1][1] - B[0][1] * B[1][0];
      double Bi[2][2];
      if (std::abs(det) > 1e-12 * (B[0][0] * B[0][0] + B[1][1] * B[1][1])) {
        Bi[0][0] = B[1][1] / det; Bi[0][1] = -B[0][1] / det;
        Bi[1][0] = -B[1][0] / det; Bi[1][1] = B[0][0] / det;
      } else {  // degenerate support: fall back to the uncorrected gradient
        Bi[0][0] = Bi[1][1] = 1.0;
        Bi[0][1] = Bi[1][0] = 0.0;
      }
      double G[2][2];
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) G[a][b] = M[a][0] * Bi[0][b] + M[a][1] * Bi[1][b];
      const double sxx = G[0][0], syy = G[1][1], sxy = 0.5 * (G[0][1] + G[1][0]);
      ps.tau[i] = mu * std::sqrt(2.0 * (sxx * sxx + syy * syy + 2.0 * sxy * sxy));
    }
    return 0;
  });
}

}  // namespace dmhs
