// Kernel normalisation, derivative consistency and the lattice second moment.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sph/kernels.hpp"
#include "sph/lattice_moment.hpp"

using namespace dmhs;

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
    std::uint64_t s = 12345;
    for (auto& v : f) v = static_cast<double>((s = s * 6364136223846793005ULL + 1442695040888963407ULL) >> 11) * 0x1.0p-53 - 0.5;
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
