// The three flexible-membrane scenes carry the similarity number N_R = Re N_f of the
// experiment each is compared with (Table 1 of the paper, "Experiments" column,
// recomputed here from its primary entries, since the printed derived entries are
// not consistent), and the membrane inputs are read and checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "scene/resolved_scene.hpp"
#include "scene/scene_error.hpp"
#include "scene/scene_reader.hpp"

using namespace dmhs;

namespace {
/// N_R = (rho U Z / mu) (rho f^2 d^5 / (F / L)) of the experiments (water, Z 0.015 m,
/// L 0.026 m, d 0.0004 m).
double experiment_nr(double U, double f, double F) {
  const double rho = 1000, mu = 0.001, Z = 0.015, L = 0.026, d = 4e-4;
  return (rho * U * Z / mu) * (rho * f * f * std::pow(d, 5) / (F / L));
}
ResolvedScene load(const std::string& name, std::vector<std::string> sets = {}) {
  sets.push_back("resolution.particles_across=50");
  return resolve(read_scene_file(std::string(DMHS_SCENES) + "/" + name, sets));
}
}  // namespace

TEST(MembraneScenes, EachCarriesTheSimilarityNumberOfItsExperiment) {
  struct Case {
    const char* file;
    double U, f, F;
  } cases[] = {{"valve_soft.toml", 0.42, 0.5, 2.30e-7},
               {"valve_intermediate.toml", 0.51, 0.167, 2.30e-7},
               {"valve_hard.toml", 0.2, 0.333, 4.61e-6}};
  double previous = 1e300;
  for (const auto& c : cases) {
    const ResolvedScene rs = load(c.file);
    const MembraneDerived& m = rs.derived.membrane;
    const double target = experiment_nr(c.U, c.f, c.F);
    // The scene's F is written to four digits: 5e-4 relative.
    EXPECT_NEAR(m.n_r / target, 1.0, 5e-4) << c.file;
    // Re on the peak velocity 0.9 m/s of blood in Z = 12.5 mm.
    EXPECT_NEAR(m.reynolds_peak, 1056.0 * 0.9 * 0.0125 / 0.0035, 1e-9 * m.reynolds_peak) << c.file;
    // The chain's own plate thickness is the membrane's, not the hydrodynamic one.
    EXPECT_NEAR(m.thickness_equivalent, *rs.scene.membrane.thickness, 1e-9 * m.thickness_equivalent) << c.file;
    EXPECT_NEAR(m.mass_per_length, m.solid_density * *rs.scene.membrane.thickness, 1e-12) << c.file;
    EXPECT_LT(m.n_r, previous) << "soft > intermediate > hard in N_R";
    previous = m.n_r;
  }
}

TEST(MembraneScenes, HardMembraneSubCyclesItsChainAndReportsIt) {
  // At the scenes' own numerics (c0 = 20 m/s) the chain's limit (half of 2 / omega_max,
  // omega_max^2 = 8 k_b / M with Gershgorin's bound) is below the fluid step: the chain
  // is sub-cycled, with the fewest sub-steps that respect its limit, and says so. The
  // limit scales as 1 / sqrt(k_b) at the same bead mass (the hard chain has 95 times
  // the soft one's rigidity: sqrt(95) = 9.7 times the sub-steps where both are
  // limited by their chains; at the forward-Euler diffusion step of flexible scenes
  // the soft chain needs none).
  const ResolvedScene hard = load("valve_hard.toml");
  const ResolvedScene soft = load("valve_soft.toml");
  for (const ResolvedScene* rs : {&hard, &soft}) {
    const auto& m = rs->derived.membrane;
    EXPECT_LE(rs->derived.dt / m.substeps, m.dt_limit * (1 + 1e-12)) << rs->scene.name;
    if (m.substeps > 1) {
      EXPECT_EQ(m.step_limited_by, "chain") << rs->scene.name;
      EXPECT_GT(rs->derived.dt / (m.substeps - 1), m.dt_limit) << rs->scene.name;  // no more than needed
    } else {
      EXPECT_EQ(m.step_limited_by, "fluid") << rs->scene.name;
    }
  }
  EXPECT_GT(hard.derived.membrane.substeps, 1);
  ASSERT_NEAR(hard.derived.membrane.mass_per_length / soft.derived.membrane.mass_per_length, 1.0, 1e-12);
  EXPECT_NEAR(soft.derived.membrane.dt_limit / hard.derived.membrane.dt_limit,
              std::sqrt(hard.derived.membrane.k_bond / soft.derived.membrane.k_bond), 1e-9);
  EXPECT_GT(hard.derived.membrane.substeps, soft.derived.membrane.substeps);
}

