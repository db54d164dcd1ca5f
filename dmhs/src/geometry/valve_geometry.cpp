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
  for (int k = 0; k < 2; ++k) {
    const double side = k == 0 ? 1.0 : -1.0;  // upper, lower
    root_[k] = {xc_ - a_, side * (Z - h)};
    tip_[k] = {root_[k].x + s.leaflet_length * std::cos(s.opening_angle),
               root_[k].y - side * s.leaflet_length * std::sin(s.opening_angle)};
  }
}

double ValveGeometry::wrap_x(double x) const {
  x = std::fmod(x, s_.length);
  return x < 0 ? x + s_.length : x;
}

bool ValveGeometry::inside_domain(double x, double y) const {
  x = wrap_x(x);
  const double R = s_.chamber_radius;
  return std::abs(y) < s_.half_width || (x - xc_) * (x - xc_) + y * y < R * R;
}

Vec2 ValveGeometry::nearest_wall_point(double x, double y, int side) const {
  const double Z = s_.half_width, R = s_.chamber_radius;
  const Vec2 p{x, y};
  const Vec2 ju{xc_ - a_, side * Z}, jd{xc_ + a_, side * Z};  // junctions on this side
  // Flat channel wall: x outside (xc - a, xc + a).
  Vec2 flat;
  if (x <= ju.x || x >= jd.x) flat = {x, side * Z};
  else flat = (x - ju.x < jd.x - x) ? ju : jd;
  // Chamber arc on this side: angles with side * sin(phi) >= Z / R.
  Vec2 arc;
  const Vec2 d = sub(p, {xc_, 0.0});
  const double r = norm(d);
  if (r > 0 && side * d.y / r >= Z / R) arc = {xc_ + R * d.x / r, R * d.y / r};
  else if (r == 0) arc = {xc_, side * R};
  else arc = norm(sub(p, ju)) < norm(sub(p, jd)) ? ju : jd;
  return norm(sub(p, flat)) <= norm(sub(p, arc)) ? flat : arc;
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
  const Vec2 r0 = root_[k], seg = sub(tip_[k], r0);
  const double L = norm(seg), h = 0.5 * s_.leaflet_thickness;
  const Vec2 e{seg.x / L, seg.y / L}, n{-e.y, e.x};
  const double a = (x - r0.x) * e.x + (y - r0.y) * e.y, s = (x - r0.x) * n.x + (y - r0.y) * n.y;
  LeafletPoint lp;
  if (a > L) {  // round tip: disc of radius h about the tip
    const double dx = x - tip_[k].x, dy = y - tip_[k].y, r = std::hypot(dx, dy);
    lp.distance = r - h;
    lp.normal = r > 0 ? Vec2{dx / r, dy / r} : e;
  } else if (a < 0) {  // flat root face a = 0, |s| <= h, and its two corners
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
  const bool corner = std::abs(std::abs(w.y) - Z) < 1e-12 * R && std::abs(std::abs(w.x - xc_) - a_) < 1e-12 * R;
  if (corner && dw > 0) {
    const double sgn = inside ? 1.0 : -1.0;
    nw = {sgn * (p.x - w.x) / dw, sgn * (p.y - w.y) / dw};
  } else if (std::abs(std::abs(w.y) - Z) < 1e-12 * R && (w.x <= xc_ - a_ || w.x >= xc_ + a_)) {
    nw = {0.0, -side};  // flat wall
  } else {
    nw = {(xc_ - w.x) / R, -w.y / R};  // arc: towards the chamber centre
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
    // Arc from the upstream junction (angle pi - phi0 mirrored by side) to the downstream one.
    const double a0 = side > 0 ? std::numbers::pi - phi0 : -std::numbers::pi + phi0;
    const double a1 = side > 0 ? phi0 : -phi0;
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
    const Vec2 r0 = root_[k], r1 = tip_[k], seg = sub(r1, r0);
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
