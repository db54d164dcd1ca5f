// Generalized wall boundary condition of Adami, Hu & Adams (JCP 231, 2012).
// For every wall particle w, from its fluid neighbours f:
//   p_w = [ sum_f p_f W_wf + (g - a_w) . sum_f rho_f (r_w - r_f) W_wf ] / sum_f W_wf   (eq. 27)
//   rho_w = EOS^{-1}(p_w)
//   u_w  = 2 v_w - sum_f v_f W_wf / sum_f W_wf   (ghost velocity for no-slip, eq. 22-23)
// The continuity equation sees the wall's own velocity v_w (zero for fixed walls).
//
// The Shepard extrapolation of u_w is only first-order: a wall particle at depth d_w
// gets minus the fluid velocity at the mean distance of its fluid neighbours, not at
// +d_w. In a Stokes layer only a few particles thick this overestimates the near-wall
// velocity by tens of per cent. wall_velocity = "quadratic" instead extends the
// velocity into the wall as the Taylor series that satisfies no-slip, with n the
// distance from the wall surface (negative inside the wall):
//   u(n) = A n + B n^2,
//   B = -g_t / (2 nu)       (momentum balance at a wall at rest: nu u_nn = -g_t; the
//                            tangential pressure gradient is not included),
//   A = sum_f W_wf n_f (u_f - B n_f^2) / sum_f W_wf n_f^2   over fluid neighbours with n_f > 0
//       (kernel-weighted least squares of u_f - B n_f^2 = A n_f: a particle that comes
//       close to the wall has little weight, so its velocity noise is not amplified by
//       1/n_f -- dividing by n_f made the near-wall layer unstable),
//   u_w = u(-d_w) = -A d_w + B d_w^2.
// It is exact for the parabolic near-wall profiles of Poiseuille and Womersley flow.
// Wall particles without a single wall normal (leaflets, with fluid on both sides;
// marked by a negative depth) keep the Shepard extrapolation.
//
// Moving walls (flexible leaflets' copies, membrane/leaflet_coupling.hpp) carry their
// velocity v_w in vx, vy and their acceleration a_w in bx, by (both zero for fixed
// walls). The extension is then made in the wall's frame: u(n) = v_w + A n + B n^2,
// with the fit on u_f - v_w and B = -(g - a_w)_t / (2 nu), and u_w = v_w + u(-d_w).
#include <ranges>

#include "core/thread_share.hpp"
#include "neighbors/pair_visitor.hpp"
#include "sph/tait_eos.hpp"
#include "sph/terms.hpp"
#include "sph/with_kernel.hpp"

namespace dmhs {

namespace {

template <class Kernel>
class GeneralizedWall final : public PhysicsTerm {
 public:
  GeneralizedWall(Kernel k, TaitEos eos, bool quadratic, double nu, double dx)
      : k_(k), eos_(eos), quadratic_(quadratic), nu_(nu), n_min2_(0.01 * dx * dx) {}
  std::string name() const override { return "generalized_wall"; }
  FluidPairs fluid_pairs() const override { return FluidPairs::none; }  // the walls' rows only

  void apply(ParticleSet& ps, const StepContext& ctx) override {
    const double rc2 = k_.rc * k_.rc;
    // The wall particles in equal contiguous shares of the threads (they are not spread
    // evenly over the index range: the valve's walls and leaflets crowd some columns,
    // and halves of the range gave the first thread 1.7 times the second's work).
    const std::vector<std::uint32_t>& walls = ctx.neighbors.wall_particles();
#pragma omp parallel
    for (const ThreadShare share = thread_share(walls.size()); std::size_t k : std::views::iota(share.begin, share.end)) {
      const std::size_t w = walls[k];
      double sw = 0, sp = 0, svx = 0, svy = 0, srx = 0, sry = 0;
      // Quadratic extension: wall normal, depth, B = -g_t / (2 nu), and the A sums.
      const double nx = ps.wall_nx(w), ny = ps.wall_ny(w), depth = ps.wall_depth(w);
      const double vwx = ps.vx[w], vwy = ps.vy[w];                    // wall velocity
      const double gx = ctx.gx - ps.bx[w], gy = ctx.gy - ps.by[w];    // g - a_w
      const double gn = gx * nx + gy * ny;
      const double Bx = -(gx - gn * nx) / (2.0 * nu_), By = -(gy - gn * ny) / (2.0 * nu_);
      double swa = 0, sax = 0, say = 0;
      for_each_in_support(ps, ctx.neighbors, w, rc2, [&](std::uint32_t f, double dx, double dy, double r2) {
        const double W = k_.W(std::sqrt(r2));
        sw += W;
        sp += ps.p[f] * W;
        svx += ps.ux[f] * W;
        svy += ps.uy[f] * W;
        srx += ps.rho[f] * dx * W;
        sry += ps.rho[f] * dy * W;
        const double nf = -(dx * nx + dy * ny) - depth;  // distance of f from the wall surface
        if (quadratic_ && depth >= 0 && nf > 0) {
          swa += W * nf * nf;
          sax += W * nf * (ps.ux[f] - vwx - Bx * nf * nf);
          say += W * nf * (ps.uy[f] - vwy - By * nf * nf);
        }
      });
      if (sw > 0) {
        ps.p[w] = (sp + gx * srx + gy * sry) / sw;
        if (quadratic_ && depth >= 0 && swa > n_min2_ * sw) {
          ps.ux[w] = vwx + (-sax / swa * depth + Bx * depth * depth);
          ps.uy[w] = vwy + (-say / swa * depth + By * depth * depth);
        } else {
          ps.ux[w] = 2.0 * vwx - svx / sw;
          ps.uy[w] = 2.0 * vwy - svy / sw;
        }
      } else {
        ps.p[w] = eos_.p_background;
        ps.ux[w] = vwx;
        ps.uy[w] = vwy;
      }
      ps.rho[w] = eos_.density(ps.p[w]);
      const std::size_t s = static_cast<std::size_t>(ps.wall_slot[w]);  // every wall has its slot
      ps.wall.wx[s] = vwx;
      ps.wall.wy[s] = vwy;
    }
  }

 private:
  Kernel k_;
  TaitEos eos_;
  bool quadratic_;
  double nu_;     // kinematic viscosity [m^2/s]
  double n_min2_;  // fit only when the weighted mean n_f^2 exceeds this [m^2]
};

}  // namespace

TaitEos eos_of(const ResolvedScene& rs) {
  return {rs.scene.fluid.density, rs.derived.eos_B, rs.scene.numerics.eos_exponent,
          rs.derived.background_pressure};
}

std::unique_ptr<PhysicsTerm> make_generalized_wall(const ResolvedScene& rs) {
  return with_kernel(rs.scene.numerics.kernel, rs.derived.support, [&](auto k) -> std::unique_ptr<PhysicsTerm> {
    return std::make_unique<GeneralizedWall<decltype(k)>>(
        k, eos_of(rs), rs.scene.numerics.wall_velocity == WallVelocity::quadratic, rs.derived.nu, rs.derived.dx);
  });
}

}  // namespace dmhs
