#pragma once
// First-order Runge-Kutta-Legendre super-time-stepping (RKL1; Meyer, Balsara & Aslam,
// J. Comput. Phys. 257, 2014) for a linear diffusion dY/dt = L Y over one step tau:
//   Y_0 = Y^n,
//   Y_1 = Y_0 + mu~_1 tau L Y_0,
//   Y_j = mu_j Y_{j-1} + nu_j Y_{j-2} + mu~_j tau L Y_{j-1},   j = 2 .. s,
//   Y^{n+1} = Y_s,
// with w_1 = 2 / (s^2 + s), mu_j = (2j - 1) / j, nu_j = (1 - j) / j, mu~_j = mu_j w_1
// (mu~_1 = w_1). Then Y_j = P_j(1 + w_1 tau L) Y_0, P_j the Legendre polynomials, and
// since |P_s(x)| <= 1 on [-1, 1] the step is stable for tau lambda_max <= s^2 + s:
// (s^2 + s) / 2 times the forward-Euler bound 2 / lambda_max, for s evaluations of L.
// s = 1 is forward Euler.
namespace dmhs {

struct Rkl1 {
  int s = 1;
  double w1() const { return 2.0 / (static_cast<double>(s) * s + s); }
  static double mu(int j) { return (2.0 * j - 1.0) / j; }
  static double nu(int j) { return (1.0 - j) / j; }
  double mu_tilde(int j) const { return j == 1 ? w1() : mu(j) * w1(); }
  /// Stable step over the forward-Euler one.
  double gain() const { return 0.5 * (static_cast<double>(s) * s + s); }
  /// The fewest stages whose stable step reaches `ratio` forward-Euler steps.
  static int stages_for(double ratio) {
    int s = 1;
    while (0.5 * (static_cast<double>(s) * s + s) < ratio) ++s;
    return s;
  }
};

}  // namespace dmhs
