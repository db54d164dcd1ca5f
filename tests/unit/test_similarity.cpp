// The dimensionless groups (similarity/dimensionless_groups.hpp), the printed-unit
// check, the Table 1 audit and a scene's groups, against values worked out by hand
// (the arithmetic is in the comments).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "scene/resolved_scene.hpp"
#include "scene/scene_error.hpp"
#include "scene/scene_reader.hpp"
#include "similarity/dimensionless_groups.hpp"
#include "similarity/scene_groups.hpp"
#include "similarity/table1_audit.hpp"
#include "similarity/unit_dimension.hpp"

namespace fs = std::filesystem;
using namespace dmhs::similarity;

namespace {

const PrintedTable& table1() {
  static const PrintedTable t = read_table1(fs::path(DMHS_SCENES) / "table1.toml");
  return t;
}

const AuditEntry& find(const Table1Audit& a, const std::string& source, const std::string& membrane,
                       const std::string& quantity) {
  for (const AuditEntry& e : a.entries)
    if (e.source == source && e.membrane == membrane && e.quantity == quantity) return e;
  throw std::runtime_error("no entry " + source + "/" + membrane + "/" + quantity);
}

bool any_cause_contains(const AuditEntry& e, const std::string& text) {
  for (const auto& c : e.causes)
    if (c.find(text) != std::string::npos) return true;
  return false;
}

// A table whose every derived entry is printed exactly as recomputed (from the
// hand values below), for the audit to find nothing wrong in.
PrintedTable consistent_table() {
  PrintedTable t = table1();
  for (PrintedColumn& c : t.columns) {
    auto& e = c.entries;
    e["Lambda"] = e["Z"] / e["L"];
    e["Re"] = e["rho"] * e["U"] * e["Z"] / e["mu"];
    e["N_f"] = e["rho"] * e["f"] * e["f"] * std::pow(e["d"], 5) * e["L"] / e["F"];
    e["N_R"] = e["Re"] * e["N_f"];
  }
  t.units["U"] = "m s^-1";
  t.units["F"] = "N m^2";
  return t;
}

}  // namespace

TEST(DimensionlessGroups, MatchHandValuesForEveryTable1Column) {
  // Recomputed from the printed primary entries of each column:
  //   simulations: Re = 1056 * 0.9 * 0.0125 / 0.0035 = 3394.2857 (all three), Lambda = 0.0125 / 0.016 = 0.78125
  //     soft:         N_f = 1056 * 1^2 * (3e-4)^5 * 0.016 / 0.008 = 1056 * 2.43e-18 * 2 = 5.13216e-15
  //     intermediate: N_f = 1056 * (1.6e-4)^5 * 0.016 / 0.056 = 1056 * 1.048576e-19 * 0.285714 = 3.163704e-17
  //     hard:         N_f = 1056 * 2.43e-18 * 0.016 / 0.12 = 3.42144e-16
  //   experiments: Lambda = 0.015 / 0.026 = 0.5769231
  //     soft:         Re = 1000 * 0.42 * 0.015 / 0.001 = 6300, N_f = 1000 * 0.25 * 1.024e-17 * 0.026 / 2.3e-7 = 2.893913e-10
  //     intermediate: Re = 7650, N_f = 1000 * 0.027889 * 1.024e-17 * 0.026 / 2.3e-7 = 3.228334e-11
  //     hard:         Re = 3000, N_f = 1000 * 0.110889 * 1.024e-17 * 0.026 / 4.61e-6 = 6.404140e-12
  struct Hand {
    const char* source;
    const char* membrane;
    double re, lambda, n_f;
  };
  const Hand hand[] = {{"simulations", "soft", 3394.285714, 0.78125, 5.13216e-15},
                       {"simulations", "intermediate", 3394.285714, 0.78125, 3.163704e-17},
                       {"simulations", "hard", 3394.285714, 0.78125, 3.42144e-16},
                       {"experiments", "soft", 6300.0, 0.5769231, 2.893913e-10},
                       {"experiments", "intermediate", 7650.0, 0.5769231, 3.228334e-11},
                       {"experiments", "hard", 3000.0, 0.5769231, 6.404140e-12}};
  ASSERT_EQ(table1().columns.size(), 6u);
  for (const Hand& h : hand) {
    const PrintedColumn* col = nullptr;
    for (const auto& c : table1().columns)
      if (c.source == h.source && c.membrane == h.membrane) col = &c;
    ASSERT_NE(col, nullptr) << h.source << " " << h.membrane;
    const auto& e = col->entries;
    const Groups g = groups_of({e.at("rho"), e.at("mu"), e.at("U"), e.at("Z"), e.at("f"), e.at("L"), e.at("d"), e.at("F")});
    // The hand values carry 7 significant digits.
    EXPECT_NEAR(g.reynolds / h.re, 1.0, 1e-6) << h.source << " " << h.membrane;
    EXPECT_NEAR(*g.aspect / h.lambda, 1.0, 1e-6);
    EXPECT_NEAR(*g.frequency_number / h.n_f, 1.0, 1e-6) << h.source << " " << h.membrane;
    EXPECT_NEAR(*g.similarity / (h.re * h.n_f), 1.0, 2e-6);
    // Womersley number Z sqrt(2 pi f rho / mu): the simulations' 0.0125 sqrt(2 pi 1056 / 0.0035) = 17.21067
    if (std::string(h.source) == "simulations") {
      EXPECT_NEAR(*g.womersley, 17.21067, 1e-4);
    }
  }
}

