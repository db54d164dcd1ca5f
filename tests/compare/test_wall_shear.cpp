// The traction route of the particle wall shear stress (compare/wall_shear.hpp): the
// walls' viscous force on each fluid particle laid on the nearest boundary faces and
// summed along the boundary. On synthetic forces whose traction is known: a uniform
// traction is recovered to round-off when the particles stand over face centres (the
// hat spreading then is a partition of unity), on irregular particle positions the
// total is kept exactly and the window average within the edge share of one particle,
// the two faces of a thin plate keep their own fluid's force, and runs without the
// field give no traction.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "compare/wall_shear.hpp"

using namespace dmhs::compare;

namespace {

constexpr double dx = 1e-3, tau0 = 0.25;  // particle spacing [m], traction [Pa]
constexpr double wall_y = 5 * dx;             // the walls' height above the axis [m]

// Faces of length h along y = y0 over [0, Lx), normal (0, ny).
void add_faces(Samples& f, double Lx, double h, double y0, double ny) {
  if (!f.fields.count("normal")) f.fields["normal"] = Field{2, {}};
  for (double x = 0.5 * h; x < Lx; x += h) {
    f.x.push_back(x);
    f.y.push_back(y0);
    f.weight.push_back(h);
    f.fields["normal"].values.insert(f.fields["normal"].values.end(), {0.0, ny});
  }
}

void add_particle(Samples& p, double x, double y, double fx, double fy) {
  if (!p.fields.count("wall_viscous_force")) p.fields["wall_viscous_force"] = Field{2, {}};
  p.x.push_back(x);
  p.y.push_back(y);
  p.weight.push_back(dx * dx);
  p.fields["wall_viscous_force"].values.insert(p.fields["wall_viscous_force"].values.end(), {fx, fy});
}

}  // namespace

TEST(WallShearTraction, UniformTractionRecoveredWhereParticlesStandOverFaceCentres) {
  // Wall y = wall_y (fluid above, n = +y, t = (1, 0); the windows keep to one side of the
  // axis y = 0, so the wall is not on it); faces dx/2 long; two rows of
  // particles over alternate face centres carry 70 % and 30 % of the drag tau0 dx each
  // (the wall holds the fluid back: force -x on the fluid, traction +x on the wall).
  const double Lx = 40 * dx, h = 0.5 * dx;
  Samples faces, parts;
  add_faces(faces, Lx, h, wall_y, 1.0);
  for (int m = 0; m < 40; ++m) {
    add_particle(parts, (2 * m + 0.5) * h, wall_y + 0.5 * dx, -0.7 * tau0 * dx, 0.0);
    add_particle(parts, (2 * m + 1.5) * h, wall_y + 1.5 * dx, -0.3 * tau0 * dx, 0.0);
  }
  const FaceTraction t = traction_on_faces(faces, {parts}, dx);
  ASSERT_EQ(t.force.size(), faces.size());
  double total = 0;
  for (double f : t.force) total += f;
  EXPECT_NEAR(total, tau0 * Lx, 1e-12 * tau0 * Lx);  // every particle's force is laid down once
  const auto w = windowed_traction(t.force, t.hits, faces, 4 * dx);
  for (std::size_t i = 0; i < faces.size(); ++i)
    if (faces.x[i] > 4 * dx && faces.x[i] < Lx - 4 * dx) {
      EXPECT_NEAR(w[i], tau0, 1e-12 * tau0) << "face at x = " << faces.x[i];
    }
}

