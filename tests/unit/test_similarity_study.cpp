// The similarity study's pieces: the normalised leaflet motion and its distance
// (exact for sinusoidal tip motions), the verdict on synthetic groups, the
// manifest, and the shipped scene set (equal N_R within each group).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <set>

#include "scene/resolved_scene.hpp"
#include "scene/scene_error.hpp"
#include "scene/scene_reader.hpp"
#include "similarity/scene_groups.hpp"
#include "similarity/similarity_study.hpp"
#include "similarity/trajectory_distance.hpp"

namespace fs = std::filesystem;
using namespace dmhs::similarity;

namespace {

constexpr double kL = 0.016, kZ = 0.0125, kT = 1.0;

// leaflets.csv of tips moving y = y0 + a L sin(2 pi t / T) (upper; the lower one
// mirrored), x = x0 + b L (1 - cos(2 pi t / T)), opening o0 + c 2Z sin^2(pi t / T).
dmhs::ProbeTable sinusoidal_leaflets(double a, double b, double c, double t_end = 3.0) {
  dmhs::ProbeTable t;
  t.columns = {"time_s", "upper_tip_x_m", "upper_tip_y_m", "lower_tip_x_m", "lower_tip_y_m", "opening_m"};
  const double w = 2 * std::numbers::pi / kT;
  for (int i = 0; i <= 3000; ++i) {
    const double time = t_end * i / 3000.0, y = 0.003 + a * kL * std::sin(w * time),
                 x = 0.038 + b * kL * (1 - std::cos(w * time));
    t.add({time, x, y, x, -y, 0.004 + c * 2 * kZ * std::pow(std::sin(0.5 * w * time), 2)});
  }
  return t;
}

MotionScales scales() { return {kL, kZ, kT, 1.0, 2.0, 200}; }

StudyMember member(const std::string& name, const std::string& group, const std::string& route, double a,
                   double n_r) {
  StudyMember m;
  m.run = {name, group, route, fs::path(name + ".toml")};
  m.n_r = n_r;
  m.reynolds = 3394;
  m.lambda = 0.78;
  m.status = "ok";
  m.motion = normalised_motion(sinusoidal_leaflets(a, 0.5 * a, a), scales());
  return m;
}

}  // namespace

TEST(NormalisedMotion, IsTheDisplacementOverLAndTheOpeningOver2Z) {
  const NormalisedMotion m = normalised_motion(sinusoidal_leaflets(0.2, 0.1, 0.3), scales());
  ASSERT_EQ(m.tau.size(), 401u);
  for (std::size_t k = 0; k < m.tau.size(); k += 37) {
    const double ph = 2 * std::numbers::pi * m.tau[k];  // t = T (1 + tau): same phase
    EXPECT_NEAR(m.upper_dy[k], 0.2 * std::sin(ph), 2e-5);
    EXPECT_NEAR(m.lower_dy[k], 0.2 * std::sin(ph), 2e-5);  // mirrored
    EXPECT_NEAR(m.upper_dx[k], 0.1 * (1 - std::cos(ph)), 2e-5);
    EXPECT_NEAR(m.opening[k], 0.004 / (2 * kZ) + 0.3 * std::pow(std::sin(0.5 * ph), 2), 2e-5);
  }
  // A series that ends before the analysed cycles is refused.
  EXPECT_THROW(normalised_motion(sinusoidal_leaflets(0.2, 0.1, 0.3, 2.5), scales()), std::runtime_error);
}

TEST(NormalisedMotion, DistanceOfTwoSinusoidsIsExact) {
  // Tip: dy differs by da sin, dx by (da / 2)(1 - cos) (b = a / 2), the same for both tips:
  //   RMS^2 = da^2 <sin^2> + (da / 2)^2 <(1 - cos)^2> = da^2 / 2 + (da^2 / 4)(3 / 2) = (7 / 8) da^2.
  // Opening: dc sin^2(pi tau), <sin^4> = 3 / 8: RMS = dc sqrt(3 / 8).
  const NormalisedMotion a = normalised_motion(sinusoidal_leaflets(0.30, 0.15, 0.30), scales());
  const NormalisedMotion b = normalised_motion(sinusoidal_leaflets(0.10, 0.05, 0.10), scales());
  const MotionDistance d = motion_distance(a, b);
  EXPECT_NEAR(d.tip, 0.2 * std::sqrt(7.0 / 8.0), 2e-3 * 0.2);  // the grid's end-point bias: 1 / 400
  EXPECT_NEAR(d.opening, 0.2 * std::sqrt(3.0 / 8.0), 2e-3 * 0.2);
  EXPECT_DOUBLE_EQ(motion_distance(a, a).tip, 0.0);
}

