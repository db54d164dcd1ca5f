#pragma once
// Analytic description of the periodic plane channel: fluid for -Z < y < Z,
// walls beyond, periodic in x with length Lx.
#include <cmath>

namespace dmhs {

struct ChannelGeometry {
  double half_width;  // Z [m]
  double length;      // Lx [m]

  /// Signed distance to the nearest wall: positive in the fluid, negative inside a wall [m].
  double signed_distance(double /*x*/, double y) const { return half_width - std::abs(y); }
  bool in_fluid(double x, double y) const { return signed_distance(x, y) > 0.0; }
  /// Unit normal of the nearest wall, pointing into the fluid.
  void wall_normal(double /*x*/, double y, double& nx, double& ny) const {
    nx = 0.0;
    ny = y < 0.0 ? 1.0 : -1.0;
  }
  /// Map x into [0, Lx).
  double wrap_x(double x) const {
    x = std::fmod(x, length);
    return x < 0.0 ? x + length : x;
  }
  /// Minimum-image separation along x.
  double min_image_dx(double dx) const {
    if (dx > 0.5 * length) return dx - length;
    if (dx < -0.5 * length) return dx + length;
    return dx;
  }
};

}  // namespace dmhs
