#include "geometry/valve_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace dmhs {

namespace {
double norm(Vec2 v) { return std::hypot(v.x, v.y); }
Vec2 sub(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
}  // namespace

ValveGeometry::ValveGeometry(const ValveSpec& s) : s_(s) {
  check_valve_spec(s);
  const double Z = s.half_width, R = s.chamber_radius;
  xc_ = 0.5 * s.length;
  a_ = std::sqrt(R * R - Z * Z);
  const double h = 0.5 * s.leaflet_thickness;
  if (s.opening_angle > 0)
    root_extension_ = std::min(4.0 * s.leaflet_thickness, s.leaflet_thickness / std::tan(s.opening_angle));
  for (int k = 0; k < 2; ++k) {
    const double side = k == 0 ? 1.0 : -1.0;  // upper, lower
    // Root: the centre of the leaflet's root face, placed so that its outer
    // (sinus-side) face starts at the junction J = (x_c - a, side Z) for any
    // opening angle theta: root = J - h n_out, n_out = (sin theta, side cos theta).
    // (At theta = 0 this is (x_c - a, side (Z - h)), the face flush with the wall.)
    root_[k] = {xc_ - a_ - h * std::sin(s.opening_angle), side * (Z - h * std::cos(s.opening_angle))};
    tip_[k] = {root_[k].x + s.leaflet_length * std::cos(s.opening_angle),
               root_[k].y - side * s.leaflet_length * std::sin(s.opening_angle)};
    // Root fillet on this side: a circle of radius r_f tangent to the channel line
    // y = side Z (at T1, from the chamber side) and internally to the chamber circle
    // (at T2), upstream half of the chamber.
    const double rf = s.root_fillet_radius;
    if (rf > 0) {
      Fillet& f = fillet_[k];
      const double cy = side * (Z + rf), cx = xc_ - std::sqrt((R - rf) * (R - rf) - (Z + rf) * (Z + rf));
      f.centre = {cx, cy};
      f.t1 = {cx, side * Z};
      const double dn = std::hypot(cx - xc_, cy);
      f.t2 = {xc_ + R * (cx - xc_) / dn, R * cy / dn};
      f.u1 = {0.0, -side * 1.0};  // from the centre towards T1
      f.u2 = {(f.t2.x - cx) / rf, (f.t2.y - cy) / rf};
    }
  }
}

Vec2 ValveGeometry::leaflet_solid_start(int k) const {
  const Vec2 seg = sub(tip_[k], root_[k]);
  const double L = norm(seg);
  return {root_[k].x - root_extension_ * seg.x / L, root_[k].y - root_extension_ * seg.y / L};
}

std::array<Vec2, 3> ValveGeometry::probe_points(double dx) const {
  std::array<Vec2, 3> p{};
  const double h = 0.5 * s_.leaflet_thickness;
  for (int k = 0; k < 2; ++k) {
    const Vec2 e = sub(tip_[k], root_[k]);
    const double L = norm(e);
    p[k] = {tip_[k].x + (h + dx) * e.x / L, tip_[k].y + (h + dx) * e.y / L};
  }
  p[2] = {xc_, 0.0};
  return p;
}

double ValveGeometry::wrap_x(double x) const {
  x = std::fmod(x, s_.length);
  return x < 0 ? x + s_.length : x;
}

bool ValveGeometry::in_fillet(double x, double y, int side) const {
  // The curvilinear triangle J - T1 - T2 beyond the channel line on this side,
  // inside the chamber circle, outside the fillet circle, in the fillet's sector.
  const Fillet& f = fillet_[side > 0 ? 0 : 1];
  if (!(s_.root_fillet_radius > 0) || side * y <= s_.half_width) return false;
  const double dx = x - f.centre.x, dy = y - f.centre.y;
  if (dx * dx + dy * dy <= s_.root_fillet_radius * s_.root_fillet_radius) return false;
  // Sector from the direction of T1 (towards the channel line) round through the
  // direction of J to the direction of T2.
  const double c1 = f.u1.x * dy - f.u1.y * dx, c2 = dx * f.u2.y - dy * f.u2.x;  // cross products
  return -side * c1 >= 0 && -side * c2 >= 0 && x <= f.t1.x;
}

bool ValveGeometry::inside_domain(double x, double y) const {
  x = wrap_x(x);
  const double R = s_.chamber_radius;
  const bool open = std::abs(y) < s_.half_width || (x - xc_) * (x - xc_) + y * y < R * R;
  return open && !in_fillet(x, y, y > 0 ? 1 : -1);
}

Vec2 ValveGeometry::nearest_wall_point(double x, double y, int side) const {
  const double Z = s_.half_width, R = s_.chamber_radius;
  const Vec2 p{x, y};
  const Vec2 ju{xc_ - a_, side * Z}, jd{xc_ + a_, side * Z};  // junctions on this side
  // Flat channel wall: x outside (xc - a, xc + a).
  Vec2 flat;
  if (x <= ju.x || x >= jd.x) flat = {x, side * Z};
  else flat = (x - ju.x < jd.x - x) ? ju : jd;
  // Chamber arc on this side, from the upstream end (the fillet's T2, or the
  // junction without a fillet) to the downstream junction.
  const bool fillet = s_.root_fillet_radius > 0;
  const Fillet& f = fillet_[side > 0 ? 0 : 1];
  const Vec2 arc_start = fillet ? f.t2 : ju;
  Vec2 arc;
  const Vec2 d = sub(p, {xc_, 0.0});
  const double r = norm(d);
  // Inside the arc's angular range: beyond the channel line, and downstream of the
  // start point's ray (cross product of the start direction and d has the side's sign).
  const Vec2 s0 = sub(arc_start, {xc_, 0.0});
  const bool beyond_start = side * (s0.x * d.y - s0.y * d.x) <= 0;
  if (r > 0 && side * d.y / r >= Z / R && beyond_start) arc = {xc_ + R * d.x / r, R * d.y / r};
  else if (r == 0) arc = {xc_, side * R};
  else arc = norm(sub(p, arc_start)) < norm(sub(p, jd)) ? arc_start : jd;
  Vec2 best = norm(sub(p, flat)) <= norm(sub(p, arc)) ? flat : arc;
  if (fillet) {
    // Fillet arc from T1 to T2 about its centre: the radial projection when it falls
    // inside the arc's sector, else the nearer end.
    const Vec2 q = sub(p, f.centre);
    const double rq = norm(q);
    Vec2 on;
    const bool in_sector =
        rq > 0 && -side * (f.u1.x * q.y - f.u1.y * q.x) >= 0 && -side * (q.x * f.u2.y - q.y * f.u2.x) >= 0;
    if (in_sector) on = {f.centre.x + s_.root_fillet_radius * q.x / rq, f.centre.y + s_.root_fillet_radius * q.y / rq};
    else on = norm(sub(p, f.t1)) < norm(sub(p, f.t2)) ? f.t1 : f.t2;
    if (norm(sub(p, on)) < norm(sub(p, best))) best = on;
  }
  return best;
}

WallPiece ValveGeometry::nearest_wall_piece(double x, double y) const {
  x = wrap_x(x);
  const Vec2 p{x, y};
  const Vec2 up = nearest_wall_point(x, y, 1), lo = nearest_wall_point(x, y, -1);
  const Vec2 w = norm(sub(p, up)) <= norm(sub(p, lo)) ? up : lo;
  const double Z = s_.half_width, R = s_.chamber_radius, eps = 1e-9 * R;
  const bool on_line = std::abs(std::abs(w.y) - Z) < eps;
  const bool on_circle = std::abs(std::hypot(w.x - xc_, w.y) - R) < eps;
  bool on_fillet = false;
  if (s_.root_fillet_radius > 0)
    for (const Fillet& f : fillet_) on_fillet = on_fillet || std::abs(norm(sub(w, f.centre)) - s_.root_fillet_radius) < eps;
  const int n = int(on_line) + int(on_circle) + int(on_fillet);
  if (n != 1) return WallPiece::corner;  // a junction or a tangent point
  if (on_line) return std::abs(std::abs(w.x - xc_) - a_) < eps ? WallPiece::corner : WallPiece::flat;
  return on_circle ? WallPiece::chamber : WallPiece::fillet;
}

double ValveGeometry::wall_distance(double x, double y) const {
  x = wrap_x(x);
  const Vec2 p{x, y};
  const double d = std::min(norm(sub(p, nearest_wall_point(x, y, 1))), norm(sub(p, nearest_wall_point(x, y, -1))));
  return inside_domain(x, y) ? d : -d;
}

ValveGeometry::LeafletPoint ValveGeometry::leaflet_point(int k, double x, double y) const {
  // Leaflet frame: a along the centre segment from the root, s across (normal n).
  x = wrap_x(x);
  // The solid runs from the buried start a = -b (b = root_extension()) to the tip.
  const Vec2 r0 = root_[k], seg = sub(tip_[k], r0);
  const double L = norm(seg), h = 0.5 * s_.leaflet_thickness, b = root_extension_;
  const Vec2 e{seg.x / L, seg.y / L}, n{-e.y, e.x};
  const double a = (x - r0.x) * e.x + (y - r0.y) * e.y + b, s = (x - r0.x) * n.x + (y - r0.y) * n.y;
  LeafletPoint lp;
  if (a > L + b) {  // round tip: disc of radius h about the tip
    const double dx = x - tip_[k].x, dy = y - tip_[k].y, r = std::hypot(dx, dy);
    lp.distance = r - h;
    lp.normal = r > 0 ? Vec2{dx / r, dy / r} : e;
  } else if (a < 0) {  // flat root face at the solid's start (a = 0 here), |s| <= h, and its two corners
    const double over = std::abs(s) - h;
    if (over <= 0) {
      lp.distance = -a;
      lp.normal = {-e.x, -e.y};
    } else {
      lp.distance = std::hypot(a, over);
      const double sg = s >= 0 ? 1.0 : -1.0;
      lp.normal = {(a * e.x + sg * over * n.x) / lp.distance, (a * e.y + sg * over * n.y) / lp.distance};
    }
  } else {  // the two flat faces
    const double face = std::abs(s) - h;
    // Inside, the root face may be nearer than a flat face.
    if (face < 0 && a < -face) {
      lp.distance = -a;
      lp.normal = {-e.x, -e.y};
    } else {
      lp.distance = face;
      lp.normal = s >= 0 ? n : Vec2{-n.x, -n.y};
    }
  }
  lp.nearest = {x - lp.distance * lp.normal.x, y - lp.distance * lp.normal.y};
  return lp;
}

double ValveGeometry::leaflet_distance(int k, double x, double y) const { return leaflet_point(k, x, y).distance; }

BoundaryQuery ValveGeometry::query(double x, double y) const {
  x = wrap_x(x);
  const double Z = s_.half_width, R = s_.chamber_radius;
  const Vec2 p{x, y};
  BoundaryQuery q;
  const bool inside = inside_domain(x, y);
  // Walls: nearest of the two sides.
  const Vec2 up = nearest_wall_point(x, y, 1), lo = nearest_wall_point(x, y, -1);
  const bool upper = norm(sub(p, up)) <= norm(sub(p, lo));
  const Vec2 w = upper ? up : lo;
  const double dw = norm(sub(p, w));
  const double side = upper ? 1.0 : -1.0;
  Vec2 nw;  // wall normal into the fluid
  // Which piece the nearest point lies on: a junction corner, the flat channel wall,
  // the chamber arc, or else a fillet arc or its end.
  const bool on_line = std::abs(std::abs(w.y) - Z) < 1e-12 * R;
  const bool corner = on_line && std::abs(std::abs(w.x - xc_) - a_) < 1e-12 * R;
  const bool flat = on_line && !corner && (w.x <= xc_ - a_ || w.x >= xc_ + a_);
  const bool on_arc = !on_line && std::abs(std::hypot(w.x - xc_, w.y) - R) < 1e-9 * R;
  if (flat) {
    nw = {0.0, -side};
  } else if (on_arc) {
    nw = {(xc_ - w.x) / R, -w.y / R};  // towards the chamber centre
  } else if (dw > 0) {
    // Corner, fillet arc or its ends: along p - w, into the fluid.
    const double sgn = inside ? 1.0 : -1.0;
    nw = {sgn * (p.x - w.x) / dw, sgn * (p.y - w.y) / dw};
  } else {
    nw = {0.0, -side};
  }
  q.distance = inside ? dw : -dw;
  q.normal = nw;
  q.nearest = w;
  q.region = inside ? Region::fluid : Region::wall;
  // Leaflets.
  for (int k = 0; k < 2; ++k) {
    const double dl = leaflet_distance(k, x, y);
    const bool in_leaflet = dl <= 0;
    if (inside && in_leaflet) q.region = Region::leaflet;
    if (inside && dl < q.distance) {
      const LeafletPoint lp = leaflet_point(k, x, y);
      q.distance = dl;
      q.normal = lp.normal;  // out of the leaflet, into the fluid
      q.nearest = lp.nearest;
      q.leaflet = true;
    }
  }
  return q;
}

std::vector<BoundaryCurve> ValveGeometry::boundary_curves(double spacing) const {
  const double Z = s_.half_width, R = s_.chamber_radius, Lx = s_.length;
  const double phi0 = std::asin(Z / R);
  std::vector<BoundaryCurve> curves;
  for (int side : {-1, 1}) {
    BoundaryCurve c{side < 0 ? "lower_wall" : "upper_wall", {}, false};
    auto line = [&](double x0, double x1) {
      const int n = std::max(1, static_cast<int>(std::ceil((x1 - x0) / spacing)));
      for (int i = 0; i < n; ++i) c.points.push_back({x0 + (x1 - x0) * i / n, side * Z});
    };
    line(0.0, xc_ - a_);
    // Arc from the upstream junction (angle pi - phi0 mirrored by side) to the
    // downstream one; with a root fillet: the seam J - T1 along the leaflet's outer
    // face, the fillet arc T1 - T2, then the chamber arc from T2.
    double a0 = side > 0 ? std::numbers::pi - phi0 : -std::numbers::pi + phi0;
    const double a1 = side > 0 ? phi0 : -phi0;
    if (s_.root_fillet_radius > 0) {
      const Fillet& f = fillet_[side > 0 ? 0 : 1];
      line(xc_ - a_, f.t1.x);
      const double b0 = std::atan2(f.u1.y, f.u1.x);
      double b1 = std::atan2(f.u2.y, f.u2.x);
      // Turn from T1 towards T2 through the side of J (counter-clockwise on the lower side).
      if (side < 0 && b1 < b0) b1 += 2 * std::numbers::pi;
      if (side > 0 && b1 > b0) b1 -= 2 * std::numbers::pi;
      const int nf = std::max(2, static_cast<int>(std::ceil(std::abs(b1 - b0) * s_.root_fillet_radius / spacing)));
      for (int i = 0; i < nf; ++i) {
        const double phi = b0 + (b1 - b0) * i / nf;
        c.points.push_back({f.centre.x + s_.root_fillet_radius * std::cos(phi),
                            f.centre.y + s_.root_fillet_radius * std::sin(phi)});
      }
      a0 = std::atan2(f.t2.y, f.t2.x - xc_);
    }
    const int n = std::max(2, static_cast<int>(std::ceil(std::abs(a1 - a0) * R / spacing)));
    for (int i = 0; i < n; ++i) {
      const double phi = a0 + (a1 - a0) * i / n;
      c.points.push_back({xc_ + R * std::cos(phi), R * std::sin(phi)});
    }
    line(xc_ + a_, Lx);
    c.points.push_back({Lx, side * Z});
    curves.push_back(std::move(c));
  }
  const double h = 0.5 * s_.leaflet_thickness;
  for (int k = 0; k < 2; ++k) {
    BoundaryCurve c{k == 0 ? "upper_leaflet" : "lower_leaflet", {}, true};
    const Vec2 r0 = leaflet_solid_start(k), r1 = tip_[k], seg = sub(r1, r0);
    const double L = norm(seg), ang = std::atan2(seg.y, seg.x);
    const Vec2 nrm{-seg.y / L, seg.x / L};
    const int ns = std::max(1, static_cast<int>(std::ceil(L / spacing)));
    const int nc = std::max(4, static_cast<int>(std::ceil(std::numbers::pi * h / spacing)));
    for (int i = 0; i < ns; ++i) c.points.push_back({r0.x - h * nrm.x + seg.x * i / ns, r0.y - h * nrm.y + seg.y * i / ns});
    for (int i = 0; i < nc; ++i) {  // tip cap
      const double phi = ang - 0.5 * std::numbers::pi + std::numbers::pi * i / nc;
      c.points.push_back({r1.x + h * std::cos(phi), r1.y + h * std::sin(phi)});
    }
    for (int i = 0; i < ns; ++i) c.points.push_back({r1.x + h * nrm.x - seg.x * i / ns, r1.y + h * nrm.y - seg.y * i / ns});
    const int nr = std::max(1, static_cast<int>(std::ceil(2 * h / spacing)));
    for (int i = 0; i < nr; ++i)  // flat root face
      c.points.push_back({r0.x + h * nrm.x - 2 * h * nrm.x * i / nr, r0.y + h * nrm.y - 2 * h * nrm.y * i / nr});
    curves.push_back(std::move(c));
  }
  return curves;
}

}  // namespace dmhs
