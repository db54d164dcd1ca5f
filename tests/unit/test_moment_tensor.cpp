// Tensor normalisation of the SPH operators (sph/moment_tensor.hpp): on the square
// lattice it is the scalar 1 / C0; on sheared lattices (the arrangement of particle
// rows sliding past each other in a shear flow) and on jittered complete supports the
// weighted second moment is the identity, so that the Morris Laplacian of a quadratic
// field and the symmetric gradient of a linear field are exact to round-off, where the
// scalar normalisation is not.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sph/kernels.hpp"
#include "sph/lattice_moment.hpp"
#include "sph/moment_tensor.hpp"

using namespace dmhs;

namespace {

struct Offset {
  double x, y;
};

/// Neighbour offsets r_j - r_i of a particle in a lattice of spacing 1 whose row k is
/// shifted by k * shear in x; each offset jittered by up to +-jitter (seeded).
std::vector<Offset> sheared_support(double shear, double jitter, double rc, std::uint64_t seed = 7) {
  std::vector<Offset> out;
  auto uniform = [&]() {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) * 0x1.0p-53 - 0.5;
  };
  for (int k = -4; k <= 4; ++k)
    for (int i = -6; i <= 6; ++i) {
      if (k == 0 && i == 0) continue;
      const double x = i + k * shear + 2 * jitter * uniform(), y = k + 2 * jitter * uniform();
      if (x * x + y * y < rc * rc) out.push_back({x, y});
    }
  return out;
}

FourthMoment fourth_moment(const WendlandC2& k, const std::vector<Offset>& s) {
  FourthMoment t;
  for (const auto& o : s) {
    const double r2 = o.x * o.x + o.y * o.y;
    t.add(k.F(std::sqrt(r2)), o.x, o.y, r2);  // V_j = 1
  }
  return t;
}

/// -sum_j V_j F phi r (x) r with phi = e . A . e (the same A on both sides of the pair).
std::array<double, 3> weighted_second_moment(const WendlandC2& k, const std::vector<Offset>& s, NormTensor A) {
  std::array<double, 3> m{0, 0, 0};
  for (const auto& o : s) {
    const double r2 = o.x * o.x + o.y * o.y;
    const double wF = -k.F(std::sqrt(r2)) * pair_normalisation(2 * A.xx, 2 * A.xy, 2 * A.yy, o.x, o.y, r2);
    m[0] += wF * o.x * o.x;
    m[1] += wF * o.x * o.y;
    m[2] += wF * o.y * o.y;
  }
  return m;
}

}  // namespace

TEST(MomentTensor, SquareLatticeGivesTheScalarNormalisation) {
  const WendlandC2 k(2.6);
  const NormTensor A = normalisation_tensor(fourth_moment(k, sheared_support(0, 0, 2.6)));
  const double C0 = lattice_moment(k, 1.0);
  EXPECT_NEAR(A.xx, 1 / C0, 1e-12);
  EXPECT_NEAR(A.yy, 1 / C0, 1e-12);
  EXPECT_NEAR(A.xy, 0.0, 1e-12);
}

TEST(MomentTensor, WeightedMomentIsTheIdentityOnShearedAndJitteredSupports) {
  const WendlandC2 k(2.6);
  for (double shear : {0.125, 0.25, 0.5, 0.8})
    for (double jitter : {0.0, 0.1}) {
      const auto s = sheared_support(shear, jitter, 2.6);
      const NormTensor A = normalisation_tensor(fourth_moment(k, s));
      const auto m = weighted_second_moment(k, s, A);
      EXPECT_NEAR(m[0], 1.0, 1e-12) << shear << " " << jitter;
      EXPECT_NEAR(m[1], 0.0, 1e-12) << shear << " " << jitter;
      EXPECT_NEAR(m[2], 1.0, 1e-12) << shear << " " << jitter;
      // The scalar normalisation 1 / C misses M_yy here (the across-row viscosity of a
      // shear flow): on the half-offset lattice by 1.1 %.
      if (shear == 0.5 && jitter == 0.0) {
        const double C = fourth_moment(k, s).isotropic();
        const auto ms = weighted_second_moment(k, s, isotropic_norm(C));
        EXPECT_LT(ms[2], 1.0 - 0.005);
      }
    }
}

TEST(MomentTensor, LaplacianAndGradientExactOnAShearedLattice) {
  // Morris Laplacian 2 sum_j V_j F phi (f_i - f_j) of f = a x^2 + b x y + c y^2 at the
  // origin (exact: 2a + 2c), and the symmetric gradient sum_j V_j (f_i + f_j) F phi r_ij
  // of f = 1 + g . r (exact: g) on a half-offset lattice: each particle of a uniform
  // sheared lattice has the same support, hence the same A.
  const WendlandC2 k(2.6);
  const auto s = sheared_support(0.5, 0.0, 2.6);
  const NormTensor A = normalisation_tensor(fourth_moment(k, s));
  const double a = 0.7, b = -0.4, c = 1.3, gx = 0.3, gy = -1.1;
  double lap = 0, grad_x = 0, grad_y = 0;
  for (const auto& o : s) {
    const double r2 = o.x * o.x + o.y * o.y;
    const double F = k.F(std::sqrt(r2)) * pair_normalisation(2 * A.xx, 2 * A.xy, 2 * A.yy, o.x, o.y, r2);
    const double fj = a * o.x * o.x + b * o.x * o.y + c * o.y * o.y;  // f_i = 0
    lap += 2 * F * (0.0 - fj);
    const double pj = 1 + gx * o.x + gy * o.y;  // p_i = 1; r_ij = -o
    grad_x += (1 + pj) * F * (-o.x);
    grad_y += (1 + pj) * F * (-o.y);
  }
  EXPECT_NEAR(lap, 2 * a + 2 * c, 1e-12);
  EXPECT_NEAR(grad_x, gx, 1e-12);
  EXPECT_NEAR(grad_y, gy, 1e-12);
}

TEST(MomentTensor, DegenerateSupportFallsBackToIsotropic) {
  // Neighbours on one line: the fourth moment is singular across it.
  const WendlandC2 k(2.6);
  std::vector<Offset> s;
  for (int i = -2; i <= 2; ++i)
    if (i != 0) s.push_back({static_cast<double>(i), 0.0});
  const FourthMoment t = fourth_moment(k, s);
  const NormTensor A = normalisation_tensor(t);
  EXPECT_NEAR(A.xx, 1 / t.isotropic(), 1e-14);
  EXPECT_NEAR(A.yy, 1 / t.isotropic(), 1e-14);
  EXPECT_EQ(A.xy, 0.0);
  // No neighbours at all: no normalisation.
  const NormTensor none = normalisation_tensor(FourthMoment{});
  EXPECT_EQ(none.xx, 1.0);
  EXPECT_EQ(none.yy, 1.0);
}
