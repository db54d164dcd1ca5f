// Momentum exchange of weakly compressible SPH between fluid particles and with
// wall particles: symmetric pressure gradient and Morris viscosity (pair_momentum).
// With gradient normalisation the viscous pair term is weighted by the pair's tensor
// normalisation phi_ij = e . (A_i + A_j)/2 . e (sph/moment_tensor.hpp, A measured in
// density_terms.cpp), which makes the Laplacian exact for quadratic fields on any
// complete support, the sheared arrangements of sliding particle rows included; the
// pressure gradient keeps the scalar normalisation (s_i + s_j)/2, s = tr(A)/2, of its
// conjugate, the continuity equation (exact for linear fields on the lattice; the
// plain operators are off by C0 - 1 there, -2.6 % for Wendland C2 at 2.6 dx). Both
// weights are symmetric in i and j, so momentum stays exactly conserved.
//
// With flexible leaflets the term also gives every leaflet copy the fluid's force on
// it, evaluated from the copy's side with the same pair term and the same operands
// (so each pair's two forces are exact opposites), stored as an acceleration
//   a_w = -(1/m_w) sum_f m_f a_{f<-w}
// in the copy's ax, ay (membrane/leaflet_coupling.hpp sums m_w a_w onto the beads).
#include "neighbors/pair_visitor.hpp"
#include "neighbors/strip_sweep.hpp"
#include "sph/moment_tensor.hpp"
#include "sph/pair_momentum.hpp"
#include "sph/terms.hpp"
#include "sph/with_kernel.hpp"

namespace dmhs {

namespace {

// Normalize (the scene's gradient normalisation) is fixed at set-up, so the plain
// operator's pair loop has no branch and no division by the moments. Transport fuses
// the transport-velocity term (transport_velocity.cpp) into the same pass: its
// background-pressure acceleration
//   b_i = -(p_b / m_i) sum_j (V_i^2 + V_j^2) F_ij r_ij
// runs over the same pairs with the same un-normalised F_ij, so one neighbour sweep
// (sqrt and kernel per pair) serves both; b comes out bit for bit as the separate
// term computes it (unit test), and a step needs one sweep fewer.
template <class Kernel, bool Normalize, bool Transport>
class SphFluid final : public PhysicsTerm {
 public:
  SphFluid(Kernel k, double mu, bool moving_leaflets, double p_background)
      : k_(k), mu_(mu), moving_leaflets_(moving_leaflets), pb_(p_background) {}
  std::string name() const override { return Transport ? "sph_fluid_transport" : "sph_fluid"; }

