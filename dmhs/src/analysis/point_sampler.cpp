#include "analysis/point_sampler.hpp"

#include <algorithm>
#include <cmath>

#include "sph/kernels.hpp"

namespace dmhs {

PointSampler::PointSampler(std::vector<double> x, std::vector<double> y, double length, double support,
                           SamplingOrder order)
    : x_(std::move(x)), y_(std::move(y)), length_(length), support_(support), order_(order) {}

namespace {

// The constant term of the first-order weighted least-squares fit, from the moment
// matrix M (symmetric 3x3, scaled offsets) and the right-hand side b; false when M is
// too ill-conditioned to trust (Shepard then). Cramer's rule on the first column of
// M^{-1}: a = (C00 b0 + C01 b1 + C02 b2) / det, C the cofactors.
struct LinearFit {
  double c0 = 0, c1 = 0, c2 = 0;  // first row of M^{-1}
  bool ok = false;
};

LinearFit linear_fit(const double M[3][3]) {
  const double C00 = M[1][1] * M[2][2] - M[1][2] * M[2][1];
  const double C01 = -(M[1][0] * M[2][2] - M[1][2] * M[2][0]);
  const double C02 = M[1][0] * M[2][1] - M[1][1] * M[2][0];
  const double det = M[0][0] * C00 + M[0][1] * C01 + M[0][2] * C02;
  // The offsets' own 2x2 moment block C00 (per unit weight squared) measures how
  // well the support spans both directions: on a full support it is ~(0.1 M00)^2;
  // a support with fluid along a single line makes it vanish.
  LinearFit f;
  if (!(M[0][0] > 0) || !(C00 > 1e-6 * M[0][0] * M[0][0]) || !(std::abs(det) > 1e-9 * M[0][0] * M[0][0] * M[0][0]))
    return f;
  f.c0 = C00 / det;
  f.c1 = C01 / det;
  f.c2 = C02 / det;
  f.ok = true;
  return f;
}

}  // namespace

SampledFields PointSampler::sample(const ParticleSet& ps, const std::vector<double>* tau) const {
  // Bin the fluid particles into square cells of one support (x periodic). Only the
  // band of the sample points widened by one support can contribute: the grid spans
  // that band, not the particles' extent (which a blowing-up run can make absurd
  // before the stability guard stops it).
  const double h = support_;
  double ylo = 0, yhi = 0;
  if (!y_.empty()) {
    const auto [lo, hi] = std::minmax_element(y_.begin(), y_.end());
    ylo = *lo - h;
    yhi = *hi + h;
  }
  const int ncx = std::max(1, static_cast<int>(std::floor(length_ / h)));
  const int ncy = std::max(1, static_cast<int>(std::floor((yhi - ylo) / h)) + 1);
  const double cw = length_ / ncx;
  auto cx = [&](double x) { return std::clamp(static_cast<int>(x / cw), 0, ncx - 1); };
  auto cy = [&](double y) { return std::clamp(static_cast<int>((y - ylo) / h), 0, ncy - 1); };
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(ncx) * ncy);
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid && ps.y[i] >= ylo && ps.y[i] <= yhi)
      cells[static_cast<std::size_t>(cy(ps.y[i])) * ncx + cx(ps.x[i])].push_back(static_cast<std::uint32_t>(i));

  const WendlandC2 k(support_);
  const std::size_t n = x_.size();
  SampledFields f;
  f.u.assign(n, 0.0);
  f.v.assign(n, 0.0);
  f.p.assign(n, 0.0);
  f.tau.assign(n, 0.0);
  f.weight.assign(n, 0.0);
  const double rc2 = support_ * support_, L = length_;
  const bool linear = order_ == SamplingOrder::linear;
  const int moments = linear ? 3 : 1;  // Shepard needs only the zeroth moments
  long long fallbacks = 0;
#pragma omp parallel for schedule(static) reduction(+ : fallbacks)
  for (std::size_t s = 0; s < n; ++s) {
    const double xs = x_[s], ys = y_[s];
    const int ix = cx(xs), iy = cy(ys);
    // b[field][0..2] = sum w q f; M = sum w q q^T, q = (1, dx/h, dy/h) (offsets x_j - x_s)
    double M[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    double b[4][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    for (int oy = -1; oy <= 1; ++oy) {
      const int jy = iy + oy;
      if (jy < 0 || jy >= ncy) continue;
      for (int ox = -1; ox <= 1; ++ox) {
        if (ncx < 3 && ox != 0) continue;
        const int jx = ((ix + ox) % ncx + ncx) % ncx;
        for (std::uint32_t j : cells[static_cast<std::size_t>(jy) * ncx + jx]) {
          double dx = ps.x[j] - xs;
          if (dx > 0.5 * L) dx -= L;
          else if (dx < -0.5 * L) dx += L;
          const double dy = ps.y[j] - ys, r2 = dx * dx + dy * dy;
          if (r2 >= rc2) continue;
          const double w = ps.m[j] / ps.rho[j] * k.W(std::sqrt(r2));
          const double q[3] = {1.0, dx / h, dy / h};
          const double fj[4] = {ps.vx[j], ps.vy[j], ps.p[j], tau ? (*tau)[j] : 0.0};
          for (int a = 0; a < moments; ++a) {
            for (int c = 0; c < moments; ++c) M[a][c] += w * q[a] * q[c];
            for (int g = 0; g < 4; ++g) b[g][a] += w * q[a] * fj[g];
          }
        }
      }
    }
    const double sw = M[0][0];
    f.weight[s] = sw;
    if (!(sw > 0)) continue;
    double out[4];
    const LinearFit fit = linear ? linear_fit(M) : LinearFit{};
    if (fit.ok) {
      for (int g = 0; g < 4; ++g) out[g] = fit.c0 * b[g][0] + fit.c1 * b[g][1] + fit.c2 * b[g][2];
    } else {
      if (linear) ++fallbacks;
      for (int g = 0; g < 4; ++g) out[g] = b[g][0] / sw;
    }
    f.u[s] = out[0];
    f.v[s] = out[1];
    f.p[s] = out[2];
    f.tau[s] = out[3];
  }
  f.shepard_fallbacks = fallbacks;
  return f;
}

}  // namespace dmhs