TEST(SimilarityVerdict, FollowsTheDistances) {
  StudyOptions opt;
  StudyManifest m;
  m.levels = {{"coarse", {}}};
  // Groups of nearly equal motion, far apart from each other: supported.
  std::vector<StudyMember> s = {member("s1", "soft", "base", 0.50, 1e-6), member("s2", "soft", "fluid", 0.52, 1e-6),
                                member("h1", "hard", "base", 0.10, 1e-8), member("h2", "hard", "fluid", 0.11, 1e-8)};
  auto j = analyse_study(s, opt, m);
  EXPECT_EQ(j["verdict"], "supported");
  // Members that move alike across groups and differently within: not supported.
  s = {member("s1", "soft", "base", 0.50, 1e-6), member("s2", "soft", "fluid", 0.10, 1e-6),
       member("h1", "hard", "base", 0.50, 1e-8), member("h2", "hard", "fluid", 0.10, 1e-8)};
  j = analyse_study(s, opt, m);
  EXPECT_EQ(j["verdict"], "not supported");
  // The Lambda route is left out of the within-group statistics and reported on its own.
  s = {member("i1", "intermediate", "base", 0.30, 2e-7), member("i2", "intermediate", "fluid", 0.31, 2e-7),
       member("iL", "intermediate", "Lambda", 0.60, 2e-7), member("h1", "hard", "base", 0.10, 1e-8),
       member("h2", "hard", "fluid", 0.11, 1e-8)};
  j = analyse_study(s, opt, m);
  EXPECT_EQ(j["verdict"], "supported");
  ASSERT_TRUE(j["effects"].contains("iL"));
  EXPECT_NEAR(j["effects"]["iL"]["tip_rms_over_L"].get<double>(), 0.30 * std::sqrt(7.0 / 8.0), 1e-3);
  // A run that did not finish is named, not compared.
  s[4].motion.reset();
  s[4].status = "stopped by the stability guard: test";
  j = analyse_study(s, opt, m);
  EXPECT_EQ(j["distance"]["names"].size(), 4u);
  EXPECT_NE(j["findings"].back().get<std::string>().find("h2 did not finish"), std::string::npos);
}

TEST(SimilarityVerdict, NamesEachRouteThatCollapsesAndEachThatBreaks) {
  StudyOptions opt;
  StudyManifest m;
  m.levels = {{"coarse", {}}};
  // Tip distances are |a - b| sqrt(7/8) (DistanceOfTwoSinusoidsIsExact). s2 is 0.02
  // from its base and >= 0.38 from every run of clearly different N_R: it collapses.
  // i2 is 0.19 from its base but 0.01 from h1 (N_R x 0.05): it breaks. x (its own
  // group, N_R 1.2 x hard's) has no base: no route line, but it makes the near-equal
  // pairs with h1 and h2 across groups (0.025, 0.095). h2 barely moves (0.03): it is
  // closer to h1 (0.07) than to any run of clearly different N_R (i2, 0.08), but 0.7 x
  // h1's motion away: not alike, it breaks. The motion of amplitude a is a sqrt(7/8).
  const double k = std::sqrt(7.0 / 8.0);
  const std::vector<StudyMember> s = {member("s1", "soft", "base", 0.50, 1e-6),
                                      member("s2", "soft", "fluid", 0.52, 1e-6),
                                      member("i1", "intermediate", "base", 0.30, 2e-7),
                                      member("i2", "intermediate", "thickness", 0.11, 2e-7),
                                      member("h1", "hard", "base", 0.10, 1e-8),
                                      member("h2", "hard", "thickness", 0.03, 1e-8),
                                      member("x", "intermediate_x0.1", "stiffness", 0.125, 1.2e-8)};
  const auto j = analyse_study(s, opt, m);
  ASSERT_EQ(j["routes"].size(), 3u);
  const auto& s2 = j["routes"][0];
  EXPECT_EQ(s2["name"], "s2");
  EXPECT_EQ(s2["against"], "s1");
  EXPECT_TRUE(s2["collapses"].get<bool>());
  EXPECT_NEAR(s2["tip_rms_over_L"].get<double>(), 0.02 * k, 2.5e-3 * 0.02);  // end-point bias 1 / 400
  EXPECT_EQ(s2["nearest_other"], "i1");  // N_R ratio 0.2 <= 1/3; 0.20 away
  EXPECT_NEAR(s2["relative_to_motion"].get<double>(), 0.02 / 0.52, 3e-3 * 0.02 / 0.52);
  const auto& i2 = j["routes"][1];
  EXPECT_EQ(i2["name"], "i2");
  EXPECT_FALSE(i2["collapses"].get<bool>());
  EXPECT_EQ(i2["nearest_other"], "h1");
  EXPECT_NEAR(i2["nearest_other_n_r_ratio"].get<double>(), 0.05, 1e-12);
  EXPECT_NEAR(i2["nearest_other_tip_rms_over_L"].get<double>(), 0.01 * k, 2.5e-3 * 0.01);
  const auto& h2 = j["routes"][2];
  EXPECT_EQ(h2["name"], "h2");
  EXPECT_EQ(h2["nearest_other"], "i2");
  EXPECT_LT(h2["tip_rms_over_L"].get<double>(), h2["nearest_other_tip_rms_over_L"].get<double>());
  EXPECT_NEAR(h2["relative_to_motion"].get<double>(), 0.7, 3e-3 * 0.7);
  EXPECT_FALSE(h2["collapses"].get<bool>());
  int named = 0;
  for (const auto& f : j["findings"]) {
    named += f.get<std::string>().find("Where it breaks: route thickness (i2)") == 0;
    named += f.get<std::string>().find("Where it breaks: route thickness (h2)") == 0;
  }
  EXPECT_EQ(named, 2);
  ASSERT_TRUE(j.contains("near_equal_n_r_across_groups"));
  EXPECT_EQ(j["near_equal_n_r_across_groups"]["pairs"], 2);
  EXPECT_NEAR(j["near_equal_n_r_across_groups"]["mean_over_L"].get<double>(), 0.06 * k, 2.5e-3 * 0.06);
}

