// Momentum exchange of weakly compressible SPH between fluid particles and with
// wall particles: symmetric pressure gradient and Morris viscosity (pair_momentum).
// With gradient normalisation every pair term is divided by the pair's mean kernel
// second moment (C_i + C_j)/2 (see density_terms.cpp): this makes the Laplacian and
// the gradient exact for quadratic / linear fields on a full lattice (the plain
// operators are off by C0 - 1, -2.6 % for Wendland C2 at 2.6 dx) and, being
// symmetric in i and j, keeps momentum exactly conserved.
//
// With flexible leaflets the term also gives every leaflet copy the fluid's force on
// it, evaluated from the copy's side with the same pair term and the same operands
// (so each pair's two forces are exact opposites), stored as an acceleration
//   a_w = -(1/m_w) sum_f m_f a_{f<-w}
// in the copy's ax, ay (membrane/leaflet_coupling.hpp sums m_w a_w onto the beads).
#include "neighbors/pair_visitor.hpp"
#include "sph/pair_momentum.hpp"
#include "sph/terms.hpp"
#include "sph/with_kernel.hpp"

namespace dmhs {

namespace {

template <class Kernel>
class SphFluid final : public PhysicsTerm {
 public:
  SphFluid(Kernel k, double mu, bool normalize, bool moving_leaflets)
      : k_(k), mu_(mu), normalize_(normalize), moving_leaflets_(moving_leaflets) {}
  std::string name() const override { return "sph_fluid"; }

  void apply(ParticleSet& ps, const StepContext& ctx) override {
    const double rc2 = k_.rc * k_.rc;
    const std::size_t n = ps.size();
    const double* ux = ps.ux.data();
    const double* uy = ps.uy.data();
    const double* rho = ps.rho.data();
    const double* p = ps.p.data();
    const double* m = ps.m.data();
    const double* C = ps.moment.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (ps.phase[i] != Phase::fluid) continue;
      const double rhoi = rho[i];
      const double p_rho2_i = p[i] / (rhoi * rhoi);
      double ax = 0, ay = 0;
      for_each_in_support(ps, ctx.neighbors, i, rc2, [&](std::uint32_t j, double dx, double dy, double r2) {
        const double F0 = k_.F(std::sqrt(r2));
        const double F = normalize_ ? 2.0 * F0 / (C[i] + C[j]) : F0;
        const double rhoj = rho[j];
        const auto a = pair_momentum(F, dx, dy, p_rho2_i, p[j] / (rhoj * rhoj), m[j], rhoi, rhoj, ux[i] - ux[j],
                                     uy[i] - uy[j], mu_);
        ax += a.ax;
        ay += a.ay;
      });
      ps.ax[i] += ax;
      ps.ay[i] += ay;
    }
    if (!moving_leaflets_) return;
#pragma omp parallel for schedule(static)
    for (std::size_t w = 0; w < n; ++w) {
      if (ps.phase[w] != Phase::wall || ps.face[w] == 0.0) continue;
      const double rhow = rho[w], p_rho2_w = p[w] / (rhow * rhow);
      double fx = 0, fy = 0;
      for_each_in_support(ps, ctx.neighbors, w, rc2, [&](std::uint32_t f, double dx, double dy, double r2) {
        // The fluid particle's pair term with the copy, as the fluid loop computes it
        // (r_f - r_w = -(dx, dy)).
        const double F0 = k_.F(std::sqrt(r2));
        const double F = normalize_ ? 2.0 * F0 / (C[f] + C[w]) : F0;
        const double rhof = rho[f];
        const auto a = pair_momentum(F, -dx, -dy, p[f] / (rhof * rhof), p_rho2_w, m[w], rhof, rhow, ux[f] - ux[w],
                                     uy[f] - uy[w], mu_);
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
  bool normalize_;
  bool moving_leaflets_;
};

}  // namespace

std::unique_ptr<PhysicsTerm> make_sph_fluid(const ResolvedScene& rs) {
  return with_kernel(rs.scene.numerics.kernel, rs.derived.support, [&](auto k) -> std::unique_ptr<PhysicsTerm> {
    return std::make_unique<SphFluid<decltype(k)>>(
        k, rs.scene.fluid.viscosity, rs.scene.numerics.gradient_normalization,
        rs.scene.membrane.model == MembraneModel::mass_spring);
  });
}

}  // namespace dmhs
