// Transport-velocity formulation of Adami, Hu & Adams (JCP 241, 2013), the particle
// regularisation that keeps the particle distribution uniform at cell Reynolds numbers
// u dx / nu >> 1 (for example in the Stokes layers of Womersley flow).
//
// Particles are advected with a transport velocity v~ instead of v:
//   dr_i/dt = v~_i,   v~_i = v_i + dt/2 b_i           (the integrator applies it)
// where b_i is the acceleration a constant background pressure p_b would give,
//   b_i = -(p_b / m_i) sum_j (V_i^2 + V_j^2) grad_i W_ij,        V = m / rho   (eq. 13)
// which is zero on a uniform particle distribution and pushes particles out of
// clusters and into voids (wall particles included, so it also keeps the fluid off
// the walls). The continuity equation sees the velocity the particles move with (the
// integrator sets w = v~), so the density stays the one of the particle arrangement.
//
// A particle that moves with v~ samples the velocity field along a different path, so
// its velocity changes by the advective correction
//   dv_i/dt += ((v~_i - v_i) . grad) v_i,   grad v_i = (1/C_i) sum_j V_j (v_j - v_i) (x) F_ij r_ij
// (the Galilean-invariant part of Adami's extra stress term div(rho v (v~ - v)) / rho).
// The remaining part, v div(rho (v~ - v)) / rho, is left out: it is proportional to
// the velocity itself, and at 1 m/s it turned the lattice-scale oscillation of b in
// sliding particle rows into 7 % velocity noise within 0.05 s of Womersley flow.
// p_b = factor rho0 c0^2 (Adami et al. use p_b = p0, PySPH rho0 c0^2).
#include "neighbors/pair_visitor.hpp"
#include "sph/terms.hpp"
#include "sph/with_kernel.hpp"

namespace dmhs {

namespace {

template <class Kernel>
class TransportVelocity final : public PhysicsTerm {
 public:
  TransportVelocity(Kernel k, double p_background) : k_(k), pb_(p_background) {}
  std::string name() const override { return "transport_velocity"; }

  void apply(ParticleSet& ps, const StepContext& ctx) override {
    const double rc2 = k_.rc * k_.rc;
    const std::size_t n = ps.size();
    const double* m = ps.m.data();
    const double* rho = ps.rho.data();
    const double* ux = ps.ux.data();
    const double* uy = ps.uy.data();
    const double* sx = ps.sx.data();
    const double* sy = ps.sy.data();
    const double* C = ps.moment.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (ps.phase[i] != Phase::fluid) continue;
      const double Vi = m[i] / rho[i], Vi2 = Vi * Vi;
      double bx = 0, by = 0;
      double gxx = 0, gxy = 0, gyx = 0, gyy = 0;  // C_i grad v: g_ab = C_i dv_a/dx_b
      for_each_in_support(ps, ctx.neighbors, i, rc2, [&](std::uint32_t j, double dx, double dy, double r2) {
        const double Vj = m[j] / rho[j];
        const double F = k_.F(std::sqrt(r2));
        const double wF = (Vi2 + Vj * Vj) * F;  // (V_i^2 + V_j^2) grad_i W_ij = wF r_ij
        bx -= wF * dx;
        by -= wF * dy;
        const double dvx = Vj * (ux[j] - ux[i]) * F, dvy = Vj * (uy[j] - uy[i]) * F;
        gxx += dvx * dx;
        gxy += dvx * dy;
        gyx += dvy * dx;
        gyy += dvy * dy;
      });
      ps.bx[i] = pb_ / m[i] * bx;
      ps.by[i] = pb_ / m[i] * by;
      ps.ax[i] += (sx[i] * gxx + sy[i] * gxy) / C[i];
      ps.ay[i] += (sx[i] * gyx + sy[i] * gyy) / C[i];
    }
  }

 private:
  Kernel k_;
  double pb_;  // background pressure p_b [Pa]
};

}  // namespace

std::unique_ptr<PhysicsTerm> make_transport_velocity(const ResolvedScene& rs) {
  const double pb = rs.derived.transport_pressure;
  return with_kernel(rs.scene.numerics.kernel, rs.derived.support, [&](auto k) -> std::unique_ptr<PhysicsTerm> {
    return std::make_unique<TransportVelocity<decltype(k)>>(k, pb);
  });
}

}  // namespace dmhs