TEST(DimensionlessGroups, RefuseUnphysicalInputsNamingThem) {
  EXPECT_THROW(groups_of({1000, 0.001, -0.2, 0.015, 1, {}, {}, {}}), std::invalid_argument);
  try {
    groups_of({1000, 0.0, 0.2, 0.015, 1, {}, {}, {}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("viscosity"), std::string::npos);
  }
  // Steady flow: no Womersley number, no N_f.
  const Groups g = groups_of({1000, 0.001, 0.2, 0.015, 0, 0.026, 4e-4, 1e-6});
  EXPECT_FALSE(g.womersley);
  EXPECT_FALSE(g.frequency_number);
  EXPECT_NEAR(*g.aspect, 0.015 / 0.026, 1e-15);
}

TEST(UnitDimension, ReadsPrintedUnits) {
  EXPECT_EQ(parse_unit("Pa s"), (Dimension{1, -1, -1}));
  EXPECT_EQ(parse_unit("kg m^-3 s^-2"), (Dimension{1, -3, -2}));
  EXPECT_EQ(parse_unit("N m^2"), (Dimension{1, 3, -2}));
  EXPECT_EQ(parse_unit("m.s^-1"), (Dimension{0, 1, -1}));
  EXPECT_EQ(to_string(parse_unit("N m^2")), "kg m^3 s^-2");
  EXPECT_EQ(to_string(parse_unit("m m^-1")), "1");
  EXPECT_THROW(parse_unit("furlong"), std::invalid_argument);
  EXPECT_THROW(parse_unit("m^x"), std::invalid_argument);
}

TEST(Table1Audit, FindsNothingInAConsistentTable) {
  const Table1Audit a = audit_table1(consistent_table());
  for (const AuditEntry& e : a.entries) {
    EXPECT_FALSE(e.flagged) << e.source << " " << e.membrane << " " << e.quantity;
    EXPECT_TRUE(e.causes.empty()) << e.source << " " << e.membrane << " " << e.quantity;
  }
  for (const UnitFinding& u : a.units) EXPECT_TRUE(u.consistent) << u.quantity;
}

TEST(Table1Audit, NamesAnExponentSlipAndARoundedEntry) {
  PrintedTable t = consistent_table();
  for (PrintedColumn& c : t.columns) {
    if (c.source == "experiments" && c.membrane == "hard") c.entries["N_f"] *= 10.0;  // 6.404e-12 printed as 6.404e-11
    if (c.source == "simulations") c.entries["Re"] = 1056 * 0.9 * 0.012 / 0.0035;   // computed with Z = 0.012
  }
  const Table1Audit a = audit_table1(t);
  const AuditEntry& nf = find(a, "experiments", "hard", "N_f");
  EXPECT_TRUE(nf.flagged);
  EXPECT_NEAR(nf.ratio, 10.0, 1e-9);
  EXPECT_TRUE(any_cause_contains(nf, "10^1"));
  // N_R is the product of the printed Re and N_f only up to that factor.
  EXPECT_TRUE(any_cause_contains(find(a, "experiments", "hard", "N_R/(Re N_f)"), "10^-1"));
  const AuditEntry& re = find(a, "simulations", "soft", "Re");
  EXPECT_FALSE(re.flagged);  // 4 % off, inside the 5 % tolerance, but explained
  EXPECT_TRUE(any_cause_contains(re, "Z = 0.012 in place of 0.0125"));
  // No explanation for an entry nothing explains.
  for (PrintedColumn& c : t.columns)
    if (c.source == "experiments" && c.membrane == "soft") c.entries["Re"] *= 1.37;
  const Table1Audit b = audit_table1(t);
  const AuditEntry& odd = find(b, "experiments", "soft", "Re");
  EXPECT_TRUE(odd.flagged);
  EXPECT_TRUE(any_cause_contains(odd, "not evident"));
}

TEST(Table1Audit, PrintedTable1Findings) {
  const Table1Audit a = audit_table1(table1());
  // Reproducible: both Lambdas, the experiments' Re; the simulations' Re within 4 %
  // (3259 for 3394.3: Z = 0.012 reproduces it).
  EXPECT_FALSE(find(a, "simulations", "all", "Lambda").flagged);
  EXPECT_FALSE(find(a, "experiments", "all", "Lambda").flagged);
  for (const char* m : {"soft", "intermediate", "hard"}) {
    EXPECT_FALSE(find(a, "experiments", m, "Re").flagged);
    const AuditEntry& re = find(a, "simulations", m, "Re");
    EXPECT_NEAR(re.ratio, 3259.0 / 3394.285714, 1e-6);
    EXPECT_TRUE(any_cause_contains(re, "Z = 0.012"));
    // The simulations' N_f is 10^4-10^6 above what the printed d and F give.
    const AuditEntry& nf = find(a, "simulations", m, "N_f");
    EXPECT_TRUE(nf.flagged);
    EXPECT_GT(nf.ratio, 1e4);
  }
  // The experiments' soft N_R is printed a factor 10 below Re N_f (6300 * 3.11e-10 = 1.96e-6);
  // the intermediate N_f a factor 10 above (3.47e-10 for 3.228e-11 * 1.075).
  EXPECT_NEAR(find(a, "experiments", "soft", "N_R/(Re N_f)").ratio, 1.96e-7 / (6300 * 3.11e-10), 1e-9);
  EXPECT_TRUE(any_cause_contains(find(a, "experiments", "soft", "N_R"), "10^-1"));
  EXPECT_TRUE(any_cause_contains(find(a, "experiments", "intermediate", "N_f"), "10^1"));
  // Units: U printed as an acceleration, F with the sign of its length exponent flipped.
  for (const UnitFinding& u : a.units) {
    if (u.quantity == "U") {
      EXPECT_FALSE(u.consistent);
    } else if (u.quantity == "F") {
      EXPECT_FALSE(u.consistent);
      EXPECT_NE(u.cause.find("wrong sign"), std::string::npos);
    } else {
      EXPECT_TRUE(u.consistent) << u.quantity;
    }
  }
}

TEST(Table1Audit, MissingFileAndKeyAreNamed) {
  EXPECT_THROW(read_table1("/nonexistent/table1.toml"), dmhs::SceneError);
  const fs::path f = fs::temp_directory_path() / "dmhs_table1_missing_key.toml";
  std::ofstream(f) << "[units]\nZ = \"m\"\n";
  try {
    read_table1(f);
    FAIL();
  } catch (const dmhs::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("[units].F"), std::string::npos) << e.what();  // the first missing row
  }
  fs::remove(f);
}

