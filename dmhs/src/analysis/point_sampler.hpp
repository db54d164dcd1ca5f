#pragma once
// Eulerian sampling of the particle fields at fixed points, over the fluid particles
// within one kernel support of x_s (Wendland C2, weights w_j = V_j W(x_s - x_j),
// V_j = m_j / rho_j):
//   shepard  f(x_s) = sum_j w_j f_j / sum_j w_j: zeroth order, exact for constants;
//            next to a wall the one-sided support biases it by |grad f| times the
//            offset of the weighted centroid (up to ~r_c/3);
//   linear   moving least squares of first order: f(x_s) = a, the constant of the
//            weighted fit f_j ~ a + b . (x_j - x_s), i.e. a = e_0 . M^{-1} sum_j w_j
//            q_j f_j with q_j = (1, (x_j - x_s)/r_c) and M = sum_j w_j q_j q_j^T:
//            exact for linear fields on any support that is not degenerate,
//            next to a wall too. Where M is ill-conditioned (a support with fluid
//            along one line only, or almost none) the point falls back to Shepard.
// Used for probes at fixed points and for time averages, which must be taken at fixed
// places, not following particles.
#include <vector>

#include "particles/particle_set.hpp"

namespace dmhs {

struct SampledFields {
  std::vector<double> u, v, p, tau;  // [m/s], [Pa]
  std::vector<double> weight;        // sum_j V_j W: ~1 where the support is full of fluid, 0 if empty
  long long shepard_fallbacks = 0;   // linear order only: points sampled by Shepard instead
};

enum class SamplingOrder { shepard, linear };

class PointSampler {
 public:
  PointSampler(std::vector<double> x, std::vector<double> y, double length, double support,
               SamplingOrder order = SamplingOrder::shepard);

  std::size_t size() const { return x_.size(); }
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  SamplingOrder order() const { return order_; }
  /// Interpolate velocity, pressure and, where given, the shear stress tau (one value
  /// per particle, analysis/shear_stress.hpp; else the sampled tau is 0) at the points.
  SampledFields sample(const ParticleSet& ps, const std::vector<double>* tau = nullptr) const;

 private:
  std::vector<double> x_, y_;
  double length_, support_;
  SamplingOrder order_;
};

}  // namespace dmhs
