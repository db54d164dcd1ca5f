#pragma once
// Lattice sums of the kernel: its second moment and the largest symbols of the
// Laplacian and gradient operators on a full square lattice, which fix the
// normalisation and the explicit time-step bounds (scene/resolve.cpp).
//
// Second moment of the kernel gradient over a full square lattice of spacing dx:
//   C0 = -(1/2) sum_{j != i} dx^2 r_ij^2 F(r_ij),
// the value of C_i in the interior of the initial lattice and in the walls. The
// continuous integral is exactly 1; on the lattice it differs by a few per cent
// (0.974 for Wendland C2 at r_c = 2.6 dx), which is the relative error of the
// plain Morris Laplacian and of the pressure gradient on that lattice.
#include <algorithm>
#include <cmath>
#include <numbers>

namespace dmhs {

/// Calls f(i, j, r) for every site (i, j) dx != 0 of the full square lattice within
/// the kernel's support, r = dx sqrt(i^2 + j^2) < r_c, in a fixed order.
template <class Kernel, class F>
void for_each_lattice_neighbour(const Kernel& k, double dx, F&& f) {
  const int n = static_cast<int>(std::ceil(k.rc / dx)) + 1;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      if (i == 0 && j == 0) continue;
      const double r = dx * std::hypot(i, j);
      if (r < k.rc) f(i, j, r);
    }
}

/// Calls f(kx, ky) (times 1/dx) on a (samples + 1)^2 / 2 grid of the half Brillouin
/// zone 0 <= k_y <= k_x <= pi / dx (the symbols below are symmetric in k_x <-> k_y).
template <class F>
void for_each_wavenumber(int samples, F&& f) {
  for (int a = 0; a <= samples; ++a)
    for (int b = 0; b <= a; ++b) f(std::numbers::pi * a / samples, std::numbers::pi * b / samples);
}

template <class Kernel>
double lattice_moment(const Kernel& k, double dx) {
  double s = 0;
  for_each_lattice_neighbour(k, dx, [&](int, int, double r) { s += dx * dx * r * r * k.F(r); });
  return -0.5 * s;
}

/// Largest eigenvalue [1/m^2] of the (normalised) Morris Laplacian
///   L f_i = (2 / C0) sum_j V_j (f_i - f_j) F(r_ij)
/// on the full square lattice: for a Fourier mode f = exp(i k.r) it is the symbol
///   lambda(k) = -(2 / C0) sum_j dx^2 F(r_j) (1 - cos(k . r_j)) >= 0,
/// maximised over the Brillouin zone |k_x|, |k_y| <= pi / dx. An explicit (forward
/// Euler) diffusion step D dt L is stable for dt <= 2 / (D lambda_max).
template <class Kernel>
double lattice_laplacian_max_eigenvalue(const Kernel& k, double dx, double C0) {
  double best = 0;
  for_each_wavenumber(32, [&](double kx, double ky) {
    double s = 0;
    for_each_lattice_neighbour(k, dx, [&](int i, int j, double r) {
      s += dx * dx * k.F(r) * (1.0 - std::cos(kx * i + ky * j));
    });
    best = std::max(best, -2.0 * s / C0);
  });
  return best;
}

/// Largest magnitude [1/m] of the symbol of the (normalised) SPH gradient on the full
/// square lattice, the operator of both the continuity equation and the pressure force:
///   G f_i = (1 / C0) sum_j V_j (f_j - f_i) grad_i W_ij,  grad W = r F(r),
/// has for a Fourier mode f = exp(i k.r) the symbol i S(k) with
///   S(k) = (1 / C0) sum_j dx^2 F(r_j) r_j sin(k . r_j),
/// and the linearised acoustic system drho/dt = -rho0 G.u, du/dt = -(c0^2 / rho0) G rho
/// oscillates at omega(k) = c0 |S(k)|. Velocity Verlet (density advanced like a
/// position) keeps such an oscillation bounded for dt omega_max <= 2. Maximised over the
/// Brillouin zone |k_x|, |k_y| <= pi / dx.
template <class Kernel>
double lattice_gradient_max_symbol(const Kernel& k, double dx, double C0) {
  double best = 0;
  for_each_wavenumber(64, [&](double kx, double ky) {
    double sx = 0, sy = 0;
    for_each_lattice_neighbour(k, dx, [&](int i, int j, double r) {
      const double w = dx * dx * k.F(r) * std::sin(kx * i + ky * j);
      sx += w * dx * i;
      sy += w * dx * j;
    });
    best = std::max(best, std::hypot(sx, sy) / C0);
  });
  return best;
}

}  // namespace dmhs
