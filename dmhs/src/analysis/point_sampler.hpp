#pragma once
// Eulerian sampling of the particle fields at fixed points: the Shepard
// interpolation
//   f(x_s) = sum_j V_j f_j W(x_s - x_j) / sum_j V_j W(x_s - x_j),   V_j = m_j / rho_j,
// over the fluid particles within one kernel support of x_s (Wendland C2). Used
// for probes at fixed points and for time averages, which must be taken at fixed
// places, not following particles.
#include <vector>

#include "particles/particle_set.hpp"

namespace dmhs {

struct SampledFields {
  std::vector<double> u, v, p, tau;  // [m/s], [Pa]
  std::vector<double> weight;        // sum_j V_j W: ~1 where the support is full of fluid, 0 if empty
};

class PointSampler {
 public:
  PointSampler(std::vector<double> x, std::vector<double> y, double length, double support);

  std::size_t size() const { return x_.size(); }
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  /// Interpolate velocity, pressure and ps.tau (whatever it holds) at the points.
  SampledFields sample(const ParticleSet& ps) const;

 private:
  std::vector<double> x_, y_;
  double length_, support_;
};

}  // namespace dmhs
