// Kernel normalisation, derivative consistency and the lattice second moment.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "sph/kernels.hpp"
#include "sph/lattice_moment.hpp"

using namespace dmhs;

namespace {
// Uniform numbers in [-0.5, 0.5) from a 64-bit linear congruential generator (seeded,
// reproducible).
struct Uniform {
  std::uint64_t s;
  double operator()() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) * 0x1.0p-53 - 0.5;
  }
};
}  // namespace

template <class K>
class KernelTest : public ::testing::Test {};
using Kernels = ::testing::Types<WendlandC2, LucyKernel>;
TYPED_TEST_SUITE(KernelTest, Kernels);

TYPED_TEST(KernelTest, NormalisedInTwoDimensions) {
  const TypeParam k(2.6e-3);
  // Radial midpoint rule, 20000 shells: integration error ~1e-9.
  const int n = 20000;
  double s = 0;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * k.rc / n;
    s += 2 * std::numbers::pi * r * k.W(r) * k.rc / n;
  }
  EXPECT_NEAR(s, 1.0, 1e-8);
}

TYPED_TEST(KernelTest, FIsDerivativeOverR) {
  const TypeParam k(1.0);
  for (double r : {0.05, 0.3, 0.5, 0.77, 0.95}) {
    const double e = 1e-6;
    const double dwdr = (k.W(r + e) - k.W(r - e)) / (2 * e);
    EXPECT_NEAR(k.F(r) * r, dwdr, 1e-7 * std::abs(dwdr) + 1e-9);
  }
  EXPECT_NEAR(k.W(k.rc), 0.0, 1e-14);
  EXPECT_NEAR(k.F(k.rc), 0.0, 1e-14);
}

TYPED_TEST(KernelTest, ContinuousSecondMomentIsOne) {
  // -(1/2) int r^2 F dA = 1 in 2D (integration by parts): the identity the Morris
  // Laplacian and the gradient rely on.
  const TypeParam k(1.0);
  const int n = 20000;
  double s = 0;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) / n;
    s += 2 * std::numbers::pi * r * r * r * k.F(r) / n;
  }
  EXPECT_NEAR(-0.5 * s, 1.0, 1e-7);
  // On a fine lattice the discrete moment approaches the continuous one.
  EXPECT_NEAR(lattice_moment(k, 1.0 / 40), 1.0, 2e-3);
}

TEST(LatticeMoment, WendlandAtUsualSupportIsLow) {
  // The square-lattice sum at r_c = 2.6 dx is 2.6 % below the integral: this is the
  // error the plain Morris operator makes on a lattice (and the one we normalise away).
  EXPECT_NEAR(lattice_moment(WendlandC2(2.6), 1.0), 0.9739, 1e-3);
}

TYPED_TEST(KernelTest, LaplacianEigenvalueBoundsExplicitDiffusion) {
  // The time-step limit of the delta-SPH density diffusion rests on lambda_max, the
  // largest eigenvalue of the normalised Morris Laplacian on the lattice: forward Euler
  // f <- f - dt D L f is stable for dt D lambda_max <= 2 and unstable above. Check it by
  // iterating a random field on a periodic 24 x 24 lattice, 5 % either side of the bound.
  const double dx = 1.0, rc = 2.6;
  const TypeParam k(rc);
  const double C0 = lattice_moment(k, dx);
  const double lambda = lattice_laplacian_max_eigenvalue(k, dx, C0);
  ASSERT_GT(lambda, 0.0);
  const int n = 24, reach = 3;
  auto grow = [&](double dt_lambda) {
    std::vector<double> f(n * n), g(n * n);
    Uniform uniform{12345};
    for (auto& v : f) v = uniform();
    const double dt = dt_lambda / lambda;  // D = 1
    for (int step = 0; step < 3000; ++step) {
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          double lap = 0;  // (2 / C0) sum_j V_j (f_i - f_j) F, V_j = dx^2 (F < 0: L f = -laplacian)
          for (int i = -reach; i <= reach; ++i)
            for (int j = -reach; j <= reach; ++j) {
              const double r = dx * std::hypot(i, j);
              if ((i == 0 && j == 0) || r >= rc) continue;
              lap += 2.0 / C0 * dx * dx * k.F(r) * (f[a * n + b] - f[((a + i + n) % n) * n + (b + j + n) % n]);
            }
          g[a * n + b] = f[a * n + b] + dt * lap;  // f + dt * laplacian(f)
        }
      f.swap(g);
    }
    double m = 0;
    for (double v : f) m = std::max(m, std::abs(v));
    return m;
  };
  EXPECT_LT(grow(0.95 * 2.0), 1.0);  // stays bounded (initial |f| <= 0.5)
  EXPECT_GT(grow(1.05 * 2.0), 1e3);  // blows up
}

