// Vortex centres on a synthetic field: a Rankine-like vortex in each chamber cap
// above a uniform jet in the channel. The centre found must be the vortex's within
// one cell spacing, with the sense of rotation, for both sides.
#include <gtest/gtest.h>

#include <cmath>

#include "compare/vortex_centres.hpp"

using namespace dmhs::compare;

TEST(VortexCentres, FindsTheRotationCentreInEachCapAndNotTheShearLayer) {
  ParticleRunInfo info;
  info.valve = true;
  info.length = 0.086;
  info.half_width = 0.0125;
  info.chamber_radius = 0.0215;
  info.leaflet_length = 0.016;
  info.leaflet_thickness = 0.001;
  const double h = 2.5e-4, xc = 0.043;
  const double cx[2] = {0.047, 0.040}, cy[2] = {0.0172, -0.0165};  // upper, lower centres
  Samples cells;
  std::vector<double> u, v;
  for (double x = 0.5 * h; x < info.length; x += h)
    for (double y = -info.chamber_radius; y < info.chamber_radius; y += h) {
      const bool chamber = std::hypot(x - xc, y) < info.chamber_radius;
      if (std::abs(y) > info.half_width && !chamber) continue;
      cells.x.push_back(x);
      cells.y.push_back(y);
      cells.weight.push_back(h * h);
      double ux = 0, uy = 0;
      if (std::abs(y) < info.half_width) {
        ux = 0.3;  // the jet: a uniform stream, sheared against the caps
      } else {
        const int k = y > 0 ? 0 : 1;
        const double sense = y > 0 ? 1.0 : -1.0;  // counter-clockwise above, clockwise below
        const double dx = x - cx[k], dy = y - cy[k], r = std::hypot(dx, dy), rc = 0.003;
        const double w = 0.02 * (r < rc ? r / rc : rc / r);  // Rankine profile, peak 0.02 m/s
        if (r > 0) ux = -sense * w * dy / r, uy = sense * w * dx / r;
      }
      u.push_back(ux);
      v.push_back(uy);
    }
  // The particle side: the same field (the distance between the centres is then 0).
  const auto j = vortex_centres(info, cells, u, v, u, v);
  ASSERT_FALSE(j["upper"].is_null());
  ASSERT_FALSE(j["lower"].is_null());
  for (int k = 0; k < 2; ++k) {
    const auto& c = j[k == 0 ? "upper" : "lower"];
    EXPECT_NEAR(c["mesh_m"][0].get<double>(), cx[k], h);
    EXPECT_NEAR(c["mesh_m"][1].get<double>(), cy[k], h);
    EXPECT_EQ(c["distance_m"].get<double>(), 0.0);
    EXPECT_EQ(c["mesh_swirl_m_per_s"].get<double>() > 0, k == 0);  // sense of rotation
  }
}
