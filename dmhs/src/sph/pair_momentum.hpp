#pragma once
// The SPH momentum exchange of one pair, shared by the fluid term and by the wall
// traction measurement so that both use exactly the same discrete operator.

namespace dmhs {

/// Acceleration of particle i due to particle j, with F = W'(r)/r and r_ij = r_i - r_j:
///   pressure (symmetric form):  a_i += -m_j (p_i/rho_i^2 + p_j/rho_j^2) F r_ij
///   Morris et al. (1997) viscosity:  a_i += 2 mu m_j / (rho_i rho_j) F (u_i - u_j)
///                                         = (2 mu / rho_i) V_j F (u_i - u_j),  V_j = m_j / rho_j
/// (2 sum_j V_j (u_i - u_j) F approximates the Laplacian of u; F < 0 makes it dissipative).
/// The per-particle factors p/rho^2, 2 mu / rho_i and V_j are computed once per particle
/// and step by the callers, so that a pair costs no division.
struct PairMomentum {
  double ax, ay;
};

/// Fp and Fv are F as normalised for the pressure gradient and for the Laplacian
/// (sph/moment_tensor.hpp; both F without normalisation).
inline PairMomentum pair_momentum(double Fp, double Fv, double dx, double dy, double p_rho2_i, double p_rho2_j,
                                  double mj, double two_mu_over_rho_i, double Vj, double dux, double duy) {
  const double fp = -mj * (p_rho2_i + p_rho2_j) * Fp;
  const double fv = two_mu_over_rho_i * Vj * Fv;
  return {fp * dx + fv * dux, fp * dy + fv * duy};
}

}  // namespace dmhs
