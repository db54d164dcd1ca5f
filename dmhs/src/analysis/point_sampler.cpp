#include "analysis/point_sampler.hpp"

#include <algorithm>
#include <cmath>

#include "sph/kernels.hpp"

namespace dmhs {

PointSampler::PointSampler(std::vector<double> x, std::vector<double> y, double length, double support)
    : x_(std::move(x)), y_(std::move(y)), length_(length), support_(support) {}

SampledFields PointSampler::sample(const ParticleSet& ps) const {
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
#pragma omp parallel for schedule(static)
  for (std::size_t s = 0; s < n; ++s) {
    const double xs = x_[s], ys = y_[s];
    const int ix = cx(xs), iy = cy(ys);
    double sw = 0, su = 0, sv = 0, sp = 0, st = 0;
    for (int oy = -1; oy <= 1; ++oy) {
      const int jy = iy + oy;
      if (jy < 0 || jy >= ncy) continue;
      for (int ox = -1; ox <= 1; ++ox) {
        if (ncx < 3 && ox != 0) continue;
        const int jx = ((ix + ox) % ncx + ncx) % ncx;
        for (std::uint32_t j : cells[static_cast<std::size_t>(jy) * ncx + jx]) {
          double dx = xs - ps.x[j];
          if (dx > 0.5 * L) dx -= L;
          else if (dx < -0.5 * L) dx += L;
          const double dy = ys - ps.y[j], r2 = dx * dx + dy * dy;
          if (r2 >= rc2) continue;
          const double w = ps.m[j] / ps.rho[j] * k.W(std::sqrt(r2));
          sw += w;
          su += w * ps.vx[j];
          sv += w * ps.vy[j];
          sp += w * ps.p[j];
          st += w * ps.tau[j];
        }
      }
    }
    f.weight[s] = sw;
    if (sw > 0) {
      f.u[s] = su / sw;
      f.v[s] = sv / sw;
      f.p[s] = sp / sw;
      f.tau[s] = st / sw;
    }
  }
  return f;
}

}  // namespace dmhs
