// Particle-to-point interpolation on exact fields: Shepard reproduces constants and
// MLS reproduces linear fields to round-off on irregular particle positions next to a
// wall (a one-sided support), uncovered points are flagged, the x period is honoured.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "compare/interpolation.hpp"

using namespace dmhs::compare;

namespace {

constexpr double dx = 1e-3, rc = 2.6 * dx;

// A lattice of spacing dx over [0, Lx) x [0, H], each point jittered by up to 0.3 dx
// (seeded), volumes dx^2 (1 +- 20 %): a wall at y = 0 with nothing below it.
Samples irregular_cloud(double Lx, double H, unsigned seed = 42) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> jitter(-0.3 * dx, 0.3 * dx), vol(0.8, 1.2);
  Samples s;
  for (double y = 0.5 * dx; y < H; y += dx)
    for (double x = 0.5 * dx; x < Lx; x += dx) {
      s.x.push_back(x + jitter(gen));
      s.y.push_back(std::max(0.05 * dx, y + jitter(gen)));
      s.weight.push_back(dx * dx * vol(gen));
    }
  return s;
}

void set_field(Samples& s, const std::string& name, double (*f)(double, double)) {
  Field fl{1, {}};
  for (std::size_t i = 0; i < s.size(); ++i) fl.values.push_back(f(s.x[i], s.y[i]));
  s.fields[name] = fl;
}

InterpolationOptions opts(Method m, double support) {
  InterpolationOptions o;
  o.method = m;
  o.support = support;
  return o;
}

double constant(double, double) { return 3.7; }
double linear(double x, double y) { return 2.0 + 300.0 * x - 500.0 * y; }  // O(1) over the box

// Targets: a column of points from the wall (y = 0) up into the bulk, plus interior points.
void targets(std::vector<double>& tx, std::vector<double>& ty) {
  for (double y = 0; y <= 8 * dx; y += 0.37 * dx)
    for (double x = 5.1 * dx; x < 15 * dx; x += 1.3 * dx) {
      tx.push_back(x);
      ty.push_back(y);
    }
}

}  // namespace

TEST(Interpolation, ShepardReproducesAConstantExactlyNextToAWall) {
  Samples s = irregular_cloud(20 * dx, 12 * dx);
  set_field(s, "f", constant);
  std::vector<double> tx, ty;
  targets(tx, ty);
  const auto r = interpolate(s, tx, ty, {"f"}, opts(Method::shepard, rc));
  ASSERT_EQ(r.covered_count, tx.size());  // the wall row has S ~ 1/2 > 0.2
  for (std::size_t i = 0; i < tx.size(); ++i) EXPECT_NEAR(r.fields.at("f").at(i), 3.7, 1e-13);
}

TEST(Interpolation, MlsReproducesALinearFieldExactlyNextToAWallAndShepardDoesNot) {
  Samples s = irregular_cloud(20 * dx, 12 * dx);
  set_field(s, "f", linear);
  std::vector<double> tx, ty;
  targets(tx, ty);
  const auto mls = interpolate(s, tx, ty, {"f"}, opts(Method::mls, rc));
  const auto shep = interpolate(s, tx, ty, {"f"}, opts(Method::shepard, rc));
  ASSERT_EQ(mls.covered_count, tx.size());
  double worst_mls = 0, worst_shepard = 0;
  for (std::size_t i = 0; i < tx.size(); ++i) {
    worst_mls = std::max(worst_mls, std::abs(mls.fields.at("f").at(i) - linear(tx[i], ty[i])));
    worst_shepard = std::max(worst_shepard, std::abs(shep.fields.at("f").at(i) - linear(tx[i], ty[i])));
  }
  EXPECT_LT(worst_mls, 1e-12);
  // Shepard's error at the wall is the slope times the offset of the kernel's centroid
  // (about a third of the support): 500 * 0.9e-3 ~ 0.4; at least 0.05 here.
  EXPECT_GT(worst_shepard, 0.05);
}

