// Valve geometry queries against hand-computed points (defaults: Z = 12.5 mm,
// R = 21.5 mm, L = 16 mm, t = 1 mm, Lx = 86 mm, chamber centre x_c = 43 mm,
// junction half-span a = sqrt(R^2 - Z^2) = 17.493 mm).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "geometry/valve_geometry.hpp"

using namespace dmhs;

namespace {
const ValveGeometry g{ValveSpec{}};
const double Z = 0.0125, R = 0.0215, xc = 0.043, t = 0.001;
const double a = std::sqrt(R * R - Z * Z);
constexpr double tol = 1e-12;
}  // namespace

TEST(ValveGeometry, ChannelPointsAndWalls) {
  auto q = g.query(0.005, 0.0);
  EXPECT_EQ(q.region, Region::fluid);
  EXPECT_NEAR(q.distance, Z, tol);
  EXPECT_NEAR(std::abs(q.normal.y), 1.0, tol);
  q = g.query(0.005, 0.010);
  EXPECT_NEAR(q.distance, Z - 0.010, tol);
  EXPECT_NEAR(q.normal.x, 0.0, tol);
  EXPECT_NEAR(q.normal.y, -1.0, tol);  // the upper wall's normal points down, into the fluid
  q = g.query(0.005, 0.013);
  EXPECT_EQ(q.region, Region::wall);
  EXPECT_NEAR(q.distance, -0.0005, tol);
  EXPECT_NEAR(q.normal.y, -1.0, tol);
  q = g.query(0.080, -0.0126);
  EXPECT_EQ(q.region, Region::wall);
  EXPECT_NEAR(q.distance, -0.0001, tol);
  EXPECT_NEAR(q.normal.y, 1.0, tol);
}

TEST(ValveGeometry, ChamberArcDistancesAndNormals) {
  auto q = g.query(xc, 0.020);  // on the axis of the chamber, 1.5 mm below the top of the arc
  EXPECT_EQ(q.region, Region::fluid);
  EXPECT_NEAR(q.distance, R - 0.020, tol);
  EXPECT_NEAR(q.normal.x, 0.0, tol);
  EXPECT_NEAR(q.normal.y, -1.0, tol);
  const double c = std::cos(std::numbers::pi / 4), s = std::sin(std::numbers::pi / 4);
  q = g.query(xc + 0.0225 * c, 0.0225 * s);  // 1 mm outside the arc at 45 degrees
  EXPECT_EQ(q.region, Region::wall);
  EXPECT_NEAR(q.distance, -0.001, tol);
  EXPECT_NEAR(q.normal.x, -c, 1e-9);
  EXPECT_NEAR(q.normal.y, -s, 1e-9);
  q = g.query(xc + 0.0205 * c, -0.0205 * s);  // 1 mm inside, lower arc
  EXPECT_NEAR(q.distance, 0.001, tol);
  EXPECT_NEAR(q.normal.x, -c, 1e-9);
  EXPECT_NEAR(q.normal.y, s, 1e-9);
}

TEST(ValveGeometry, JunctionCornerIsTheNearestPointInItsFan) {
  // Downstream upper junction J = (x_c + a, Z): the fluid points between the flat-wall
  // normal (0, -1) and the arc normal (-a, -Z)/R have J as their nearest boundary point.
  const double bx = -a / R, by = -1.0 - Z / R, bn = std::hypot(bx, by);
  const double nx = bx / bn, ny = by / bn;  // bisector of the fan
  const auto q = g.query(xc + a + 0.002 * nx, Z + 0.002 * ny);
  EXPECT_EQ(q.region, Region::fluid);
  EXPECT_NEAR(q.distance, 0.002, 1e-12);
  EXPECT_NEAR(q.normal.x, nx, 1e-9);
  EXPECT_NEAR(q.normal.y, ny, 1e-9);
  EXPECT_NEAR(q.nearest.x, xc + a, 1e-12);
  EXPECT_NEAR(q.nearest.y, Z, 1e-12);
}

