// Density and pressure of the fluid: optional summation density
//   rho_i = sum_j m_j W_ij  (including the particle itself and wall particles),
// and the Tait equation of state p_i = p(rho_i).
#include "sph/tait_eos.hpp"
#include "sph/terms.hpp"
#include "sph/with_kernel.hpp"

namespace dmhs {

TaitEos eos_of(const ResolvedScene& rs);

namespace {

template <class Kernel>
class SummationDensity final : public PhysicsTerm {
 public:
  explicit SummationDensity(Kernel k) : k_(k) {}
  std::string name() const override { return "summation_density"; }
  void apply(ParticleSet& ps, const StepContext& ctx) override {
    const auto& nl = ctx.neighbors;
    const auto& nbr = nl.neighbors();
    const double L = nl.length(), halfL = 0.5 * L;
    const double rc2 = k_.rc * k_.rc, w0 = k_.W(0.0);
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (ps.phase[i] != Phase::fluid) continue;
      double s = ps.m[i] * w0;
      for (std::uint32_t k = nl.begin(i); k < nl.end(i); ++k) {
        const std::uint32_t j = nbr[k];
        double dx = ps.x[i] - ps.x[j];
        if (dx > halfL) dx -= L;
        else if (dx < -halfL) dx += L;
        const double dy = ps.y[i] - ps.y[j];
        const double r2 = dx * dx + dy * dy;
        if (r2 < rc2) s += ps.m[j] * k_.W(std::sqrt(r2));
      }
      ps.rho[i] = s;
    }
  }

 private:
  Kernel k_;
};

class TaitEosTerm final : public PhysicsTerm {
 public:
  explicit TaitEosTerm(TaitEos eos) : eos_(eos) {}
  std::string name() const override { return "tait_eos"; }
  void apply(ParticleSet& ps, const StepContext&) override {
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (ps.phase[i] == Phase::fluid) ps.p[i] = eos_.pressure(ps.rho[i]);
  }

 private:
  TaitEos eos_;
};

class BodyForce final : public PhysicsTerm {
 public:
  std::string name() const override { return "body_force"; }
  void apply(ParticleSet& ps, const StepContext& ctx) override {
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (ps.phase[i] == Phase::fluid) {
        ps.ax[i] += ctx.gx;
        ps.ay[i] += ctx.gy;
      }
  }
};

}  // namespace

std::unique_ptr<PhysicsTerm> make_summation_density(const ResolvedScene& rs) {
  return with_kernel(rs.scene.numerics.kernel, rs.derived.support, [](auto k) -> std::unique_ptr<PhysicsTerm> {
    return std::make_unique<SummationDensity<decltype(k)>>(k);
  });
}
std::unique_ptr<PhysicsTerm> make_tait_eos(const ResolvedScene& rs) { return std::make_unique<TaitEosTerm>(eos_of(rs)); }
std::unique_ptr<PhysicsTerm> make_body_force(const ResolvedScene&) { return std::make_unique<BodyForce>(); }

}  // namespace dmhs
