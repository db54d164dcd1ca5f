// Volume hold: the level of the continuity density tied to the area the fluid fills.
//
// The fluid's particles fill a fixed area A (a closed periodic domain; the leaflets
// bend without changing their own area) at rho0 (m = rho0 dx^2 on a lattice of
// spacing dx; a start from a snapshot keeps that mass), so
//     sum_i m_i / rho_i = A = M / rho0,   M = sum_i m_i.
// Continuity density does not keep this: rho_i changes by the discrete divergence
// sum_j m_j (w_i - w_j) . grad W_ij, whose sum over a disordered, sheared particle set
// does not vanish, and the level drifts (scene/resolve.cpp has the measurements). Each
// step this term scales every fluid density by one factor,
//     rho_i <- s rho_i,   s = (sum_i m_i / rho_i) / (M / rho0),
// after which the sum is M / rho0 again. Density ratios, and so every pressure
// gradient to first order, are unchanged; only the uniform level is restored.
#include "core/deterministic_reduce.hpp"
#include "sph/terms.hpp"

namespace dmhs {

namespace {

class VolumeHold final : public PhysicsTerm {
 public:
  explicit VolumeHold(double rho0) : rho0_(rho0) {}
  std::string name() const override { return "volume_hold"; }
  FluidPairs fluid_pairs() const override { return FluidPairs::none; }
  void apply(ParticleSet& ps, const StepContext&) override {
    const std::size_t n = ps.size();
    const Phase* phase = ps.phase.data();
    const auto [volume, mass] = deterministic_sums<2>(n, [&](std::size_t i) {
      return phase[i] == Phase::fluid ? std::array<double, 2>{ps.m[i] / ps.rho[i], ps.m[i]} : std::array<double, 2>{};
    });
    if (!(volume > 0.0) || !(mass > 0.0)) return;  // no fluid; non-finite densities are the guard's to report
    const double s = volume / (mass / rho0_);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (phase[i] == Phase::fluid) ps.rho[i] *= s;
  }

 private:
  double rho0_;  // reference density [kg/m^3]
};

}  // namespace

std::unique_ptr<PhysicsTerm> make_volume_hold(const ResolvedScene& rs) {
  return std::make_unique<VolumeHold>(rs.scene.fluid.density);
}

}  // namespace dmhs
