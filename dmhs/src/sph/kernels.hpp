#pragma once
// 2D SPH kernels, parametrised by the support radius r_c. Each provides
//   W(r)          the kernel value [1/m^2]
//   F(r) = W'(r)/r  so that grad_i W_ij = F(r_ij) (r_i - r_j)   [1/m^4]
// Both are branch-free inside the support; callers guarantee r < r_c.
#include <numbers>

namespace dmhs {

/// Wendland C2 (Wendland 1995; Dehnen & Aly 2012), 2D, smoothing length h = r_c/2, q = r/h:
///   W = 7/(4 pi h^2) (1 - q/2)^4 (2q + 1),     W'(r) = -5 alpha q (1 - q/2)^3 / h.
struct WendlandC2 {
  double rc, h, alpha, inv_h;
  double half_inv_h, F_scale;  // 1/(2h) [1/m], -5 alpha / h^2 [1/m^4]: F's constants, folded
  explicit WendlandC2(double support)
      : rc(support),
        h(0.5 * support),
        alpha(7.0 / (4.0 * std::numbers::pi * h * h)),
        inv_h(1.0 / h),
        half_inv_h(0.5 * inv_h),
        F_scale(-5.0 * alpha * inv_h * inv_h) {}
  double W(double r) const {
    const double q = r * inv_h, t = 1.0 - 0.5 * q;
    return alpha * t * t * t * t * (2.0 * q + 1.0);
  }
  double F(double r) const { return F_of(r); }
  /// F = -5 alpha/h^2 t^3, t = 1 - r/(2h), for a double or for eight at once
  /// (core/simd_d8.hpp), the same operations in the same order either way (four
  /// multiplications and a subtraction: the pair sweeps are bound by their count).
  template <class T>
  T F_of(T r) const {
    const T t = T(1.0) - r * T(half_inv_h);
    return T(F_scale) * t * t * t;
  }
};

/// Lucy (1977) quartic as in LAMMPS' SPH package, 2D, s = r/r_c:
///   W = 5/(pi r_c^2) (1 + 3s)(1 - s)^3,       W'(r) = -12 beta s (1 - s)^2 / r_c.
struct LucyKernel {
  double rc, beta, inv_rc;
  double F_scale;  // -12 beta / r_c^2 [1/m^4]
  explicit LucyKernel(double support)
      : rc(support),
        beta(5.0 / (std::numbers::pi * support * support)),
        inv_rc(1.0 / support),
        F_scale(-12.0 * beta * inv_rc * inv_rc) {}
  double W(double r) const {
    const double s = r * inv_rc, t = 1.0 - s;
    return beta * (1.0 + 3.0 * s) * t * t * t;
  }
  double F(double r) const { return F_of(r); }
  /// F = -12 beta / r_c^2 (1 - s)^2, s = r / r_c (as WendlandC2::F_of).
  template <class T>
  T F_of(T r) const {
    const T t = T(1.0) - r * T(inv_rc);
    return T(F_scale) * t * t;
  }
};

}  // namespace dmhs
