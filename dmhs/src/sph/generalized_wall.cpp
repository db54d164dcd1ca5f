// Generalized wall boundary condition of Adami, Hu & Adams (JCP 231, 2012).
// For every wall particle w, from its fluid neighbours f:
//   p_w = [ sum_f p_f W_wf + (g - a_w) . sum_f rho_f (r_w - r_f) W_wf ] / sum_f W_wf   (eq. 27)
//   rho_w = EOS^{-1}(p_w)
//   u_w  = 2 v_w - sum_f v_f W_wf / sum_f W_wf   (ghost velocity for no-slip, eq. 22-23)
// The continuity equation sees the wall's own velocity v_w (zero for fixed walls).
#include "sph/tait_eos.hpp"
#include "sph/terms.hpp"
#include "sph/with_kernel.hpp"

namespace dmhs {

namespace {

template <class Kernel>
class GeneralizedWall final : public PhysicsTerm {
 public:
  GeneralizedWall(Kernel k, TaitEos eos) : k_(k), eos_(eos) {}
  std::string name() const override { return "generalized_wall"; }

  void apply(ParticleSet& ps, const StepContext& ctx) override {
    const auto& nl = ctx.neighbors;
    const auto& nbr = nl.neighbors();
    const double L = nl.length(), halfL = 0.5 * L;
    const double rc2 = k_.rc * k_.rc;
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
    for (std::size_t w = 0; w < n; ++w) {
      if (ps.phase[w] != Phase::wall) continue;
      double sw = 0, sp = 0, svx = 0, svy = 0, srx = 0, sry = 0;
      for (std::uint32_t k = nl.begin(w); k < nl.end(w); ++k) {
        const std::uint32_t f = nbr[k];
        double dx = ps.x[w] - ps.x[f];
        if (dx > halfL) dx -= L;
        else if (dx < -halfL) dx += L;
        const double dy = ps.y[w] - ps.y[f];
        const double r2 = dx * dx + dy * dy;
        if (r2 >= rc2) continue;
        const double W = k_.W(std::sqrt(r2));
        sw += W;
        sp += ps.p[f] * W;
        svx += ps.ux[f] * W;
        svy += ps.uy[f] * W;
        srx += ps.rho[f] * dx * W;
        sry += ps.rho[f] * dy * W;
      }
      // Fixed walls: v_w = a_w = 0.
      if (sw > 0) {
        ps.p[w] = (sp + ctx.gx * srx + ctx.gy * sry) / sw;
        ps.ux[w] = -svx / sw;
        ps.uy[w] = -svy / sw;
      } else {
        ps.p[w] = eos_.p_background;
        ps.ux[w] = ps.uy[w] = 0.0;
      }
      ps.rho[w] = eos_.density(ps.p[w]);
      ps.wx[w] = ps.wy[w] = 0.0;
    }
  }

 private:
  Kernel k_;
  TaitEos eos_;
};

}  // namespace

TaitEos eos_of(const ResolvedScene& rs) {
  return {rs.scene.fluid.density, rs.derived.eos_B, rs.scene.numerics.eos_exponent,
          rs.scene.numerics.background_pressure};
}

std::unique_ptr<PhysicsTerm> make_generalized_wall(const ResolvedScene& rs) {
  return with_kernel(rs.scene.numerics.kernel, rs.derived.support, [&](auto k) -> std::unique_ptr<PhysicsTerm> {
    return std::make_unique<GeneralizedWall<decltype(k)>>(k, eos_of(rs));
  });
}

}  // namespace dmhs