TEST(ValveGeometry, LeafletsArePlatesWithFlatRootAndRoundTipAtTheUpstreamJunction) {
  EXPECT_NEAR(g.leaflet_root(0).x, xc - a, tol);
  EXPECT_NEAR(g.leaflet_root(0).y, Z - t / 2, tol);
  EXPECT_NEAR(g.leaflet_tip(1).x, xc - a + 0.016, tol);
  EXPECT_NEAR(g.leaflet_tip(1).y, -Z + t / 2, tol);
  // Above the upper leaflet, in the sinus: 0.5 mm above its top face y = Z.
  auto q = g.query(xc - 0.010, Z + 0.0005);
  EXPECT_EQ(q.region, Region::fluid);
  EXPECT_TRUE(q.leaflet);
  EXPECT_NEAR(q.distance, 0.0005, tol);
  EXPECT_NEAR(q.normal.y, 1.0, tol);
  // Inside the leaflet.
  q = g.query(xc - 0.010, Z - 0.0005);
  EXPECT_EQ(q.region, Region::leaflet);
  EXPECT_NEAR(q.distance, -0.0005, tol);
  // Chamber centre: nearest boundary is the round tip of a leaflet, 1.5 mm upstream.
  const double tip_x = xc - a + 0.016;
  q = g.query(xc, 0.0);
  EXPECT_TRUE(q.leaflet);
  EXPECT_NEAR(q.distance, std::hypot(xc - tip_x, Z - t / 2) - t / 2, tol);
  // Below the lower leaflet near its root, the face y = -Z + t.
  q = g.query(xc - a + 0.004, -Z + t + 0.0002);
  EXPECT_NEAR(q.distance, 0.0002, tol);
  EXPECT_NEAR(q.normal.y, 1.0, tol);
  // Upstream of the upper leaflet's flat root face x = xc - a (it spans Z - t < y < Z).
  q = g.query(xc - a - 0.0003, Z - 0.4 * t);
  EXPECT_TRUE(q.leaflet);
  EXPECT_NEAR(q.distance, 0.0003, tol);
  EXPECT_NEAR(q.normal.x, -1.0, tol);
  // Below the root face's lower corner (xc - a, Z - t): distance to the corner.
  q = g.query(xc - a - 0.0003, Z - t - 0.0004);
  EXPECT_NEAR(q.distance, 0.0005, tol);
  EXPECT_NEAR(q.normal.x, -0.6, tol);
  EXPECT_NEAR(q.normal.y, -0.8, tol);
  EXPECT_NEAR(q.nearest.x, xc - a, tol);
  EXPECT_NEAR(q.nearest.y, Z - t, tol);
}

TEST(ValveGeometry, RootFilletsSealTheJunctionBelowEachLeaflet) {
  // Fillet of radius r_f = 1 mm tangent to the line y = -Z and inside the circle:
  // centre (xc - sqrt((R - r_f)^2 - (Z + r_f)^2), -(Z + r_f)).
  const double rf = 0.001, cx = xc - std::sqrt((R - rf) * (R - rf) - (Z + rf) * (Z + rf)), cy = -(Z + rf);
  EXPECT_NEAR(g.fillet_centre(1).x, cx, tol);
  EXPECT_NEAR(g.fillet_centre(1).y, cy, tol);
  // The junction point and a point just below it, between leaflet and arc, are solid.
  EXPECT_NE(g.query(xc - a + 1e-6, -Z - 1e-6).region, Region::fluid);
  EXPECT_LT(g.wall_distance(xc - a + 0.0003, -Z - 0.0001), 0.0);
  // In the sinus, 0.4 mm from the fillet centre towards the junction: distance to the
  // fillet arc r_f - 0.4 mm, normal towards the centre.
  const double ux = (xc - a - cx), uy = (-Z - cy), un = std::hypot(ux, uy);
  const auto q = g.query(cx + 0.0004 * ux / un, cy + 0.0004 * uy / un);
  EXPECT_EQ(q.region, Region::fluid);
  EXPECT_FALSE(q.leaflet);
  EXPECT_NEAR(q.distance, rf - 0.0004, tol);
  EXPECT_NEAR(q.normal.x, -ux / un, 1e-9);
  EXPECT_NEAR(q.normal.y, -uy / un, 1e-9);
  // The upper fillet mirrors the lower one.
  EXPECT_NEAR(g.fillet_centre(0).y, -cy, tol);
  const auto qu = g.query(cx + 0.0004 * ux / un, -(cy + 0.0004 * uy / un));
  EXPECT_NEAR(qu.distance, q.distance, tol);
  // Without a fillet the junction point is where fluid can pass.
  ValveSpec s;
  s.root_fillet_radius = 0.0;
  const ValveGeometry bare(s);
  EXPECT_EQ(bare.query(xc - a + 0.0003, -Z - 0.0001).region, Region::fluid);
}

TEST(ValveGeometry, PeriodicInX) {
  for (double y : {-0.012, 0.0, 0.011}) {
    const auto a0 = g.query(0.001, y), a1 = g.query(0.001 + 0.086, y), a2 = g.query(0.001 - 0.086, y);
    EXPECT_NEAR(a0.distance, a1.distance, 1e-12);
    EXPECT_NEAR(a0.distance, a2.distance, 1e-12);
  }
}

