// Scene parsing and validation: every bad input names its key and allowed range.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "scene/resolved_scene.hpp"
#include "scene/scene_error.hpp"
#include "scene/scene_reader.hpp"

using namespace dmhs;

namespace {

const char* kValid = R"(
[fluid]
density = 1000.0
viscosity = 1.0e-3
[geometry]
half_width = 5.0e-4
length = 5.0e-4
[forcing]
type = "constant"
acceleration = 1.0e-4
[run]
end_time = 1.0
)";

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    resolve(read_scene_string(text, sets));
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(SceneReader, ValidSceneResolvesWithDefaults) {
  const ResolvedScene rs = resolve(read_scene_string(kValid));
  EXPECT_EQ(rs.derived.particles_across, 40);  // level 1 default
  EXPECT_DOUBLE_EQ(rs.derived.dx, 1e-3 / 40);
  EXPECT_EQ(rs.derived.columns, 20);
  EXPECT_EQ(rs.derived.wall_layers, 3);
  EXPECT_NEAR(rs.derived.u_max, 1e-4 * 25e-8 / 2e-6, 1e-12);
  EXPECT_EQ(rs.derived.dt_limited_by, "viscous");
  EXPECT_NEAR(rs.derived.dt, 0.125 * rs.derived.h * rs.derived.h / 1e-6, 1e-15);
}

TEST(SceneReader, MalformedTomlNamesLine) {
  const std::string e = error_of("[fluid\ndensity = 1");
  EXPECT_NE(e.find("malformed TOML"), std::string::npos) << e;
  EXPECT_NE(e.find(":1:"), std::string::npos) << e;
}

TEST(SceneReader, MissingRequiredKey) {
  std::string t = kValid;
  t.replace(t.find("viscosity = 1.0e-3"), 18, "");
  const std::string e = error_of(t);
  EXPECT_NE(e.find("fluid.viscosity"), std::string::npos) << e;
  EXPECT_NE(e.find("missing required key"), std::string::npos) << e;
}

