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
template <class T>
struct PairMomentumOf {
  T ax, ay;
};
using PairMomentum = PairMomentumOf<double>;

/// Fp and Fv are F as normalised for the pressure gradient and for the Laplacian
/// (sph/moment_tensor.hpp; both F without normalisation). T is double, or eight
/// doubles (core/simd_d8.hpp) in the window sweeps: the same operations in the same
/// order either way.
/// Written as a_i = c_i (Fv u_ij) - m_j G r_ij with G = (p_i/rho_i^2 + p_j/rho_j^2) Fp and
/// c_i = (2 mu / rho_i) V_j, so that pair_momenta below gives this a_i bit for bit.
template <class T>
inline PairMomentumOf<T> pair_momentum(T Fp, T Fv, T dx, T dy, T p_rho2_i, T p_rho2_j, T mj, T two_mu_over_rho_i, T Vj,
                                       T dux, T duy) {
  const T G = (p_rho2_i + p_rho2_j) * Fp;
  const T c = two_mu_over_rho_i * Vj;
  return {c * (Fv * dux) - mj * (G * dx), c * (Fv * duy) - mj * (G * dy)};
}

/// Both sides of a fluid pair at once (the half sweeps): a_i as pair_momentum(i <- j)
/// and a_j = m_i G r_ij - c_j (Fv u_ij), pair_momentum(j <- i) with r_ji = -r_ij, u_ji =
/// -u_ij, sharing G r_ij and Fv u_ij (the pair sweeps are bound by their operation count).
template <class T>
struct PairMomentaOf {
  PairMomentumOf<T> i, j;
};
template <class T>
inline PairMomentaOf<T> pair_momenta(T Fp, T Fv, T dx, T dy, T p_rho2_i, T p_rho2_j, T mi, T mj, T two_mu_over_rho_i,
                                     T two_mu_over_rho_j, T Vi, T Vj, T dux, T duy) {
  const T G = (p_rho2_i + p_rho2_j) * Fp;
  const T Gx = G * dx, Gy = G * dy, Ux = Fv * dux, Uy = Fv * duy;
  const T ci = two_mu_over_rho_i * Vj, cj = two_mu_over_rho_j * Vi;
  return {{ci * Ux - mj * Gx, ci * Uy - mj * Gy}, {mi * Gx - cj * Ux, mi * Gy - cj * Uy}};
}

}  // namespace dmhs
