// Momentum exchange of weakly compressible SPH between fluid particles and with
// wall particles: symmetric pressure gradient and Morris viscosity (pair_momentum).
// With gradient normalisation every pair term is divided by the pair's mean kernel
// second moment (C_i + C_j)/2 (see density_terms.cpp): this makes the Laplacian and
// the gradient exact for quadratic / linear fields on a full lattice (the plain
// operators are off by C0 - 1, -2.6 % for Wendland C2 at 2.6 dx) and, being
// symmetric in i and j, keeps momentum exactly conserved.
#include "neighbors/pair_visitor.hpp"
#include "sph/pair_momentum.hpp"
#include "sph/terms.hpp"
#include "sph/with_kernel.hpp"

namespace dmhs {

namespace {

template <class Kernel>
class SphFluid final : public PhysicsTerm {
 public:
  SphFluid(Kernel k, double mu, bool normalize) : k_(k), mu_(mu), normalize_(normalize) {}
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
  }

 private:
  Kernel k_;
  double mu_;
  bool normalize_;
};

}  // namespace

std::unique_ptr<PhysicsTerm> make_sph_fluid(const ResolvedScene& rs) {
  return with_kernel(rs.scene.numerics.kernel, rs.derived.support, [&](auto k) -> std::unique_ptr<PhysicsTerm> {
    return std::make_unique<SphFluid<decltype(k)>>(k, rs.scene.fluid.viscosity,
                                                   rs.scene.numerics.gradient_normalization);
  });
}

}  // namespace dmhs
