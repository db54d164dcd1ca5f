#include "analysis/shear_stress.hpp"

#include <cmath>
#include <vector>

#include "neighbors/pair_visitor.hpp"
#include "neighbors/strip_sweep.hpp"
#include "neighbors/window_sweep.hpp"
#include "sph/with_kernel.hpp"

namespace dmhs {

std::vector<double> shear_stress(const ResolvedScene& rs, const ParticleSet& ps, const NeighborList& nl) {
  std::vector<double> tau(ps.size(), 0.0);
  with_kernel(rs.scene.numerics.kernel, rs.derived.support, [&](auto k) {
    const double mu = rs.scene.fluid.viscosity;
    const double rc2 = k.rc * k.rc;
    const std::size_t n = ps.size();
    // Per fluid particle the first-order corrected velocity gradient G = M B^-1 with
    //   M_i = sum_j V_j (v_j - v_i) (x) grad_i W_ij,   B_i = -sum_j V_j (r_i - r_j) (x) grad_i W_ij
    // (B = I for a complete support). Summed in one half sweep (neighbors/strip_sweep.hpp,
    // as the fluid terms): a fluid pair's tensors P = (v_j - v_i) (x) g and
    // Q = (r_i - r_j) (x) g, g = grad_i W_ij = F (r_i - r_j), are the same seen from j
    // (both factors change sign), so M_i += V_j P, M_j += V_i P, B_i -= V_j Q,
    // B_j -= V_i Q; wall neighbours count for the fluid particle only.
    std::vector<double> acc(8 * n, 0.0);  // M xx xy yx yy, B xx xy yx yy per particle
    std::vector<double> V(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) V[i] = ps.m[i] / ps.rho[i];
    sweep_strips(nl, [&](std::uint32_t i) {
      if (ps.phase[i] != Phase::fluid) return;
      double* ai = &acc[8 * i];
      auto pair = [&](std::uint32_t j, double dx, double dy, double r2, bool both) {
        const double F = k.F(std::sqrt(r2));
        const double gx = F * dx, gy = F * dy;
        const double dvx = ps.ux[j] - ps.ux[i], dvy = ps.uy[j] - ps.uy[i];
        const double P[4] = {dvx * gx, dvx * gy, dvy * gx, dvy * gy};
        const double Q[4] = {dx * gx, dx * gy, dy * gx, dy * gy};
        for (int c = 0; c < 4; ++c) {
          ai[c] += V[j] * P[c];
          ai[4 + c] -= V[j] * Q[c];
        }
        if (both) {
          double* aj = &acc[8 * j];
          for (int c = 0; c < 4; ++c) {
            aj[c] += V[i] * P[c];
            aj[4 + c] -= V[i] * Q[c];
          }
        }
      };
      for_each_handled_fluid(ps, nl, i, rc2, [&](std::uint32_t j, double dx, double dy, double r2) { pair(j, dx, dy, r2, true); });
      for_each_in_segment(ps, nl, i, nl.ahead_end(i), nl.wall_end(i), rc2,
                          [&](std::uint32_t j, double dx, double dy, double r2) { pair(j, dx, dy, r2, false); });
    });
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (ps.phase[i] != Phase::fluid) continue;
      const double* a = &acc[8 * i];
      const double M[2][2] = {{a[0], a[1]}, {a[2], a[3]}}, B[2][2] = {{a[4], a[5]}, {a[6], a[7]}};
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
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) G[r][c] = M[r][0] * Bi[0][c] + M[r][1] * Bi[1][c];
      const double sxx = G[0][0], syy = G[1][1], sxy = 0.5 * (G[0][1] + G[1][0]);
      tau[i] = mu * std::sqrt(2.0 * (sxx * sxx + syy * syy + 2.0 * sxy * sxy));
    }
    return 0;
  });
  return tau;
}

}  // namespace dmhs
