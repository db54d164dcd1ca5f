// Runge-Kutta-Legendre stages of the density diffusion (sph/rkl_stages.hpp): the
// stable step of s stages is (s^2 + s) / 2 forward-Euler steps, checked on the
// operator the density diffusion uses (the normalised Morris Laplacian on a periodic
// lattice), and the stages are consistent (a smooth mode decays at its exact rate).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "sph/kernels.hpp"
#include "sph/lattice_moment.hpp"
#include "sph/rkl_stages.hpp"

using namespace dmhs;

namespace {

// The lattice Laplacian L f_i = -(2 / C0) sum_j V_j (f_i - f_j) F(r_ij) (F < 0, so L
// is the diffusion operator, eigenvalues in [-lambda_max, 0]) on an n x n periodic
// lattice of unit spacing.
struct Lattice {
  int n = 24;
  WendlandC2 k{2.6};
  double C0 = lattice_moment(k, 1.0);
  double lambda = lattice_laplacian_max_eigenvalue(k, 1.0, C0);
  void apply(const std::vector<double>& f, std::vector<double>& out) const {
    const int reach = 3;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        double s = 0;
        for (int i = -reach; i <= reach; ++i)
          for (int j = -reach; j <= reach; ++j) {
            const double r = std::hypot(i, j);
            if ((i == 0 && j == 0) || r >= k.rc) continue;
            s += 2.0 / C0 * k.F(r) * (f[a * n + b] - f[((a + i + n) % n) * n + (b + j + n) % n]);
          }
        out[a * n + b] = s;
      }
  }
  // s-stage RKL1 steps of size tau.
  std::vector<double> run(std::vector<double> f, int s, double tau, int steps) const {
    const Rkl1 rkl{s};
    std::vector<double> L(f.size()), older, last, next(f.size());
    for (int step = 0; step < steps; ++step) {
      apply(f, L);
      last = f;
      for (std::size_t c = 0; c < f.size(); ++c) last[c] = f[c] + rkl.mu_tilde(1) * tau * L[c];
      older = f;
      for (int j = 2; j <= s; ++j) {
        apply(last, L);
        for (std::size_t c = 0; c < f.size(); ++c)
          next[c] = Rkl1::mu(j) * last[c] + Rkl1::nu(j) * older[c] + rkl.mu_tilde(j) * tau * L[c];
        older.swap(last);
        last.swap(next);
      }
      f = last;
      if (std::abs(f[0]) > 1e100) break;
    }
    return f;
  }
};

double max_abs(const std::vector<double>& f) {
  double m = 0;
  for (double v : f) m = std::max(m, std::abs(v));
  return m;
}

}  // namespace

TEST(Rkl1, StagesForTheRatio) {
  EXPECT_EQ(Rkl1::stages_for(0.5), 1);
  EXPECT_EQ(Rkl1::stages_for(1.0), 1);
  EXPECT_EQ(Rkl1::stages_for(1.01), 2);  // 3 forward-Euler steps
  EXPECT_EQ(Rkl1::stages_for(6.0), 3);
  EXPECT_EQ(Rkl1::stages_for(6.5), 4);
  EXPECT_DOUBLE_EQ(Rkl1{4}.gain(), 10.0);
  // The stage weights of one step sum to one application of tau L on a constant rate
  // (consistency): for L = -lambda on a scalar, Y_s = P_s(1 - w1 tau lambda).
  for (int s = 1; s <= 8; ++s) {
    const Rkl1 rkl{s};
    const double z = -1e-7;  // tau lambda
    double older = 1.0, last = 1.0 + rkl.mu_tilde(1) * z;
    for (int j = 2; j <= s; ++j) {
      const double next = Rkl1::mu(j) * last + Rkl1::nu(j) * older + rkl.mu_tilde(j) * z * last;
      older = last;
      last = next;
    }
    EXPECT_NEAR(last, std::exp(z), 1e-12) << s;  // first order: error O(z^2)
  }
}

TEST(Rkl1, StableStepOnTheLatticeLaplacianIsTheLegendreBound) {
  const Lattice lat;
  std::vector<double> f(lat.n * lat.n);
  std::uint64_t seed = 12345;
  for (auto& v : f)
    v = static_cast<double>((seed = seed * 6364136223846793005ULL + 1442695040888963407ULL) >> 11) * 0x1.0p-53 - 0.5;
  for (int s : {1, 3, 5}) {
    const double bound = Rkl1{s}.gain() * 2.0 / lat.lambda;  // (s^2 + s) / lambda_max
    EXPECT_LT(max_abs(lat.run(f, s, 0.95 * bound, 400)), 0.5) << s << " stages";  // bounded (|f| <= 0.5 at the start)
    EXPECT_GT(max_abs(lat.run(f, s, 1.05 * bound, 400)), 1e3) << s << " stages";  // blows up
  }
}

TEST(Rkl1, SmoothModeDecaysAtTheLaplacianRate) {
  // A long-wave mode cos(2 pi a / n) decays at the rate lambda(k) of its symbol; four
  // stages at 8 forward-Euler steps match exp(-lambda(k) t) to first order in tau.
  const Lattice lat;
  std::vector<double> f(lat.n * lat.n), Lf(f.size());
  for (int a = 0; a < lat.n; ++a)
    for (int b = 0; b < lat.n; ++b) f[a * lat.n + b] = std::cos(2 * std::numbers::pi * a / lat.n);
  lat.apply(f, Lf);
  const double rate = -Lf[0] / f[0];  // lambda(k) of the mode
  ASSERT_GT(rate, 0.0);
  const double tau = 8.0 * 2.0 / lat.lambda;  // beyond forward Euler's bound, inside 4 stages' (10)
  const int steps = 20;
  const auto g = lat.run(f, 4, tau, steps);
  const double exact = std::exp(-rate * tau * steps);
  // One step's first-order error relative to the decay: (rate tau)^2 / 2 per step,
  // rate tau = 0.08 here.
  EXPECT_NEAR(g[0], exact, steps * 0.5 * std::pow(rate * tau, 2) * exact) << rate * tau;
}