  void apply(ParticleSet& ps, const StepContext& ctx) override {
    const double rc2 = k_.rc * k_.rc;
    const std::size_t n = ps.size();
    const double* ux = ps.ux.data();
    const double* uy = ps.uy.data();
    const double* rho = ps.rho.data();
    const double* p = ps.p.data();
    const double* m = ps.m.data();
    const double* Axx = ps.norm_xx.data();
    const double* Axy = ps.norm_xy.data();
    const double* Ayy = ps.norm_yy.data();
    // p / rho^2, V = m / rho and 2 mu / rho of every particle, once per step instead of
    // once per pair.
    // P lives in drho, dead during the force stage (the density stage sets it again
    // from zero before reading it); V and 2 mu / rho in the scratch shared with the
    // other terms.
    double* P = ps.drho.data();
    double* V = ctx.scratch_doubles(own_scratch_, 2 * n);
    double* visc = V + n;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      P[i] = p[i] / (rho[i] * rho[i]);
      V[i] = m[i] / rho[i];
      visc[i] = 2.0 * mu_ / rho[i];
    }
    double* ax = ps.ax.data();
    double* ay = ps.ay.data();
    double* bx = ps.bx.data();
    double* by = ps.by.data();
    if constexpr (Transport) {
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) bx[i] = by[i] = 0.0;
    }
    const NeighborList& nl = ctx.neighbors;
    // One half sweep (neighbors/strip_sweep.hpp): each fluid-fluid pair once, its
    // pair term from both sides, pair_momentum(i <- j) onto i and pair_momentum(j <- i)
    // (the same operator with r_ji = -r_ij, u_ji = -u_ij and the other particle's
    // factors) onto j; the transport sum's pair term is antisymmetric. Walls from the
    // fluid side only.
    sweep_strips(nl, [&](std::uint32_t i) {
      if (ps.phase[i] != Phase::fluid) return;
      const double uxi = ux[i], uyi = uy[i], mi = m[i], Vi = V[i];
      const double p_rho2_i = P[i], visc_i = visc[i], Vi2 = Vi * Vi;
      double axi = 0, ayi = 0, bxi = 0, byi = 0;
      // F0 = F(r_ij) of the pair; with Transport it also adds the pair's transport term
      // to b_i and returns its weight wF (j gets +wF r_ij), else 0.
      auto kernel_and_transport = [&](std::uint32_t j, double dx, double dy, double r2, double& F0) {
        F0 = k_.F(std::sqrt(r2));
        if constexpr (Transport) {
          const double wF = (Vi2 + V[j] * V[j]) * F0;  // (V_i^2 + V_j^2) grad_i W_ij = wF r_ij
          bxi -= wF * dx;
          byi -= wF * dy;
          return wF;
        }
        return 0.0;
      };
      for_each_in_segment(ps, nl, i, nl.begin(i), nl.ahead_end(i), rc2,
                          [&](std::uint32_t j, double dx, double dy, double r2) {
                            double F0;
                            const double wF = kernel_and_transport(j, dx, dy, r2, F0);
                            if constexpr (Transport) {
                              bx[j] += wF * dx;
                              by[j] += wF * dy;
                            }
                            NormalisedPair F{F0, F0};
                            if constexpr (Normalize) F = normalised_pair(F0, Axx, Axy, Ayy, i, j, dx, dy, r2);
                            const double dux = uxi - ux[j], duy = uyi - uy[j];
                            const auto a = pair_momentum(F.Fp, F.Fv, dx, dy, p_rho2_i, P[j], m[j], visc_i, V[j], dux, duy);
                            const auto b = pair_momentum(F.Fp, F.Fv, -dx, -dy, P[j], p_rho2_i, mi, visc[j], Vi, -dux, -duy);
                            axi += a.ax;
                            ayi += a.ay;
                            ax[j] += b.ax;
                            ay[j] += b.ay;
                          });
      for_each_in_segment(ps, nl, i, nl.ahead_end(i), nl.wall_end(i), rc2,
                          [&](std::uint32_t j, double dx, double dy, double r2) {
                            double F0;
                            kernel_and_transport(j, dx, dy, r2, F0);
                            NormalisedPair F{F0, F0};
                            if constexpr (Normalize) F = normalised_pair(F0, Axx, Axy, Ayy, i, j, dx, dy, r2);
                            const auto a = pair_momentum(F.Fp, F.Fv, dx, dy, p_rho2_i, P[j], m[j], visc_i, V[j], uxi - ux[j],
                                                         uyi - uy[j]);
                            axi += a.ax;
                            ayi += a.ay;
                          });
      ax[i] += axi;
      ay[i] += ayi;
      if constexpr (Transport) {
        bx[i] += bxi;
        by[i] += byi;
      }
    });
    if constexpr (Transport) {
      // b_i = -(p_b / m_i) sum_j (V_i^2 + V_j^2) F_ij r_ij, the sum complete now.
      const double pb = pb_ * ctx.transport_scale;
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        if (ps.phase[i] == Phase::fluid) {
          bx[i] = pb / m[i] * bx[i];
          by[i] = pb / m[i] * by[i];
        }
    }
    if (!moving_leaflets_) return;
#pragma omp parallel for schedule(static)
    for (std::size_t w = 0; w < n; ++w) {
      if (ps.phase[w] != Phase::wall || ps.face(w) == 0.0) continue;
      const double p_rho2_w = P[w];
      double fx = 0, fy = 0;
      for_each_in_support(ps, ctx.neighbors, w, rc2, [&](std::uint32_t f, double dx, double dy, double r2) {
        // The fluid particle's pair term with the copy, as the fluid loop computes it
        // (r_f - r_w = -(dx, dy)).
        const double F0 = k_.F(std::sqrt(r2));
        NormalisedPair F{F0, F0};
        if constexpr (Normalize) F = normalised_pair(F0, Axx, Axy, Ayy, f, w, -dx, -dy, r2);
        const auto a = pair_momentum(F.Fp, F.Fv, -dx, -dy, P[f], p_rho2_w, m[w], visc[f], V[w], ux[f] - ux[w],
                                     uy[f] - uy[w]);
        fx -= m[f] * a.ax;
        fy -= m[f] * a.ay;
      });
      ps.ax[w] = fx / m[w];
      ps.ay[w] = fy / m[w];
    }
  }

 private:
  Kernel k_;
  double mu_;
  bool moving_leaflets_;
  double pb_;                   // transport-velocity background pressure p_b [Pa] (Transport only)
  StepScratch own_scratch_;  // used when the step has no shared scratch: V = m / rho [m^2 per depth], 2 mu / rho [m^2/s]
                             // (P = p / rho^2 [m^5 kg^-1 s^-2] is kept in drho)
};

std::unique_ptr<PhysicsTerm> sph_fluid(const ResolvedScene& rs, bool transport) {
  return with_kernel(rs.scene.numerics.kernel, rs.derived.support, [&](auto k) -> std::unique_ptr<PhysicsTerm> {
    return with_flag(rs.scene.numerics.gradient_normalization, [&](auto normalize) -> std::unique_ptr<PhysicsTerm> {
      return with_flag(transport, [&](auto fused) -> std::unique_ptr<PhysicsTerm> {
        return std::make_unique<SphFluid<decltype(k), decltype(normalize)::value, decltype(fused)::value>>(
            k, rs.scene.fluid.viscosity, rs.scene.membrane.model == MembraneModel::mass_spring,
            rs.derived.transport_pressure);
      });
    });
  });
}

}  // namespace

std::unique_ptr<PhysicsTerm> make_sph_fluid(const ResolvedScene& rs) { return sph_fluid(rs, false); }
std::unique_ptr<PhysicsTerm> make_sph_fluid_transport(const ResolvedScene& rs) { return sph_fluid(rs, true); }

}  // namespace dmhs