TEST(SimilaritySet, GroupsShareNrAndThePairsAreWhatTheyClaim) {
  const StudyManifest m = read_manifest(fs::path(DMHS_SCENES) / "similarity");
  std::map<std::string, std::vector<std::pair<StudyRun, SceneGroups>>> by_group;
  std::set<std::string> routes;
  for (const StudyRun& r : m.runs) {
    const auto rs = dmhs::resolve(dmhs::read_scene_file(r.scene.string(), {}));
    by_group[r.group].emplace_back(r, scene_groups(rs));
    routes.insert(r.route);
  }
  for (const char* g : {"soft", "intermediate", "hard"}) {
    const auto& v = by_group[g];
    ASSERT_GE(v.size(), 3u) << g;
    for (const auto& [r, sg] : v)
      EXPECT_NEAR(*sg.groups.similarity / *v.front().second.groups.similarity, 1.0, 1e-3) << r.name;
  }
  // The routes the issue names: frequency, velocity, stiffness with thickness, fluid.
  for (const char* r : {"frequency", "velocity", "thickness", "fluid", "Lambda", "N_R / 10"})
    EXPECT_TRUE(routes.count(r)) << r;
  // N_R levels a factor 7 to 13 apart (soft / intermediate / hard).
  const double soft = *by_group["soft"][0].second.groups.similarity,
               inter = *by_group["intermediate"][0].second.groups.similarity,
               hard = *by_group["hard"][0].second.groups.similarity;
  EXPECT_GT(soft / inter, 5.0);
  EXPECT_GT(inter / hard, 5.0);
  // Equal N_R, other Lambda; equal Re, N_R / 10.
  for (const auto& [r, sg] : by_group["intermediate"])
    if (r.route == "Lambda") {
      EXPECT_GT(std::abs(*sg.groups.aspect / *by_group["intermediate"][0].second.groups.aspect - 1.0), 0.2);
    }
  const auto& ten = by_group["intermediate_x0.1"];
  ASSERT_EQ(ten.size(), 1u);
  EXPECT_NEAR(ten[0].second.groups.reynolds / by_group["intermediate"][0].second.groups.reynolds, 1.0, 1e-12);
  EXPECT_NEAR(*ten[0].second.groups.similarity / inter, 0.1, 1e-4);
  // Fluids: blood and water both present.
  std::set<double> densities;
  for (const auto& [g, v] : by_group)
    for (const auto& [r, sg] : v) densities.insert(sg.inputs.density);
  EXPECT_TRUE(densities.count(1000.0) && densities.count(1056.0));
}

TEST(SimilaritySet, ManifestErrorsNameTheProblem) {
  const StudyManifest m = read_manifest(fs::path(DMHS_SCENES) / "similarity");
  try {
    m.level_sets("ultra");
    FAIL();
  } catch (const dmhs::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("allowed: coarse"), std::string::npos) << e.what();
  }
  const fs::path dir = fs::temp_directory_path() / "dmhs_bad_manifest";
  fs::create_directories(dir);
  std::ofstream(dir / "similarity.toml") << "[[run]]\nname = \"a\"\ngroup = \"g\"\nroute = \"r\"\nscene = \"missing.toml\"\n";
  EXPECT_THROW(read_manifest(dir), dmhs::SceneError);
  fs::remove_all(dir);
  EXPECT_THROW(read_manifest(dir), dmhs::SceneError);
}