TEST(SceneReader, UnknownKeyAndSection) {
  EXPECT_NE(error_of(std::string(kValid) + "[output]\nsnapshotz = 3\n").find("output.snapshotz: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(std::string(kValid) + "[fluids]\nx = 1\n").find("[fluids]: unknown section"), std::string::npos);
}

TEST(SceneReader, WrongType) {
  const std::string e = error_of(kValid, {"fluid.density=\"heavy\""});
  EXPECT_NE(e.find("fluid.density: expected a number, got a string"), std::string::npos) << e;
}

TEST(SceneReader, NegativeViscosityNamesRange) {
  const std::string e = error_of(kValid, {"fluid.viscosity=-0.001"});
  EXPECT_NE(e.find("fluid.viscosity"), std::string::npos) << e;
  EXPECT_NE(e.find("(0, inf) Pa s"), std::string::npos) << e;
}

TEST(SceneReader, TooFewParticlesAcross) {
  const std::string e = error_of(kValid, {"resolution.particles_across=8"});
  EXPECT_NE(e.find("resolution.particles_across"), std::string::npos) << e;
  EXPECT_NE(e.find("[10, 100000]"), std::string::npos) << e;
  const std::string e2 = error_of(kValid, {"resolution.dx=2e-4"});  // 5 across
  EXPECT_NE(e2.find("at least 10"), std::string::npos) << e2;
}

TEST(SceneReader, ExplicitTimeStepAboveStabilityLimit) {
  const std::string e = error_of(kValid, {"numerics.dt=1e-2"});
  EXPECT_NE(e.find("numerics.dt"), std::string::npos) << e;
  EXPECT_NE(e.find("exceeds the stability limit"), std::string::npos) << e;
  EXPECT_NE(e.find("viscous"), std::string::npos) << e;
  // At the limit it is accepted.
  const ResolvedScene rs = resolve(read_scene_string(kValid));
  EXPECT_NO_THROW(resolve(read_scene_string(kValid, {"numerics.dt=" + std::to_string(rs.derived.dt_limit * 0.999)})));
}

TEST(SceneReader, AcousticStepIsHalfTheVerletBoundAndRefusedBeyondIt) {
  // Default: half the Verlet bound 2 / (h S_max) of the lattice's acoustic modes.
  const ResolvedScene rs = resolve(read_scene_string(kValid));
  const double bound = 2.0 / (rs.derived.h * rs.derived.gradient_symbol);
  EXPECT_NEAR(rs.derived.cfl_acoustic, 0.5 * bound, 1e-12 * bound);
  EXPECT_NEAR(rs.derived.dt_acoustic, rs.derived.cfl_acoustic * rs.derived.h / (rs.derived.sound_speed + rs.derived.u_max),
              1e-12 * rs.derived.dt_acoustic);
  const std::string e = error_of(kValid, {"numerics.cfl_acoustic=" + std::to_string(1.01 * bound)});
  EXPECT_NE(e.find("numerics.cfl_acoustic"), std::string::npos) << e;
  EXPECT_NE(e.find("Verlet bound"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed (0, "), std::string::npos) << e;
  EXPECT_EQ(error_of(kValid, {"numerics.cfl_acoustic=" + std::to_string(0.99 * bound)}), "");
  EXPECT_NE(error_of(kValid, {"numerics.cfl_acoustic=0"}).find("numerics.cfl_acoustic"), std::string::npos);
}

TEST(SceneReader, SinusoidalNeedsExactlyOneAmplitude) {
  std::string t = kValid;
  t.replace(t.find("type = \"constant\""), 17, "type = \"sinusoidal\"\nfrequency = 1.0");
  t.replace(t.find("acceleration = 1.0e-4"), 21, "");
  EXPECT_NE(error_of(t).find("exactly one of forcing.amplitude"), std::string::npos);
  EXPECT_NE(error_of(t, {"forcing.amplitude=1", "forcing.peak_velocity=1"}).find("exactly one"), std::string::npos);
  EXPECT_EQ(error_of(t, {"forcing.amplitude=1e-4"}), "");
}

TEST(SceneReader, OverrideCreatesAndReplaces) {
  const ResolvedScene rs = resolve(read_scene_string(kValid, {"resolution.particles_across=20", "numerics.kernel=lucy"}));
  EXPECT_EQ(rs.derived.particles_across, 20);
  EXPECT_EQ(rs.scene.numerics.kernel, KernelKind::lucy);
  EXPECT_NE(error_of(kValid, {"nodot=3"}).find("section.key=value"), std::string::npos);
}

TEST(SceneReader, PeriodicLengthTooShort) {
  const std::string e = error_of(kValid, {"geometry.length=1e-4"});
  EXPECT_NE(e.find("geometry.length"), std::string::npos) << e;
}

TEST(SceneReader, ResolvedSceneRoundTrips) {
  const ResolvedScene a = resolve(read_scene_string(kValid, {"resolution.particles_across=30"}));
  const ResolvedScene b = resolve(read_scene_string(resolved_scene_toml(a)));
  EXPECT_EQ(a.derived.particles_across, b.derived.particles_across);
  EXPECT_DOUBLE_EQ(a.derived.dt, b.derived.dt);
  EXPECT_DOUBLE_EQ(a.derived.sound_speed, b.derived.sound_speed);
  EXPECT_DOUBLE_EQ(a.derived.length, b.derived.length);
  EXPECT_EQ(a.derived.steps, b.derived.steps);
}

TEST(SceneReader, PeakVelocitySetsWomersleyAmplitude) {
  // Paper scale: the periodic centreline amplitude is g0/omega |1 - 1/cosh(kZ)|, and
  // |1/cosh(kZ)| ~ 2 exp(-alpha/sqrt 2) = 1.05e-5 at alpha = 17, so g0 = 0.9 omega (1 + ~1e-5).
  std::string t = R"(
[fluid]
density = 1056.0
viscosity = 0.0035
[geometry]
half_width = 0.0125
length = 0.004
[forcing]
type = "sinusoidal"
frequency = 1.0
peak_velocity = 0.9
[initial]
velocity = "developed"
[run]
end_time = 1.0
)";
  const ResolvedScene rs = resolve(read_scene_string(t));
  EXPECT_NEAR(rs.derived.g0 / (0.9 * 2 * std::numbers::pi), 1.0, 2e-5);
  EXPECT_GT(rs.derived.g0, 0.9 * 2 * std::numbers::pi);
  EXPECT_NEAR(rs.derived.womersley, 0.0125 * std::sqrt(2 * std::numbers::pi / (0.0035 / 1056.0)), 1e-9);
  // Default resolution puts >= 4 particles in the Stokes layer.
  EXPECT_LE(rs.derived.dx, rs.derived.stokes_layer / 4.0);
}

namespace {
const char* kFlexibleValve = R"(
[fluid]
density = 1056.0
viscosity = 0.0035
[geometry]
type = "valve"
half_width = 0.0125
[membrane]
model = "mass_spring"
youngs_modulus = 1.0e6
poisson_ratio = 0.3
[forcing]
type = "flux_controlled"
mean_velocity = 0.2
[run]
end_time = 0.1
)";
}  // namespace

// The material maps to the chain by EA = 2 k_b l, EI = 2 k_a l with the plane-strain
// modulus; the resolved scene carries k_b, k_a at its own spacing and re-resolves to
// the same chain; k_b, k_a given at another spacing keep EA and EI.
TEST(SceneReader, MembraneMaterialMapsToTheChainAndRoundTrips) {
  const ResolvedScene a = resolve(read_scene_string(kFlexibleValve));
  const MembraneDerived& m = a.derived.membrane;
  const double t = 0.001, L = 0.016, Ep = 1e6 / (1 - 0.09);
  EXPECT_NEAR(m.EI, Ep * t * t * t / 12, 1e-12 * m.EI);
  EXPECT_NEAR(m.EA, Ep * t, 1e-12 * m.EA);
  EXPECT_NEAR(m.spacing, L / (m.free_beads + 0.5), 1e-15);
  EXPECT_NEAR(m.k_hinge, m.EI / (2 * m.spacing), 1e-12 * m.k_hinge);
  EXPECT_NEAR(m.k_bond, m.EA / (2 * m.spacing), 1e-12 * m.k_bond);
  EXPECT_NEAR(m.thickness_equivalent, t, 1e-12);
  const ResolvedScene b = resolve(read_scene_string(resolved_scene_toml(a)));
  EXPECT_NEAR(b.derived.membrane.k_hinge, m.k_hinge, 1e-12 * m.k_hinge);
  EXPECT_NEAR(b.derived.membrane.EI, m.EI, 1e-12 * m.EI);
  // The same chain given by k's at twice the spacing: half the k's, same EA and EI.
  std::ostringstream ks;
  ks.precision(17);
  ks << "k_bond = " << m.k_bond / 2 << "\nk_hinge = " << m.k_hinge / 2 << "\nk_spacing = " << 2 * m.spacing;
  std::string by_k = kFlexibleValve;
  by_k.replace(by_k.find("youngs_modulus = 1.0e6"), 22, ks.str());
  const ResolvedScene c = resolve(read_scene_string(by_k));
  EXPECT_NEAR(c.derived.membrane.EI, m.EI, 1e-9 * m.EI);
  EXPECT_NEAR(c.derived.membrane.k_bond, m.k_bond, 1e-9 * m.k_bond);
}

TEST(SceneReader, MembraneStiffnessInputIsCheckedByName) {
  EXPECT_NE(error_of(kFlexibleValve, {"membrane.flexural_rigidity=1e-4"}).find("exactly one of"), std::string::npos);
  std::string rigid = kFlexibleValve;
  rigid.replace(rigid.find("\"mass_spring\""), 13, "\"rigid\"");
  EXPECT_NE(error_of(rigid).find("model = \"mass_spring\""), std::string::npos) << error_of(rigid);
  std::string no_hinge = kFlexibleValve;
  no_hinge.replace(no_hinge.find("youngs_modulus = 1.0e6"), 22, "k_bond = 10.0");
  EXPECT_NE(error_of(no_hinge).find("k_bond and k_hinge go together"), std::string::npos) << error_of(no_hinge);
  EXPECT_NE(error_of(kFlexibleValve, {"membrane.poisson_ratio=0.6"}).find("membrane.poisson_ratio"), std::string::npos);
  std::string channel = kValid;
  channel += "[membrane]\nmodel = \"rigid\"\n";
  EXPECT_NE(error_of(channel).find("[membrane]: only allowed"), std::string::npos) << error_of(channel);
}