TEST(MembraneScenes, ExplicitCouplingLimitsTheStepOfALightLeaflet) {
  // The fluid-leaflet coupling's step (added mass, scene/resolve.cpp):
  // dt omega <= 0.25 with omega = c0 sqrt(2 rho_f / (dx rho_s d)), the two leaflets'
  // relative mode across the fluid between them (reduced mass m_s / 2). A quarter of the
  // leaflet mass halves it; for a light leaflet (here a seventh of the blood's
  // density) it is below the forward-Euler diffusion step and the active limit; a
  // rigid valve has none.
  const ResolvedScene heavy = load("valve_hard.toml", {"membrane.density=600.0"});
  const ResolvedScene light = load("valve_hard.toml", {"membrane.density=150.0"});
  EXPECT_NEAR(light.derived.dt_added_mass / heavy.derived.dt_added_mass, 0.5, 1e-12);
  const DerivedParameters& d = light.derived;
  const double omega = d.sound_speed * std::sqrt(2.0 * light.scene.fluid.density / (d.dx * d.membrane.mass_per_length));
  EXPECT_NEAR(d.dt_added_mass * omega, 0.25, 1e-12);
  // The impedance step (membrane/leaflet_coupling.hpp) keeps the limit (the film mode
  // sets it) and derives its rate zeta = 2 rho_f c0 / (rho_s d); the explicit kicks
  // (the default) have none.
  EXPECT_EQ(d.membrane.impedance_rate, 0.0);
  const ResolvedScene imp = load("valve_hard.toml", {"membrane.density=150.0", "numerics.leaflet_impedance=true"});
  EXPECT_NEAR(imp.derived.membrane.impedance_rate,
              2.0 * imp.scene.fluid.density * imp.derived.sound_speed / imp.derived.membrane.mass_per_length,
              1e-9 * imp.derived.membrane.impedance_rate);
  EXPECT_DOUBLE_EQ(imp.derived.dt_added_mass, d.dt_added_mass);
  EXPECT_EQ(d.dt_limited_by, "added mass");
  EXPECT_DOUBLE_EQ(d.dt, d.dt_added_mass);
  EXPECT_TRUE(std::isinf(load("valve_fixed_0.2.toml").derived.dt_added_mass));
}

TEST(MembraneScenes, TheStepFollowsTheLeafletsGapWithTheOneLeafletLimitWhileApart) {
  // The pair mode needs the fluid film between two leaflets; apart, a leaflet meets
  // the one-leaflet mode omega / sqrt(2), whose limit is sqrt(2) dt_added_mass. The
  // step while apart is the smallest of the other limits and that one, and the film
  // gap is two kernel supports and a spacing. Off (numerics.leaflet_gap_step = false)
  // or with an explicit dt the step is one.
  const ResolvedScene light = load("valve_hard.toml", {"membrane.density=150.0"});
  const DerivedParameters& d = light.derived;
  EXPECT_NEAR(d.dt_added_mass_apart / d.dt_added_mass, std::sqrt(2.0), 1e-12);
  const double expected =
      std::min({d.dt_acoustic, d.dt_viscous, d.dt_force, d.dt_diffusion, d.dt_added_mass_apart});
  ASSERT_GT(expected, d.dt * (1 + 1e-9)) << "the scene must gain from the regime for this check";
  EXPECT_DOUBLE_EQ(d.dt_apart, expected);
  EXPECT_DOUBLE_EQ(d.film_gap, 2.0 * d.support + d.dx);
  const ResolvedScene off = load("valve_hard.toml", {"membrane.density=150.0", "numerics.leaflet_gap_step=false"});
  EXPECT_DOUBLE_EQ(off.derived.dt_apart, off.derived.dt);
  EXPECT_DOUBLE_EQ(off.derived.film_gap, 0.0);
  EXPECT_DOUBLE_EQ(off.derived.dt, d.dt);
  const ResolvedScene fixed = load("valve_hard.toml", {"membrane.density=150.0", "numerics.dt=1e-6"});
  EXPECT_DOUBLE_EQ(fixed.derived.dt_apart, 1e-6);
  // A half step factor halves both.
  const ResolvedScene half = load("valve_hard.toml", {"membrane.density=150.0", "numerics.dt_factor=0.5"});
  EXPECT_NEAR(half.derived.dt_apart, 0.5 * d.dt_apart, 1e-12 * d.dt_apart);
  EXPECT_DOUBLE_EQ(load("valve_fixed_0.2.toml").derived.dt_apart, load("valve_fixed_0.2.toml").derived.dt);
}

TEST(MembraneScenes, MembraneThicknessIsCheckedAgainstTheOtherInputs) {
  EXPECT_THROW(load("valve_hard.toml", {"membrane.thickness=-1e-4"}), SceneError);
  EXPECT_THROW(load("valve_hard.toml", {"membrane.model=\"rigid\""}), SceneError);  // stiffness for a rigid leaflet
  try {
    load("valve_fixed_0.2.toml",
         {"membrane.model=\"mass_spring\"", "membrane.k_bond=100", "membrane.k_hinge=1e-6", "membrane.thickness=1e-4"});
    FAIL() << "thickness with k_bond and k_hinge must be refused";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("membrane"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("thickness"), std::string::npos);
  }
}