TEST(Interpolation, PointsOutsideTheParticlesAreFlaggedNotFilled) {
  Samples s = irregular_cloud(20 * dx, 12 * dx);
  set_field(s, "f", constant);
  const std::vector<double> tx{10 * dx, 10 * dx, 10 * dx}, ty{-0.5 * rc, -0.95 * rc, -2 * rc};
  for (const Method m : {Method::shepard, Method::mls}) {
    const auto r = interpolate(s, tx, ty, {"f"}, opts(m, rc));
    EXPECT_EQ(r.covered_count, 0u) << method_name(m);  // kernel sums well below 0.2 (0.07 at half a support)
    for (std::size_t i = 0; i < tx.size(); ++i) EXPECT_TRUE(std::isnan(r.fields.at("f").at(i)));
    EXPECT_LT(r.kernel_sum[0], 0.2);
    EXPECT_EQ(r.kernel_sum[2], 0.0);
  }
}

TEST(Interpolation, PeriodicImagesCompleteTheSupportAcrossTheEnds) {
  const double Lx = 20 * dx;
  Samples s = irregular_cloud(Lx, 12 * dx);
  set_field(s, "f", linear);
  const std::vector<double> tx{0.1 * dx, Lx - 0.1 * dx, 10 * dx}, ty{6 * dx, 6 * dx, 6 * dx};
  InterpolationOptions o = opts(Method::shepard, rc);
  o.period_x = Lx;
  const auto r = interpolate(s, tx, ty, {"f"}, o);
  o.period_x = 0;
  const auto open = interpolate(s, tx, ty, {"f"}, o);
  // Brute force over every particle and its images at +-Lx (minimum image).
  for (std::size_t i = 0; i < tx.size(); ++i) {
    double S = 0, Sf = 0, S_open = 0;
    for (std::size_t k = 0; k < s.size(); ++k)
      for (const double shift : {0.0, Lx, -Lx}) {
        const double w = s.weight[k] * wendland_c2_2d(std::hypot(s.x[k] + shift - tx[i], s.y[k] - ty[i]), rc);
        S += w;
        Sf += w * s.fields["f"].at(k);
        if (shift == 0) S_open += w;
      }
    EXPECT_NEAR(r.kernel_sum[i], S, 1e-12 * S) << i;
    EXPECT_NEAR(r.fields.at("f").at(i), Sf / S, 1e-12) << i;
    EXPECT_NEAR(open.kernel_sum[i], S_open, 1e-12 * S) << i;
  }
  EXPECT_LT(open.kernel_sum[0], 0.8 * r.kernel_sum[0]);  // the images are a real part of the support
}

// A thin plate (two spacings thick, like the leaflet at 50 across) with fluid on both
// sides carrying different values, and a support of 4 dx (`--support`): a point on
// the upper face with the one-sided support sees only the upper fluid; without it
// the kernel reaches through the plate.
TEST(Interpolation, OneSidedSupportDoesNotSeeThroughAThinPlate) {
  Samples s;
  for (double x = 0.5 * dx; x < 20 * dx; x += dx)
    for (double y = 0.5 * dx; y < 6 * dx; y += dx)
      for (const double side : {1.0, -1.0}) {
        s.x.push_back(x);
        s.y.push_back(side * (dx + y));  // plate |y| < dx
        s.weight.push_back(dx * dx);
      }
  Field f{1, {}};
  for (std::size_t i = 0; i < s.size(); ++i) f.values.push_back(s.y[i] > 0 ? 1.0 : -1.0);
  s.fields["f"] = f;
  const std::vector<double> tx{10 * dx}, ty{dx};  // on the upper face
  InterpolationOptions o = opts(Method::mls, 4 * dx);
  const auto through = interpolate(s, tx, ty, {"f"}, o);
  o.fluid_nx = {0.0};
  o.fluid_ny = {1.0};
  const auto one_sided = interpolate(s, tx, ty, {"f"}, o);
  ASSERT_EQ(one_sided.covered_count, 1u);
  EXPECT_NEAR(one_sided.fields.at("f").at(0), 1.0, 1e-12);
  EXPECT_LT(through.fields.at("f").at(0), 0.9);  // the lower fluid leaks in through the plate
}

TEST(Interpolation, WendlandKernelIsNormalisedIn2D) {
  // integral over the disc: sum over a fine ring quadrature
  double s = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double r = (k + 0.5) * rc / n;
    s += 2 * M_PI * r * wendland_c2_2d(r, rc) * rc / n;
  }
  EXPECT_NEAR(s, 1.0, 1e-8);
  EXPECT_EQ(wendland_c2_2d(rc, rc), 0.0);
}
