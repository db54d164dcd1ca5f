// The OpenFOAM case files dmhs writes, checked without OpenFOAM: the gmsh input
// follows the boundary loop (arcs split below 90 degrees, every patch named), the
// boundary retyping sets the patch types, and the ASCII field lists round-trip.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "foam/foam_dictionaries.hpp"
#include "foam/foam_fields.hpp"
#include "foam/gmsh_geo.hpp"
#include "geometry/boundary_loop.hpp"

using namespace dmhs;
using namespace dmhs::foam;

namespace {
MeshSizes sizes() {
  MeshSizes m;
  m.core = 1e-3;
  m.wall = 3e-4;
  m.wall_band = 4e-3;
  m.tip = 2e-4;
  m.tip_band = 2e-3;
  m.section_nodes = 41;
  m.thickness = 1e-3;
  return m;
}
int count(const std::string& s, const std::regex& r) {
  return static_cast<int>(std::distance(std::sregex_iterator(s.begin(), s.end(), r), std::sregex_iterator()));
}
}  // namespace

TEST(FoamCaseFiles, ValveGeoHasEveryPatchAndArcsBelowAQuarterTurn) {
  ValveSpec spec;
  spec.length = 0.086;
  const ValveGeometry g{spec};
  const auto loop = valve_boundary_loop(g);
  const std::string geo = gmsh_geo(loop, sizes(), {g.leaflet_tip(0), g.leaflet_tip(1)});
  for (const char* patch : {"walls", "leaflets", "inlet", "outlet", "frontAndBack"})
    EXPECT_NE(geo.find(std::string("Physical Surface(\"") + patch + "\")"), std::string::npos) << patch;
  // Arcs: 2 chamber arcs (~109 degrees: 2 pieces each), 2 fillets (< 90: 1 each),
  // 2 tips (180: 2 each) -> at least 10 Circle pieces.
  EXPECT_GE(count(geo, std::regex(R"(Circle\(\d+\))")), 10);
  int lines = 0;
  for (const auto& s : loop) lines += s.kind == BoundarySegment::Kind::line;
  EXPECT_EQ(count(geo, std::regex(R"(\nLine\(\d+\))")), lines);
  EXPECT_NE(geo.find("Mesh.Algorithm = 6;"), std::string::npos);  // 8 crashes gmsh 4.8.4
  EXPECT_EQ(geo.find("Transfinite Surface"), std::string::npos);  // not a rectangle
  EXPECT_NE(geo.find("Field[4] = Threshold"), std::string::npos);  // tip refinement
}

TEST(FoamCaseFiles, ChannelGeoIsStructured) {
  const std::string geo = gmsh_geo(channel_boundary_loop(0.0125, 0.004), sizes(), {});
  EXPECT_NE(geo.find("Transfinite Surface{1};"), std::string::npos);
  EXPECT_NE(geo.find("Using Bump"), std::string::npos);  // graded towards the walls
}

TEST(FoamCaseFiles, BoundaryRetypingSetsPatchTypes) {
  const std::string file = R"(FoamFile { version 2.0; format ascii; class polyBoundaryMesh; object boundary; }
4
(
    frontAndBack
    {
        type            patch;
        physicalType    patch;
        nFaces          10;
        startFace       5;
    }
    walls
    {
        type            patch;
        physicalType    patch;
        nFaces          4;
        startFace       15;
    }
    inlet
    {
        type            patch;
        physicalType    patch;
        nFaces          2;
        startFace       19;
    }
    outlet
    {
        type            patch;
        physicalType    patch;
        nFaces          2;
        startFace       21;
    }
)
)";
  CaseSetup c;
  c.periodic = true;
  c.section_shift = 0.086;
  const std::string out = retype_boundary(file, c);
  EXPECT_NE(out.find("frontAndBack\n    {\n        type            empty;"), std::string::npos) << out;
  EXPECT_NE(out.find("walls\n    {\n        type            wall;"), std::string::npos);
  EXPECT_NE(out.find("neighbourPatch  outlet;"), std::string::npos);
  EXPECT_NE(out.find("separationVector (0.086 0 0);"), std::string::npos);
  EXPECT_NE(out.find("separationVector (-0.086 0 0);"), std::string::npos);
  EXPECT_NE(out.find("nFaces          2;\n        startFace       21;"), std::string::npos);  // counts kept
  EXPECT_EQ(out.find("physicalType"), std::string::npos);
  c.periodic = false;
  const std::string paper = retype_boundary(file, c);
  EXPECT_EQ(paper.find("cyclicAMI"), std::string::npos);
  EXPECT_THROW(retype_boundary(std::regex_replace(file, std::regex("outlet"), "sideways"), c), std::runtime_error);
}

TEST(FoamCaseFiles, VectorListsRoundTrip) {
  const std::vector<Vec3> v = {{1.5, -2.25e-3, 0}, {0, 3.0, 1e-12}};
  const auto path = std::filesystem::temp_directory_path() / "dmhs_test_U";
  {
    std::ofstream f(path);
    f << foam_header("volVectorField", "U", "0") << "dimensions [0 1 -1 0 0 0 0];\ninternalField   "
      << nonuniform_vectors(v) << ";\nboundaryField\n{\n    inlet\n    {\n        type fixedValue;\n        value "
      << nonuniform_vectors({{7, 8, 9}}) << ";\n    }\n}\n";
  }
  const auto back = read_internal_vectors(path);
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(back[i][k], v[i][k]);
  const auto inlet = read_patch_vectors(path, "inlet");
  ASSERT_EQ(inlet.size(), 1u);
  EXPECT_EQ(inlet[0][2], 9.0);
  std::filesystem::remove(path);
}