TEST(ValveGeometry, OpeningAngleTiltsTheLeafletsTowardsTheAxis) {
  ValveSpec s;
  s.opening_angle = 20.0 * std::numbers::pi / 180.0;
  s.root_fillet_radius = 0;
  const ValveGeometry v(s);
  const double th = s.opening_angle, xj = xc - a;
  // The root face's outer corner stays on the junction J = (x_c - a, +-Z): the
  // centre of the root face is half a thickness inside it, across the leaflet.
  EXPECT_NEAR(v.leaflet_root(0).x, xj - t / 2 * std::sin(th), tol);
  EXPECT_NEAR(v.leaflet_root(0).y, Z - t / 2 * std::cos(th), tol);
  EXPECT_NEAR(v.leaflet_tip(0).y, Z - t / 2 * std::cos(th) - 0.016 * std::sin(th), tol);
  EXPECT_NEAR(v.leaflet_tip(1).y, -(Z - t / 2 * std::cos(th) - 0.016 * std::sin(th)), tol);
  EXPECT_NEAR(v.leaflet_tip(1).x, xj - t / 2 * std::sin(th) + 0.016 * std::cos(th), tol);
  // J itself is on the leaflet's outer face (distance zero from both sides).
  EXPECT_NEAR(v.leaflet_distance(0, xj, Z), 0.0, 1e-12);
  EXPECT_NEAR(v.leaflet_distance(1, xj, -Z), 0.0, 1e-12);
}

TEST(ValveGeometry, AnInclinedLeafletFillsTheWedgeBehindItsRoot) {
  ValveSpec s;
  s.opening_angle = 36.0 * std::numbers::pi / 180.0;
  s.root_fillet_radius = 0;
  const ValveGeometry v(s);
  const double th = s.opening_angle, xj = xc - a;
  const double b = t / std::tan(th);  // the inner face meets the wall line b behind the root
  EXPECT_NEAR(v.root_extension(), b, tol);
  // Lower leaflet: inner (channel-side) face line through root + h n_in, n_in = (-sin, cos).
  const Vec2 r = v.leaflet_root(1);
  const double xi = r.x - t / 2 * std::sin(th) - b * std::cos(th);  // where it meets y = -Z
  EXPECT_NEAR(r.y + t / 2 * std::cos(th) - b * std::sin(th), -Z, 1e-12);
  EXPECT_NEAR(v.leaflet_distance(1, xi, -Z), 0.0, 1e-12);
  // Inside the wedge between the wall line and the root face: solid (negative
  // distance); in front of the continued inner face and upstream of it: fluid.
  const double xm = 0.5 * (xi + xj);
  EXPECT_LT(v.leaflet_distance(1, xm, -Z + 1e-4), 0.0);
  EXPECT_EQ(v.query(xm, -Z + 1e-4).region, Region::leaflet);
  EXPECT_EQ(v.query(xi - 1e-3, -Z + 1e-4).region, Region::fluid);
  EXPECT_EQ(v.query(xm, -Z + 0.002).region, Region::fluid);
  // Nowhere does the fluid region touch the wall in an acute corner: along the wall
  // line just above it, every point is fluid up to xi and solid from there to J.
  for (double x = xi - 0.002; x < xj; x += 1e-5) {
    const bool solid = v.query(x, -Z + 1e-7).region != Region::fluid;
    EXPECT_EQ(solid, x > xi + 1e-6) << x;
  }
}

TEST(ValveGeometry, TheRootFilletFitsOnlyLeafletsAlongTheWall) {
  ValveSpec s;
  s.opening_angle = 20.0 * std::numbers::pi / 180.0;
  s.root_fillet_radius = 0.001;
  try {
    ValveGeometry v(s);
    FAIL() << "an inclined leaflet with a fillet was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("root_fillet_radius"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("opening_angle"), std::string::npos) << e.what();
  }
}

TEST(ValveGeometry, ImpossibleShapesAreRefusedWithTheParameterName) {
  auto refused = [](ValveSpec s, const char* key) {
    try {
      ValveGeometry v(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find(key) != std::string::npos;
    }
    return false;
  };
  ValveSpec s;
  s.chamber_radius = 0.01;
  EXPECT_TRUE(refused(s, "chamber_radius"));
  s = ValveSpec{};
  s.length = 0.05;
  EXPECT_TRUE(refused(s, "geometry.length"));
  s = ValveSpec{};
  s.leaflet_length = 0.05;
  EXPECT_TRUE(refused(s, "leaflet_length"));
  s = ValveSpec{};
  s.opening_angle = 1.2;
  EXPECT_TRUE(refused(s, "opening_angle"));
}

TEST(ValveGeometry, BoundaryCurvesLieOnTheBoundary) {
  for (const auto& c : g.boundary_curves(2e-4))
    for (const auto& p : c.points) EXPECT_NEAR(g.query(p.x, p.y).distance, 0.0, 1e-9) << c.name << " " << p.x << " " << p.y;
}
