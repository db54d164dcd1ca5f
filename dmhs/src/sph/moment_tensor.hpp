#pragma once
// Tensor normalisation of the SPH gradient and Laplacian (the scene's
// numerics.gradient_normalization).
//
// The pair operators of sph_fluid and continuity are built on F_ij = W'(r)/r. Their
// accuracy is set by the second moment of the kernel gradient over the support,
//   M_i = -sum_j V_j F_ij r_ij (x) r_ij,
// which is the identity for a complete continuous support: the symmetric pressure
// gradient of a linear field p comes out as M_i grad p, and the Morris Laplacian
// 2 sum_j V_j F_ij (u_i - u_j) of a quadratic field as M_i : grad grad u. On a square
// lattice M_i = C0 I (0.974 for Wendland C2 at 2.6 dx), which a scalar divisor
// corrects. Shear flow does not keep the lattice: its rows slide past each other,
// and with neighbouring rows offset by s dx the moment across the rows, M_yy, is
// C0 at s = 0 but 1.1 % below the mean (M_xx + M_yy)/2 at s = 1/2 (0.47 % on average
// over s). A scalar divisor then leaves the viscosity that acts across the rows --
// the one that sets a channel profile -- 0.47 % too low, whatever the resolution:
// measured in the periodic channel (50 across, Re 40) as a steady profile 0.45 %
// above Poiseuille's with the wall shear stress exact.
//
// The tensor normalisation weights each pair by its direction e = r_ij / r:
//   F_ij -> F_ij phi_ij,   phi_ij = e . (A_i + A_j)/2 . e,
// with the symmetric tensor A_i chosen so that the weighted moment is the identity,
//   -sum_j V_j F_ij (e . A_i . e) r_ij (x) r_ij = I.
// Written with the fourth moment T_abcd = -sum_j V_j F_ij r_a r_b r_c r_d / r^2 that is
// three linear equations for (A_xx, A_xy, A_yy):
//   [T_xxxx 2T_xxxy T_xxyy] [A_xx]   [1]
//   [T_xxxy 2T_xxyy T_xyyy] [A_xy] = [0]
//   [T_xxyy 2T_xyyy T_yyyy] [A_yy]   [1].
// On the square lattice A = I / C0 and phi = 1 / C0: the scheme is the scalar one
// there. The pair weight is symmetric in i and j, so momentum stays exactly
// conserved. Where the support is degenerate (too few or collinear neighbours) or
// A would not be positive definite (a pair weight phi <= 0 would make viscosity
// anti-dissipative), the isotropic A = I / C_i with C_i = tr(M_i) / 2 is used.
#include <cmath>
#include <cstddef>

