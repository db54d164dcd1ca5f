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
// The momentum equation is left as it is: Adami's extra stress term
// div(rho v (v~ - v)) / rho is not applied. Its advective part ((v~ - v) . grad) v
// was applied until measured unstable next to walls and corners: a particle whose
// velocity differs by d from its neighbours' sees grad v_i = -d (x) G_i, with
// G_i = sum_j V_j grad_i W_ij (zero on a full uniform support, not near a wall),
// while its shift is v~ - v = dt/2 b_i = -(dt p_b / rho) G_i; the term then gives
//   dd/dt = (dt p_b / rho) |G_i|^2 d,
// growth at a rate c0^2 dt_ref |G_i|^2 that no step size removes (p_b dt is
// fixed below). Measured at 0.9 m/s in the valve (50 across, no background
// pressure): a fluid particle at the downstream junction corner gained velocity
// x1.3 per ms while the shift held it in place, and went into the wall at 0.064 s
// (the same with dt halved or p_b doubled); without the term the run is clean, and
// the plane channel at the same cell Reynolds number keeps its Poiseuille profile
// to 0.02 % over 2 s. The other part, v div(rho (v~ - v)) / rho, is proportional to
// the velocity itself and turned the lattice-scale oscillation of b in sliding rows
// into 7 % velocity noise within 0.05 s of Womersley flow.
// p_b = factor rho0 c0^2 (Adami et al. use p_b = p0, PySPH rho0 c0^2).
// A run computes the same sum inside the momentum sweep (the fused term
// sph_fluid_transport of sph_fluid.cpp, one neighbour sweep fewer per step); this
// standalone term is the reference the fused one is tested against, bit for bit.
#include "neighbors/strip_sweep.hpp"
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
    // V^2 = (m / rho)^2 of every particle, once per step instead of once per pair.
    volume2_.resize(n);
    double* V2 = volume2_.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const double V = m[i] / rho[i];
      V2[i] = V * V;
    }
    // One half sweep (neighbors/strip_sweep.hpp), as sph_fluid_transport sums it: the
    // pair term (V_i^2 + V_j^2) F_ij r_ij is antisymmetric, walls from the fluid side.
    double* bx = ps.bx.data();
    double* by = ps.by.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) bx[i] = by[i] = 0.0;
    const NeighborList& nl = ctx.neighbors;
    if (!nl.fluid_pairs_in_rows()) fluid_rows_misuse("transport_velocity");
    sweep_strips(nl, [&](std::uint32_t i) {
      if (ps.phase[i] != Phase::fluid) return;
      const double Vi2 = V2[i];
      double bxi = 0, byi = 0;
      for_each_in_segment(ps, nl, i, nl.begin(i), nl.ahead_end(i), rc2, [&](std::uint32_t j, double dx, double dy, double r2) {
        const double F = k_.F(std::sqrt(r2));
        const double wF = (Vi2 + V2[j]) * F;  // (V_i^2 + V_j^2) grad_i W_ij = wF r_ij
        bxi -= wF * dx;
        byi -= wF * dy;
        bx[j] += wF * dx;
        by[j] += wF * dy;
      });
      for_each_in_segment(ps, nl, i, nl.ahead_end(i), nl.wall_end(i), rc2, [&](std::uint32_t j, double dx, double dy, double r2) {
        const double wF = (Vi2 + V2[j]) * k_.F(std::sqrt(r2));
        bxi -= wF * dx;
        byi -= wF * dy;
      });
      bx[i] += bxi;
      by[i] += byi;
    });
    scale_transport_sums(ps, pb_ * ctx.transport_scale);
  }

 private:
  Kernel k_;
  double pb_;                    // background pressure p_b [Pa]
  std::vector<double> volume2_;  // (m / rho)^2 per particle [m^4 per depth^2]
};

}  // namespace

void scale_transport_sums(ParticleSet& ps, double p_background) {
  const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (ps.phase[i] == Phase::fluid) {
      ps.bx[i] = p_background / ps.m[i] * ps.bx[i];
      ps.by[i] = p_background / ps.m[i] * ps.by[i];
    }
}

std::unique_ptr<PhysicsTerm> make_transport_velocity(const ResolvedScene& rs) {
  const double pb = rs.derived.transport_pressure;
  return with_kernel(rs.scene.numerics.kernel, rs.derived.support, [&](auto k) -> std::unique_ptr<PhysicsTerm> {
    return std::make_unique<TransportVelocity<decltype(k)>>(k, pb);
  });
}

}  // namespace dmhs