TEST(WallShearTraction, IrregularParticlesKeepTheTotalAndTheWindowMean) {
  // Particles jittered by up to 0.3 dx: the hat spreading no longer sums to a uniform
  // density, but it conserves force, so a window of width w is off at most by the
  // share of the particles whose spread straddles its two ends: about 2 x (force of one
  // particle column) / (w tau0) = 2 dx / w relative.
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> jit(-0.3 * dx, 0.3 * dx);
  const double Lx = 60 * dx, h = 0.37 * dx, width = 10 * dx;
  Samples faces, parts;
  add_faces(faces, Lx, h, wall_y, 1.0);
  for (int m = 0; m < 60; ++m)
    for (int row = 0; row < 2; ++row)
      add_particle(parts, (m + 0.5) * dx + jit(gen), wall_y + (row + 0.5) * dx + jit(gen), -0.5 * tau0 * dx, 0.0);
  const FaceTraction t = traction_on_faces(faces, {parts}, dx);
  double total = 0;
  for (double f : t.force) total += f;
  EXPECT_NEAR(total, tau0 * Lx, 1e-12 * tau0 * Lx);
  const auto w = windowed_traction(t.force, t.hits, faces, width);
  double worst = 0;
  for (std::size_t i = 0; i < faces.size(); ++i)
    if (faces.x[i] > width && faces.x[i] < Lx - width) worst = std::max(worst, std::abs(w[i] / tau0 - 1));
  EXPECT_LT(worst, 2 * dx / width);
  EXPECT_GT(worst, 0.0);  // (irregular: not exact, or the test would not test the bound)
}

TEST(WallShearTraction, EachFaceOfAThinPlateKeepsItsOwnFluid) {
  // A plate 2 dx thick at y = 10..12 dx: fluid above drags its upper face with 2 tau0,
  // fluid below its lower face with tau0 (both flowing +x). The lower face's tangent
  // (n = -y: t = (-1, 0)) gives that side's force the other sign; the window's
  // magnitude is tau0 there.
  const double Lx = 30 * dx, h = 0.5 * dx, ylo = 10 * dx, yhi = 12 * dx;
  Samples faces, parts;
  add_faces(faces, Lx, h, yhi, 1.0);
  add_faces(faces, Lx, h, ylo, -1.0);
  for (int m = 0; m < 30; ++m) {
    add_particle(parts, (2 * m + 0.5) * h, yhi + 0.5 * dx, -2 * tau0 * dx, 0.0);
    add_particle(parts, (2 * m + 0.5) * h, ylo - 0.5 * dx, -tau0 * dx, 0.0);
  }
  const FaceTraction t = traction_on_faces(faces, {parts}, dx);
  const auto w = windowed_traction(t.force, t.hits, faces, 1.5 * dx);  // half of it < the thickness
  for (std::size_t i = 0; i < faces.size(); ++i) {
    if (faces.x[i] < 3 * dx || faces.x[i] > Lx - 3 * dx) continue;
    const bool upper = faces.y[i] > 11 * dx;
    EXPECT_NEAR(w[i], upper ? 2 * tau0 : tau0, 1e-12 * tau0) << "face at " << faces.x[i] << ", " << faces.y[i];
    EXPECT_EQ(t.force[i] > 0, upper);  // tangent orientation: one way round the boundary
  }
}

TEST(WallShearTraction, FacesNoForceReachesAreNotFilledAndOldRunsGiveNone) {
  const double h = 0.5 * dx;
  Samples faces, parts;
  add_faces(faces, 40 * dx, h, wall_y, 1.0);
  for (int m = 0; m < 10; ++m) add_particle(parts, (2 * m + 0.5) * h, wall_y + 0.5 * dx, -tau0 * dx, 0.0);  // x < 5 dx
  const FaceTraction t = traction_on_faces(faces, {parts}, dx);
  const auto w = windowed_traction(t.force, t.hits, faces, 2 * dx);
  for (std::size_t i = 0; i < faces.size(); ++i)
    if (faces.x[i] > 10 * dx) {
      EXPECT_TRUE(std::isnan(w[i])) << faces.x[i];
    }
  Samples old = parts;
  old.fields.erase("wall_viscous_force");
  EXPECT_TRUE(traction_on_faces(faces, {parts, old}, dx).force.empty());
}