namespace dmhs {

/// The fourth-order monomials of a pair offset (dx, dy): dx^4, dx^3 dy, dx^2 dy^2, dx dy^3,
/// dy^4, each formed once per pair (T as for FourthMomentOf below).
template <class T>
struct Monomials {
  T xxxx, xxxy, xxyy, xyyy, yyyy;
  Monomials(T dx, T dy) {
    const T x2 = dx * dx, y2 = dy * dy, xy = dx * dy;
    xxxx = x2 * x2;
    xxxy = x2 * xy;
    xxyy = x2 * y2;
    xyyy = xy * y2;
    yyyy = y2 * y2;
  }
};

/// Fourth moment of the kernel gradient over one particle's support (see above); T is
/// double, or eight doubles (core/simd_d8.hpp) in the window sweeps: the same
/// operations in the same order either way.
template <class T>
struct FourthMomentOf {
  T xxxx = T(0.0), xxxy = T(0.0), xxyy = T(0.0), xyyy = T(0.0), yyyy = T(0.0);
  /// Adds the pair at offset (dx, dy), r2 = dx^2 + dy^2 > 0, with weight VF = V_j F_ij.
  void add(T VF, T dx, T dy, T r2) { add_scaled(-VF / r2, dx, dy); }
  /// The same with the pair's weight q = -V_j F_ij / r^2 given (one division per pair
  /// for the two particles of a half sweep).
  void add_scaled(T q, T dx, T dy) { add_monomials(q, Monomials<T>(dx, dy)); }
  /// The same with the pair's monomials given (shared by the two particles of a pair).
  void add_monomials(T q, const Monomials<T>& p) {
    xxxx += q * p.xxxx;
    xxxy += q * p.xxxy;
    xxyy += q * p.xxyy;
    xyyy += q * p.xyyy;
    yyyy += q * p.yyyy;
  }
  FourthMomentOf& operator+=(const FourthMomentOf& o) {
    xxxx += o.xxxx;
    xxxy += o.xxxy;
    xxyy += o.xxyy;
    xyyy += o.xyyy;
    yyyy += o.yyyy;
    return *this;
  }
  /// Isotropic second moment C = tr(M) / 2 = (T_xxxx + 2 T_xxyy + T_yyyy) / 2.
  T isotropic() const { return T(0.5) * (xxxx + T(2.0) * xxyy + yyyy); }
};
using FourthMoment = FourthMomentOf<double>;

/// The fourth moments of many particles, one array per component, so that a term can
/// place each column wherever memory is free (continuity: in arrays of the particle set
/// that are dead during the density stage). The same arithmetic as FourthMoment.
struct FourthMomentColumns {
  double *xxxx, *xxxy, *xxyy, *xyyy, *yyyy;
  void add_scaled(std::size_t j, double q, double dx, double dy) const { add_monomials(j, q, Monomials<double>(dx, dy)); }
  void add_monomials(std::size_t j, double q, const Monomials<double>& p) const {
    xxxx[j] += q * p.xxxx;
    xxxy[j] += q * p.xxxy;
    xxyy[j] += q * p.xxyy;
    xyyy[j] += q * p.xyyy;
    yyyy[j] += q * p.yyyy;
  }
  void add(std::size_t j, const FourthMoment& t) const {
    xxxx[j] += t.xxxx;
    xxxy[j] += t.xxxy;
    xxyy[j] += t.xxyy;
    xyyy[j] += t.xyyy;
    yyyy[j] += t.yyyy;
  }
  void zero(std::size_t j) const { xxxx[j] = xxxy[j] = xxyy[j] = xyyy[j] = yyyy[j] = 0.0; }
  FourthMoment at(std::size_t j) const { return {xxxx[j], xxxy[j], xxyy[j], xyyy[j], yyyy[j]}; }
};

/// The normalisation tensor A of a particle (components xx, xy, yy).
struct NormTensor {
  double xx, xy, yy;
};

/// The isotropic tensor A = I / C (the scalar normalisation; C = 1: none).
inline NormTensor isotropic_norm(double C) { return {1.0 / C, 0.0, 1.0 / C}; }

/// Solves the three equations above by Cramer's rule; falls back to I / C.
[[gnu::always_inline]] inline NormTensor normalisation_tensor(const FourthMoment& t) {
  const double C = t.isotropic();
  if (!(C > 0)) return {1.0, 0.0, 1.0};
  const double a11 = t.xxxx, a12 = 2.0 * t.xxxy, a13 = t.xxyy;
  const double a21 = t.xxxy, a22 = 2.0 * t.xxyy, a23 = t.xyyy;
  const double a31 = t.xxyy, a32 = 2.0 * t.xyyy, a33 = t.yyyy;
  const double det = a11 * (a22 * a33 - a23 * a32) - a12 * (a21 * a33 - a23 * a31) + a13 * (a21 * a32 - a22 * a31);
  // The continuous isotropic support has det = C^3 / 4: far below that the support
  // is nearly degenerate.
  if (!(std::abs(det) > 1e-3 * C * C * C)) return isotropic_norm(C);
  // Cramer's rule with the right-hand side (1, 0, 1) in place of column 1, 2, 3.
  const double axx = (a22 * a33 - a23 * a32 + a12 * a23 - a13 * a22) / det;
  const double axy = (a13 * a21 + a23 * a31 - a11 * a23 - a21 * a33) / det;
  const double ayy = (a11 * a22 - a12 * a21 + a21 * a32 - a22 * a31) / det;
  if (!(axx > 0 && ayy > 0 && axx * ayy - axy * axy > 0)) return isotropic_norm(C);
  return {axx, axy, ayy};
}

/// The scalar normalisation (s_i + s_j) / 2 of the conjugate pair continuity /
/// pressure gradient, s = tr(A) / 2, given the sums S = A_i + A_j (1 / C0 on the lattice).
template <class T>
inline T pair_scalar_normalisation(T sxx, T syy) {
  return T(0.25) * (sxx + syy);
}

/// phi_ij = e . (A_i + A_j)/2 . e for the pair offset (dx, dy), r2 = dx^2 + dy^2, given the
/// sums S = A_i + A_j of the two tensors' components.
template <class T>
inline T pair_normalisation(T sxx, T sxy, T syy, T dx, T dy, T r2) {
  return T(0.5) * (sxx * dx * dx + T(2.0) * sxy * dx * dy + syy * dy * dy) / r2;
}

/// F_ij = W'(r)/r of pair (i, j) as normalised for the pressure gradient / continuity
/// (Fp, scalar) and for the Laplacian (Fv, tensor), from the particles' tensors A.
struct NormalisedPair {
  double Fp, Fv;
};
inline NormalisedPair normalised_pair(double F0, const double* Axx, const double* Axy, const double* Ayy,
                                      std::size_t i, std::size_t j, double dx, double dy, double r2) {
  const double sxx = Axx[i] + Axx[j], syy = Ayy[i] + Ayy[j];
  return {F0 * pair_scalar_normalisation(sxx, syy), F0 * pair_normalisation(sxx, Axy[i] + Axy[j], syy, dx, dy, r2)};
}

}  // namespace dmhs
