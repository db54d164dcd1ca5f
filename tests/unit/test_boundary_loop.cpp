// The fluid outline handed to the mesh generator: a closed loop of exact lines and
// arcs that lies on the analytic geometry's boundary and encloses the fluid region.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/boundary_loop.hpp"
#include "geometry/valve_geometry.hpp"

using namespace dmhs;

namespace {
ValveSpec default_spec() {
  ValveSpec s;
  s.length = 0.086;
  return s;
}

// Shoelace area of the loop sampled every `step` metres along each segment.
double sampled_area(const std::vector<BoundarySegment>& loop, double step) {
  double a = 0;
  for (const auto& s : loop) {
    const int n = std::max(1, static_cast<int>(std::ceil(s.length() / step)));
    for (int i = 0; i < n; ++i) {
      const Vec2 p = s.at(double(i) / n), q = s.at(double(i + 1) / n);
      a += p.x * q.y - q.x * p.y;
    }
  }
  return 0.5 * a;
}
}  // namespace

TEST(BoundaryLoop, ValveLoopIsClosedAndLiesOnTheAnalyticBoundary) {
  const ValveGeometry g{default_spec()};
  const auto loop = valve_boundary_loop(g);
  ASSERT_EQ(loop.size(), 18u);
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const auto& a = loop[k];
    const auto& b = loop[(k + 1) % loop.size()];
    EXPECT_NEAR(a.to.x, b.from.x, 1e-12) << k;
    EXPECT_NEAR(a.to.y, b.from.y, 1e-12) << k;
    for (int i = 0; i <= 20; ++i) {
      const Vec2 p = a.at(i / 20.0);
      const double d = g.query(p.x, p.y).distance;
      if (a.patch == "walls" || a.patch == "leaflets") {
        EXPECT_NEAR(d, 0.0, 1e-9) << a.patch << " segment " << k << " at s = " << i / 20.0;
      } else if (i > 0 && i < 20) {
        EXPECT_GT(d, 0.0) << a.patch;  // the periodic sections cross the fluid
      }
    }
  }
}

TEST(BoundaryLoop, ValveLoopEnclosesTheFluidArea) {
  const ValveGeometry g{default_spec()};
  const auto loop = valve_boundary_loop(g);
  const double area = sampled_area(loop, 1e-6);
  double perimeter = 0;
  for (const auto& s : loop) perimeter += s.length();
  // Fluid area by counting grid cells of spacing hgrid whose centre is fluid: the
  // count errs by at most the cells the outline crosses, perimeter * hgrid / 2 in area.
  const double hgrid = 5e-5, R = g.spec().chamber_radius;
  long long fluid = 0;
  for (double x = 0.5 * hgrid; x < g.spec().length; x += hgrid)
    for (double y = -R + 0.5 * hgrid; y < R; y += hgrid)
      if (g.region(x, y) == Region::fluid) ++fluid;
  const double counted = static_cast<double>(fluid) * hgrid * hgrid;
  EXPECT_GT(area, 0.0);  // counter-clockwise
  // The exact area (lines and arcs) against the polygon of 1 um chords: the chords cut
  // each arc of radius r by about (1 um)^2 / (12 r) per unit length.
  EXPECT_NEAR(loop_area(loop), area, 1e-12 * perimeter / 12 / 5e-4);
  EXPECT_NEAR(area, counted, 0.5 * perimeter * hgrid);
}

TEST(BoundaryLoop, ChannelLoopIsTheRectangle) {
  const auto loop = channel_boundary_loop(0.0125, 0.004);
  ASSERT_EQ(loop.size(), 4u);
  EXPECT_NEAR(sampled_area(loop, 1e-4), 0.025 * 0.004, 1e-15);
  EXPECT_EQ(loop[1].patch, "outlet");
  EXPECT_EQ(loop[3].patch, "inlet");
}

TEST(BoundaryLoop, MeshNeedsFilletsAndAxisParallelLeaflets) {
  ValveSpec s = default_spec();
  s.root_fillet_radius = 0;
  EXPECT_THROW(valve_boundary_loop(ValveGeometry{s}), std::invalid_argument);
  s = default_spec();
  s.opening_angle = 0.1;
  EXPECT_THROW(valve_boundary_loop(ValveGeometry{s}), std::invalid_argument);
}
