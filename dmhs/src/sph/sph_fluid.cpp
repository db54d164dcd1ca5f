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
#include "neighbors/window_sweep.hpp"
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
    const std::size_t n = ps.size();
    const double* rho = ps.rho.data();
    const double* p = ps.p.data();
    const double* m = ps.m.data();
    // p / rho^2, V = m / rho and 2 mu / rho of every particle, once per step instead of
    // once per pair.
    // P lives in drho, dead during the force stage (the density stage sets it again
    // from zero before reading it); V and 2 mu / rho in the scratch shared with the
    // other terms.
    double* P = ps.drho.data();
    double* V = ctx.scratch_doubles(own_scratch_, 2 * n);
    double* visc = V + n;
    // (In the same pass the transport sums b start from zero.)
    double* bx = ps.bx.data();
    double* by = ps.by.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      P[i] = p[i] / (rho[i] * rho[i]);
      V[i] = m[i] / rho[i];
      visc[i] = 2.0 * mu_ / rho[i];
      if constexpr (Transport) bx[i] = by[i] = 0.0;
    }
    const NeighborList& nl = ctx.neighbors;
    if (nl.has_windows()) {
      // The octets' weights the density stage kept over these positions, if it did.
      if (ctx.window_weights && ctx.window_weights->fresh(nl)) window_sweep<true>(ps, nl, P, V, visc, ctx.window_weights);
      else window_sweep<false>(ps, nl, P, V, visc, nullptr);
    } else {
      rows_sweep(ps, nl, P, V, visc);
    }
    if constexpr (Transport) scale_transport_sums(ps, pb_ * ctx.transport_scale);
    if (moving_leaflets_) leaflet_copy_forces(ps, nl, P, V, visc);
  }

  FluidPairs fluid_pairs() const override { return FluidPairs::windows; }

 private:
  // One half sweep of the rows (neighbors/strip_sweep.hpp): each fluid-fluid pair
  // once, its pair term from both sides (pair_momenta: pair_momentum(i <- j) onto i and
  // pair_momentum(j <- i), the same operator with r_ji = -r_ij, u_ji = -u_ij and the
  // other particle's factors, onto j); the transport sum's pair term is antisymmetric.
  // Walls from the fluid side only.
  void rows_sweep(ParticleSet& ps, const NeighborList& nl, const double* P, const double* V, const double* visc) const {
    if (!nl.fluid_pairs_in_rows()) fluid_rows_misuse("sph_fluid");
    sweep_strips(nl, [&](std::uint32_t i) {
      if (ps.phase[i] != Phase::fluid) return;
      double axi = 0, ayi = 0, bxi = 0, byi = 0;
      add_row_pairs(ps, nl, i, nl.ahead_end(i), P, V, visc, axi, ayi, bxi, byi);
      add_wall_pairs(ps, nl, i, P, V, visc, axi, ayi, bxi, byi);
      ps.ax[i] += axi;
      ps.ay[i] += ayi;
      if constexpr (Transport) {
        ps.bx[i] += bxi;
        ps.by[i] += byi;
      }
    });
  }

  // The same out of line, for the window sweeps: their particles next to a cutting
  // leaflet (a thin band) would otherwise pay for it in the octet loop's code (15 % of
  // the benchmark channel's step, whose rows hold no such pairs).
  [[gnu::noinline]] void add_row_pairs_apart(ParticleSet& ps, const NeighborList& nl, std::uint32_t i, std::uint32_t last,
                                             const double* P, const double* V, const double* visc, double& axi,
                                             double& ayi, double& bxi, double& byi) const {
    add_row_pairs(ps, nl, i, last, P, V, visc, axi, ayi, bxi, byi);
  }
  // The fluid pairs of i's row [begin(i), last), from both sides (rows_sweep above): i's
  // sums into axi ... byi, j's straight into its arrays.
  void add_row_pairs(ParticleSet& ps, const NeighborList& nl, std::uint32_t i, std::uint32_t last, const double* P,
                     const double* V, const double* visc, double& axi, double& ayi, double& bxi, double& byi) const {
    const double rc2 = k_.rc * k_.rc;
    const double* ux = ps.ux.data();
    const double* uy = ps.uy.data();
    const double* m = ps.m.data();
    const double* Axx = ps.norm_xx.data();
    const double* Axy = ps.norm_xy.data();
    const double* Ayy = ps.norm_yy.data();
    double* ax = ps.ax.data();
    double* ay = ps.ay.data();
    double* bx = ps.bx.data();
    double* by = ps.by.data();
    const double uxi = ux[i], uyi = uy[i], mi = m[i], Vi = V[i];
    const double p_rho2_i = P[i], visc_i = visc[i], Vi2 = Vi * Vi;
    for_each_in_segment(ps, nl, i, nl.begin(i), last, rc2, [&](std::uint32_t j, double dx, double dy, double r2) {
      const double F0 = k_.F(std::sqrt(r2));
      if constexpr (Transport) {
        const double wF = (Vi2 + V[j] * V[j]) * F0;  // (V_i^2 + V_j^2) grad_i W_ij = wF r_ij
        bxi -= wF * dx;
        byi -= wF * dy;
        bx[j] += wF * dx;
        by[j] += wF * dy;
      }
      NormalisedPair F{F0, F0};
      if constexpr (Normalize) F = normalised_pair(F0, Axx, Axy, Ayy, i, j, dx, dy, r2);
      const double dux = uxi - ux[j], duy = uyi - uy[j];
      const auto f = pair_momenta(F.Fp, F.Fv, dx, dy, p_rho2_i, P[j], mi, m[j], visc_i, visc[j], Vi, V[j], dux, duy);
      axi += f.i.ax;
      ayi += f.i.ay;
      ax[j] += f.j.ax;
      ay[j] += f.j.ay;
    });
  }

  // The same pair terms through the fluid windows (neighbors/window_sweep.hpp), eight
  // candidates at a time: the lanes' sums for particle i, the j sides written back
  // lane by lane; the pairs a particle next to a cutting leaflet keeps in its row and
  // the walls from the rows, as there. With Kept the octets' weights F0 and lane masks
  // are the density stage's (neighbors/window_weights.hpp: the same values bit for bit):
  // an octet without a pair is skipped before its positions are loaded, the others
  // need no square root and no kernel.
  template <bool Kept>
  void window_sweep(ParticleSet& ps, const NeighborList& nl, const double* P, const double* V, const double* visc,
                    const WindowWeights* kept) const {
    using simd::D8;
    using simd::Mask8;
    const double rc2 = k_.rc * k_.rc;
    sweep_strips(nl, [&](std::uint32_t i) {
      if (ps.phase[i] != Phase::fluid) return;
      // Local copies of everything the octet loop reads (the kernel, the arrays): the
      // j-side stores could otherwise alias what the closure holds, and every octet
      // would load them again.
      const Kernel k = k_;
      const double* const uxp = ps.ux.data();
      const double* const uyp = ps.uy.data();
      const double* const mp = ps.m.data();
      const double* const Pp = P;
      const double* const Vp = V;
      const double* const viscp = visc;
      const double* const Axxp = ps.norm_xx.data();
      const double* const Axyp = ps.norm_xy.data();
      const double* const Ayyp = ps.norm_yy.data();
      double* const axp = ps.ax.data();
      double* const ayp = ps.ay.data();
      double* const bxp = ps.bx.data();
      double* const byp = ps.by.data();
      const D8 ux_i(uxp[i]), uy_i(uyp[i]), m_i(mp[i]), V_i(V[i]), P_i(P[i]), visc_i(visc[i]), V2_i(V[i] * V[i]);
      const D8 Axx_i(Axxp[i]), Axy_i(Axyp[i]), Ayy_i(Ayyp[i]);
      D8 axi, ayi, bxi, byi;
      const WindowOctets win(ps, nl, i, rc2);
      std::uint32_t o = Kept ? kept->first_octet(i) : 0;  // (the octet's place in `kept`)
      for (int w = 0; w < 2; ++w)
        for (std::uint32_t j = win.first(w); j < win.last(w); j += 8, ++o) {
          Mask8 in;
          D8 dx, dy, r2, F0;
          if constexpr (Kept) {
            in = kept->mask(o);
            if (!in) continue;
            win.offsets(j, win.last(w), dx, dy, r2);
            F0 = simd::load(kept->weights(o));
          } else {
            if (!win.octet(j, win.last(w), in, dx, dy, r2)) continue;
            F0 = simd::keep(in, k.F_of(simd::sqrt(r2)));
          }
          const D8 V_j = simd::load(in, Vp + j);
          if constexpr (Transport) {
            const D8 wF = (V2_i + V_j * V_j) * F0;
            bxi = bxi - wF * dx;
            byi = byi - wF * dy;
            simd::add_to(in, bxp + j, wF * dx);
            simd::add_to(in, byp + j, wF * dy);
          }
          D8 Fp = F0, Fv = F0;
          if constexpr (Normalize) {
            const D8 sxx = Axx_i + simd::load(in, Axxp + j), syy = Ayy_i + simd::load(in, Ayyp + j);
            Fp = F0 * pair_scalar_normalisation(sxx, syy);
            // (r2 of the lanes outside the pairs can be anything, zero included)
            Fv = F0 * pair_normalisation(sxx, Axy_i + simd::load(in, Axyp + j), syy, dx, dy, simd::select(in, r2, D8(1.0)));
          }
          const D8 dux = ux_i - simd::load(in, uxp + j), duy = uy_i - simd::load(in, uyp + j);
          const D8 P_j = simd::load(in, Pp + j), m_j = simd::load(in, mp + j), visc_j = simd::load(in, viscp + j);
          const auto f = pair_momenta(Fp, Fv, dx, dy, P_i, P_j, m_i, m_j, visc_i, visc_j, V_i, V_j, dux, duy);
          axi = axi + f.i.ax;
          ayi = ayi + f.i.ay;
          simd::add_to(in, axp + j, f.j.ax);
          simd::add_to(in, ayp + j, f.j.ay);
        }
      double ax_i = simd::sum(axi), ay_i = simd::sum(ayi), bx_i = simd::sum(bxi), by_i = simd::sum(byi);
      if (nl.window_row_end(i) != nl.begin(i))  // (a leaflet cuts i's pairs: they are in its row)
        add_row_pairs_apart(ps, nl, i, nl.window_row_end(i), P, V, visc, ax_i, ay_i, bx_i, by_i);
      if (nl.wall_end(i) != nl.ahead_end(i)) add_wall_pairs(ps, nl, i, P, V, visc, ax_i, ay_i, bx_i, by_i);  // (most have none)
      axp[i] += ax_i;
      ayp[i] += ay_i;
      if constexpr (Transport) {
        bxp[i] += bx_i;
        byp[i] += by_i;
      }
    });
  }

  // The wall neighbours of fluid particle i (its row's wall segment), summed into its
  // a_i (and b_i) from the fluid side only.
  void add_wall_pairs(const ParticleSet& ps, const NeighborList& nl, std::uint32_t i, const double* P, const double* V,
                      const double* visc, double& axi, double& ayi, double& bxi, double& byi) const {
    const double rc2 = k_.rc * k_.rc;
    const double* ux = ps.ux.data();
    const double* uy = ps.uy.data();
    const double* m = ps.m.data();
    const double Vi2 = V[i] * V[i];
    for_each_in_segment(ps, nl, i, nl.ahead_end(i), nl.wall_end(i), rc2, [&](std::uint32_t j, double dx, double dy, double r2) {
      const double F0 = k_.F(std::sqrt(r2));
      if constexpr (Transport) {
        const double wF = (Vi2 + V[j] * V[j]) * F0;
        bxi -= wF * dx;
        byi -= wF * dy;
      }
      NormalisedPair F{F0, F0};
      if constexpr (Normalize) F = normalised_pair(F0, ps.norm_xx.data(), ps.norm_xy.data(), ps.norm_yy.data(), i, j, dx, dy, r2);
      const auto a = pair_momentum(F.Fp, F.Fv, dx, dy, P[i], P[j], m[j], visc[i], V[j], ux[i] - ux[j], uy[i] - uy[j]);
      axi += a.ax;
      ayi += a.ay;
    });
  }
  // The fluid's force on every leaflet copy (see the header).
  void leaflet_copy_forces(ParticleSet& ps, const NeighborList& nl, const double* P, const double* V,
                           const double* visc) const {
    const double rc2 = k_.rc * k_.rc;
    const std::vector<std::uint32_t>& walls = nl.wall_particles();  // (the copies are among them)
    const std::size_t n = walls.size();
    const double* ux = ps.ux.data();
    const double* uy = ps.uy.data();
    const double* m = ps.m.data();
    const double* Axx = ps.norm_xx.data();
    const double* Axy = ps.norm_xy.data();
    const double* Ayy = ps.norm_yy.data();
#pragma omp parallel for schedule(static, 256)
    for (std::size_t r = 0; r < n; ++r) {
      const std::size_t w = walls[r];
      if (ps.face(w) == 0.0) continue;
      const double p_rho2_w = P[w];
      double fx = 0, fy = 0;
      for_each_in_support(ps, nl, w, rc2, [&](std::uint32_t f, double dx, double dy, double r2) {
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