TEST(SceneGroups, IntermediateValveSceneByHand) {
  const auto rs = dmhs::resolve(dmhs::read_scene_file(std::string(DMHS_SCENES) + "/valve_intermediate.toml", {}));
  const SceneGroups g = scene_groups(rs);
  // U = forcing.peak_velocity = 0.9 m/s; d = 1 mm, F = 2.322e-4 N m:
  //   N_R = 1056^2 * 1^2 * 1e-15 * 0.9 * 0.0125 * 0.016 / (0.0035 * 2.322e-4) = 2.469847e-7
  EXPECT_EQ(g.velocity_source, "forcing.peak_velocity");
  ASSERT_TRUE(g.leaflet);
  EXPECT_NEAR(g.leaflet->thickness, 1e-3, 1e-12);
  EXPECT_NEAR(g.leaflet->flexural_rigidity / 2.322e-4, 1.0, 1e-12);
  EXPECT_NEAR(g.groups.reynolds / 3394.285714, 1.0, 1e-6);
  EXPECT_NEAR(*g.groups.similarity / 2.469847e-7, 1.0, 1e-6);
  // The chain maps back to the same plate: EI = 2 k_a l.
  EXPECT_NEAR(2.0 * g.leaflet->k_hinge * g.leaflet->spacing / 2.322e-4, 1.0, 1e-12);
  // With another U everything but N_f scales with it.
  const SceneGroups h = scene_groups(rs, 0.45, "test");
  EXPECT_NEAR(*h.groups.similarity / *g.groups.similarity, 0.5, 1e-12);
  EXPECT_NEAR(*h.groups.frequency_number / *g.groups.frequency_number, 1.0, 1e-12);
}

TEST(SceneGroups, VelocityFromARunIsTheLargestChannelMaximum) {
  const fs::path dir = fs::temp_directory_path() / "dmhs_groups_run";
  fs::create_directories(dir);
  std::ofstream(dir / "probes.csv") << "time_s,centreline_velocity_m_per_s,channel_max_velocity_m_per_s\n"
                                       "0,0,0\n0.25,0.5,0.61\n0.5,0.1,0.2\n0.75,-0.4,-0.83\n";
  const MeasuredVelocity m = max_channel_velocity(dir);
  EXPECT_EQ(m.column, "channel_max_velocity_m_per_s");
  EXPECT_DOUBLE_EQ(m.value, 0.83);
  EXPECT_DOUBLE_EQ(m.time, 0.75);
  std::ofstream(dir / "probes.csv") << "time_s,centreline_velocity_m_per_s\n0,0\n0.5,bad\n";
  EXPECT_THROW(max_channel_velocity(dir), std::runtime_error);
  fs::remove_all(dir);
  EXPECT_THROW(max_channel_velocity(dir), std::runtime_error);
}
