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