TYPED_TEST(KernelTest, GradientSymbolBoundsVerletAcoustics) {
  // The acoustic time-step limit rests on S_max, the largest |symbol| of the normalised
  // SPH gradient: the linearised continuity and pressure terms (rho0 = c0 = 1)
  //   drho_i/dt = (1 / C0) sum_j V_j (u_i - u_j) . r_ij F(r_ij),
  //   du_i/dt   = -(1 / C0) sum_j V_j (rho_i + rho_j) r_ij F(r_ij),
  // advanced by velocity Verlet with the density as a position (the integrator's
  // order), oscillate boundedly for dt S_max <= 2 and grow above. Iterate a random
  // state on a periodic 24 x 24 lattice, 5 % either side of the bound.
  const double dx = 1.0, rc = 2.6;
  const TypeParam k(rc);
  const double C0 = lattice_moment(k, dx);
  const double S = lattice_gradient_max_symbol(k, dx, C0);
  ASSERT_GT(S, 0.0);
  const int n = 24, reach = 3;
  struct Pair {
    int di, dj;
    double fx, fy;  // V_j r_ij F(r_ij) / C0 with r_ij = x_i - x_j = -(di, dj) dx
  };
  std::vector<Pair> pairs;
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j) {
      const double r = dx * std::hypot(i, j);
      if ((i == 0 && j == 0) || r >= rc) continue;
      const double w = dx * dx * k.F(r) / C0;
      pairs.push_back({i, j, -w * i * dx, -w * j * dx});
    }
  const auto at = [&](int a, int b) { return ((a + n) % n) * n + (b + n) % n; };
  auto grow = [&](double dt_S) {
    const double dt = dt_S / S;
    std::vector<double> rho(n * n), ux(n * n), uy(n * n), ax(n * n), ay(n * n);
    Uniform uniform{987654321};
    for (int c = 0; c < n * n; ++c) rho[c] = uniform(), ux[c] = uniform(), uy[c] = uniform();
    auto force = [&] {
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          double fx = 0, fy = 0;
          for (const Pair& p : pairs) {
            const double sum = rho[at(a, b)] + rho[at(a + p.di, b + p.dj)];
            fx -= sum * p.fx;
            fy -= sum * p.fy;
          }
          ax[at(a, b)] = fx, ay[at(a, b)] = fy;
        }
    };
    force();
    std::vector<double> drho(n * n);
    for (int step = 0; step < 2000; ++step) {
      for (int c = 0; c < n * n; ++c) ux[c] += 0.5 * dt * ax[c], uy[c] += 0.5 * dt * ay[c];
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          double d = 0;
          for (const Pair& p : pairs) {
            const int j = at(a + p.di, b + p.dj);
            d += (ux[at(a, b)] - ux[j]) * p.fx + (uy[at(a, b)] - uy[j]) * p.fy;
          }
          drho[at(a, b)] = d;
        }
      for (int c = 0; c < n * n; ++c) rho[c] += dt * drho[c];
      force();
      for (int c = 0; c < n * n; ++c) ux[c] += 0.5 * dt * ax[c], uy[c] += 0.5 * dt * ay[c];
      if (std::abs(rho[0]) > 1e100) break;  // grown beyond doubt, before it overflows
    }
    double e = 0;  // root mean square of the state
    for (int c = 0; c < n * n; ++c) e += rho[c] * rho[c] + ux[c] * ux[c] + uy[c] * uy[c];
    return std::sqrt(e / (3 * n * n));
  };
  // Initially 0.29 (uniform in [-0.5, 0.5]); below the bound Verlet conserves a modified
  // energy, which lets a mode at dt omega = 1.9 swing up to 1 / sqrt(1 - 0.95^2) = 3.2 x.
  EXPECT_LT(grow(0.95 * 2.0), 1.0);
  EXPECT_GT(grow(1.05 * 2.0), 1e3);  // blows up
}
