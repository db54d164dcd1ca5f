#include "geometry/boundary_loop.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace dmhs {

namespace {
BoundarySegment line(Vec2 a, Vec2 b, const char* patch) {
  BoundarySegment s;
  s.kind = BoundarySegment::Kind::line;
  s.from = a;
  s.to = b;
  s.patch = patch;
  return s;
}
BoundarySegment arc(Vec2 a, Vec2 b, Vec2 c, bool ccw, const char* patch) {
  BoundarySegment s = line(a, b, patch);
  s.kind = BoundarySegment::Kind::arc;
  s.centre = c;
  s.ccw = ccw;
  return s;
}
}  // namespace

double BoundarySegment::sweep() const {
  if (kind == Kind::line) return 0.0;
  const double a0 = std::atan2(from.y - centre.y, from.x - centre.x);
  const double a1 = std::atan2(to.y - centre.y, to.x - centre.x);
  double d = a1 - a0;
  const double two_pi = 2 * std::numbers::pi;
  if (ccw)
    while (d <= 0) d += two_pi;
  else
    while (d >= 0) d -= two_pi;
  return d;
}

Vec2 BoundarySegment::at(double s) const {
  if (kind == Kind::line) return {from.x + s * (to.x - from.x), from.y + s * (to.y - from.y)};
  const double r = std::hypot(from.x - centre.x, from.y - centre.y);
  const double phi = std::atan2(from.y - centre.y, from.x - centre.x) + s * sweep();
  return {centre.x + r * std::cos(phi), centre.y + r * std::sin(phi)};
}

double BoundarySegment::length() const {
  if (kind == Kind::line) return std::hypot(to.x - from.x, to.y - from.y);
  return std::hypot(from.x - centre.x, from.y - centre.y) * std::abs(sweep());
}

double loop_area(const std::vector<BoundarySegment>& loop) {
  double twice = 0;
  for (const auto& s : loop) {
    if (s.kind == BoundarySegment::Kind::line) {
      twice += s.from.x * s.to.y - s.to.x * s.from.y;
      continue;
    }
    const double r = std::hypot(s.from.x - s.centre.x, s.from.y - s.centre.y);
    const double a0 = std::atan2(s.from.y - s.centre.y, s.from.x - s.centre.x), a1 = a0 + s.sweep();
    twice += r * r * (a1 - a0) +
             r * (s.centre.x * (std::sin(a1) - std::sin(a0)) - s.centre.y * (std::cos(a1) - std::cos(a0)));
  }
  return 0.5 * twice;
}

std::vector<BoundarySegment> channel_boundary_loop(double Z, double Lx) {
  return {line({0, -Z}, {Lx, -Z}, "walls"), line({Lx, -Z}, {Lx, Z}, "outlet"), line({Lx, Z}, {0, Z}, "walls"),
          line({0, Z}, {0, -Z}, "inlet")};
}

std::vector<BoundarySegment> valve_boundary_loop(const ValveGeometry& g, double x_in, double x_out) {
  const ValveSpec& s = g.spec();
  if (!(s.root_fillet_radius > 0))
    throw std::invalid_argument(
        "valve.root_fillet_radius = 0: the mesh needs root fillets (allowed (0, (R - Z)/4] m); without them the pocket "
        "beside each leaflet meets the channel only at the junction point");
  if (s.opening_angle != 0)
    throw std::invalid_argument("valve.opening_angle: the mesh generator handles leaflets parallel to the axis only "
                                "(allowed 0)");
  const double Z = s.half_width, t = s.leaflet_thickness, h = 0.5 * t;
  const double J = g.chamber_x() - g.junction_half_span(), D = g.chamber_x() + g.junction_half_span();
  const double X0 = x_in, Lx = x_out < 0 ? s.length : x_out;
  if (!(X0 < J) || !(Lx > D))
    throw std::invalid_argument("the channel must reach beyond both junctions: allowed x_in < " + std::to_string(J) +
                                " m and x_out > " + std::to_string(D) + " m");
  const double tipx = g.leaflet_tip(1).x;
  const Vec2 fc = g.fillet_centre(1);  // lower fillet centre (x_T1, -Z - r_f)
  const Vec2 t1{fc.x, -Z};
  const Vec2 chamber{g.chamber_x(), 0.0};
  const double dn = std::hypot(fc.x - chamber.x, fc.y - chamber.y);
  const Vec2 t2{chamber.x + s.chamber_radius * (fc.x - chamber.x) / dn, s.chamber_radius * fc.y / dn};
  // Lower side, left to right (fluid above the segments' left-hand side).
  std::vector<BoundarySegment> lower = {
      line({X0, -Z}, {J, -Z}, "walls"),
      line({J, -Z}, {J, -Z + t}, "leaflets"),                             // root face
      line({J, -Z + t}, {tipx, -Z + t}, "leaflets"),                      // face towards the axis
      arc({tipx, -Z + t}, {tipx, -Z}, {tipx, -Z + h}, false, "leaflets"),  // round tip
      line({tipx, -Z}, t1, "leaflets"),                                   // outer face, back to the fillet
      arc(t1, t2, fc, true, "walls"),                                     // root fillet
      arc(t2, {D, -Z}, chamber, true, "walls"),                           // chamber arc
      line({D, -Z}, {Lx, -Z}, "walls"),
  };
  std::vector<BoundarySegment> loop = lower;
  loop.push_back(line({Lx, -Z}, {Lx, Z}, "outlet"));
  // Upper side: the mirror image, right to left (mirroring and reversing keep the sense of the arcs).
  for (auto it = lower.rbegin(); it != lower.rend(); ++it) {
    BoundarySegment m = *it;
    m.from = {it->to.x, -it->to.y};
    m.to = {it->from.x, -it->from.y};
    m.centre = {it->centre.x, -it->centre.y};
    loop.push_back(m);
  }
  loop.push_back(line({X0, Z}, {X0, -Z}, "inlet"));
  return loop;
}

}  // namespace dmhs
