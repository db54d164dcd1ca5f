#pragma once
#include <algorithm>
#include <cmath>

namespace dmhs {

/// Tait equation of state  p = B [(rho/rho0)^gamma - 1] + p_b,  B = rho0 c0^2 / gamma.
struct TaitEos {
  double rho0, B, gamma, p_background;
  double pressure(double rho) const { return B * (power(rho / rho0) - 1.0) + p_background; }
  /// (rho/rho0)^gamma; the usual gamma = 7 and 1 by multiplication (std::pow costs as
  /// much as a pair interaction and is called once per particle and step).
  double power(double r) const {
    if (gamma == 7.0) {
      const double r2 = r * r;
      return r2 * r2 * r2 * r;
    }
    if (gamma == 1.0) return r;
    return std::pow(r, gamma);
  }
  /// Inverse, used for wall particles whose pressure is extrapolated.
  double density(double p) const {
    const double r = std::max((p - p_background) / B + 1.0, 1e-6);
    return rho0 * std::pow(r, 1.0 / gamma);
  }
};

}  // namespace dmhs
