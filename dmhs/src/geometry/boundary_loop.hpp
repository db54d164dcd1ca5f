#pragma once
// The fluid domain's outline over one period as exact primitives (straight segments
// and circular arcs), one closed counter-clockwise loop: the lower wall from
// (0, -Z) to (Lx, -Z), the outlet section x = Lx, the upper wall back to (0, Z),
// the inlet section x = 0. This is what the mesh generator (openfoam_cases/) meshes,
// so that mesh and particles see the same shapes; every segment carries the patch
// it belongs to.
#include <string>
#include <vector>

#include "geometry/valve_geometry.hpp"

namespace dmhs {

struct BoundarySegment {
  enum class Kind { line, arc };
  Kind kind = Kind::line;
  Vec2 from, to;
  Vec2 centre;       // arc only
  bool ccw = true;   // arc only: counter-clockwise from `from` to `to` about `centre`
  std::string patch;  // "walls", "leaflets", "inlet" or "outlet"

  /// Point at parameter s in [0, 1] along the segment (uniform in angle on arcs).
  Vec2 at(double s) const;
  /// Signed sweep angle of an arc [rad] (positive counter-clockwise), 0 for a line.
  double sweep() const;
  double length() const;
};

/// Area enclosed by a closed loop [m^2] (exact for lines and arcs:
/// A = 1/2 sum of the integrals of x dy - y dx; an arc of radius r about (cx, cy) from
/// angle a0 to a1 contributes r^2 (a1 - a0) + r (cx (sin a1 - sin a0) - cy (cos a1 - cos a0))).
double loop_area(const std::vector<BoundarySegment>& loop);

/// The plane channel |y| < Z, 0 <= x <= Lx.
std::vector<BoundarySegment> channel_boundary_loop(double half_width, double length);

/// The valve: channel, chamber arcs, root fillets and both leaflets (plates with a
/// flat root face and a round tip). Needs root fillets (without them the pocket
/// beside a leaflet touches the channel only at the junction point, and the loop is
/// not simple) and leaflets parallel to the axis: throws std::invalid_argument
/// naming the parameter otherwise. The straight channel runs from x_in to x_out
/// (default: one period, 0 to Lx; an inlet/outlet set-up may extend it, x_in <= the
/// upstream junction, x_out >= the downstream one).
std::vector<BoundarySegment> valve_boundary_loop(const ValveGeometry& g, double x_in = 0, double x_out = -1);

}  // namespace dmhs
