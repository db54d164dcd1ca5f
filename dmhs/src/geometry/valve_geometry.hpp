#pragma once
// Analytic description of the paper's 2D bicuspid valve, shared by the particle
// generator and the mesh generator (through the exported boundary curves):
//
//   * a channel |y| < Z, periodic in x with length Lx;
//   * a circular chamber (sinus) of radius R > Z centred on the axis at
//     (x_c, 0), x_c = Lx/2; it meets the channel walls at the junctions
//     x_c -/+ a, a = sqrt(R^2 - Z^2);
//   * two rigid leaflets of length L and thickness t: a plate (the centre segment
//     of length L widened by t/2 on each side) with a flat root face and a round
//     tip (a disc of radius t/2 about the segment's end), rooted on the walls at the
//     upstream junction (x_c - a, +-(Z - t/2)) and pointing downstream, tilted
//     towards the axis by the opening angle theta (theta = 0: parallel to the
//     axis, the paper's fixed open membrane);
//   * at each leaflet root, a fillet of radius r_f (default 1 mm) filling the
//     wedge between the leaflet's outer face (the channel line y = +-Z) and the
//     chamber wall: without it the wall and the leaflet meet only at the junction
//     point, and particles squeeze through that point.
//
// The fluid is the union of channel and chamber minus the leaflets. Queries:
// region, signed distance to the nearest boundary (positive in the fluid) and
// the unit normal of that boundary pointing into the fluid. Distances to the
// walls are exact (nearest point on the straight walls and arcs, junction
// corners included); the leaflet distance is exact as well. (A round root would
// touch the channel wall tangentially and leave a cusp that traps particles.)
#include <array>
#include <vector>

#include "scene/valve_spec.hpp"

namespace dmhs {


enum class Region { fluid, wall, leaflet };
/// The piece of the channel-and-chamber wall a point is nearest to.
enum class WallPiece { flat, chamber, fillet, corner };

struct Vec2 {
  double x = 0, y = 0;
};

struct BoundaryQuery {
  double distance = 0;  // signed distance to the nearest boundary: > 0 in the fluid [m]
  Vec2 normal;          // unit normal of that boundary, pointing into the fluid
  Vec2 nearest;         // nearest boundary point (x unwrapped near the query point) [m]
  Region region = Region::fluid;
  bool leaflet = false; // the nearest boundary is a leaflet surface
};

/// A boundary curve sampled as a polyline (closed == true: first point repeated implicitly).
struct BoundaryCurve {
  const char* name;
  std::vector<Vec2> points;
  bool closed = false;
};

class ValveGeometry {
 public:
  /// Throws std::invalid_argument naming the parameter for an impossible shape.
  explicit ValveGeometry(const ValveSpec& s);

  const ValveSpec& spec() const { return s_; }
  double chamber_x() const { return xc_; }
  double junction_half_span() const { return a_; }  // a = sqrt(R^2 - Z^2)
  /// Root and tip of the centre segment of leaflet k (0: upper, 1: lower).
  /// The root is the centre of the face where the free leaflet leaves its support
  /// (the clamp of a flexible leaflet).
  Vec2 leaflet_root(int k) const { return root_[k]; }
  Vec2 leaflet_tip(int k) const { return tip_[k]; }
  /// Length b [m] of the leaflet's solid continued behind the root into the wall.
  /// An inclined leaflet (theta > 0) leaves the wall at its outer root corner J; its
  /// inner face meets the wall line b = t cos(theta)/sin(theta) behind the root, and
  /// the solid fills the wedge in between, so that no face meets the wall in an acute
  /// corner (a bare root face would make one of 90 - theta degrees upstream). b is
  /// capped at 4 t (theta >= 14 degrees buries the root face completely); 0 for
  /// theta <= 0.
  double root_extension() const { return root_extension_; }
  /// Start of the leaflet's solid centre segment: root - b e.
  Vec2 leaflet_solid_start(int k) const;

  /// Centre of the root fillet of leaflet k (0: upper, 1: lower); meaningful when
  /// spec().root_fillet_radius > 0.
  Vec2 fillet_centre(int k) const { return fillet_[k].centre; }

  BoundaryQuery query(double x, double y) const;
  Region region(double x, double y) const { return query(x, y).region; }
  /// Which wall piece the nearest wall point (leaflets ignored) lies on; `corner` for
  /// the ends of the pieces (junctions, fillet tangent points).
  WallPiece nearest_wall_piece(double x, double y) const;
  /// Signed distance to the channel-and-chamber walls alone (leaflets ignored): > 0 inside.
  double wall_distance(double x, double y) const;
  /// Signed distance to leaflet k's surface: > 0 outside the leaflet.
  double leaflet_distance(int k, double x, double y) const;

  /// The boundary as polylines with points at most `spacing` apart: lower and upper
  /// walls (channel segments and chamber arcs, one open curve each over one period)
  /// and the two leaflet outlines (closed).
  std::vector<BoundaryCurve> boundary_curves(double spacing) const;

  double wrap_x(double x) const;

  /// The probe points both the particle run and the OpenFOAM case record: one spacing
  /// `dx` beyond each leaflet's tip cap along the leaflet (0: upper, 1: lower; x not
  /// wrapped), then the chamber centre.
  std::array<Vec2, 3> probe_points(double dx) const;
  /// Their names, in the same order (column prefixes of probes.csv on both sides).
  static constexpr std::array<const char*, 3> probe_names() { return {"upper_tip", "lower_tip", "chamber_centre"}; }

 private:
  struct LeafletPoint {
    double distance;  // signed, > 0 outside the leaflet
    Vec2 normal;      // out of the leaflet at the nearest surface point
    Vec2 nearest;
  };
  LeafletPoint leaflet_point(int k, double x, double y) const;
  struct Fillet {
    Vec2 centre, t1, t2;  // fillet circle centre; tangent points on the channel line and the chamber circle
    Vec2 u1, u2;          // unit vectors from the centre to T1 and to T2
  };
  bool in_fillet(double x, double y, int side) const;
  // Nearest point on the wall of side `side` (+1 upper, -1 lower) for x in [0, Lx).
  Vec2 nearest_wall_point(double x, double y, int side) const;
  bool inside_domain(double x, double y) const;

  ValveSpec s_;
  double xc_ = 0, a_ = 0, root_extension_ = 0;
  std::array<Vec2, 2> root_{}, tip_{};
  std::array<Fillet, 2> fillet_{};  // upper, lower
};

}  // namespace dmhs
