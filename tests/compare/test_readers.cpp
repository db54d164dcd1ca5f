// Readers on small hand-made files: cell centroids and areas of a one-cell-thick
// mesh (a trapezoidal hexahedron and a wedge), kinematic pressure scaled to Pa, and
// the particle reader keeping only the fluid with weight m / rho.
#include <gtest/gtest.h>

#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "compare/readers.hpp"

using namespace dmhs::compare;
namespace fs = std::filesystem;

namespace {
fs::path temp_dir(const char* name) {
  const fs::path d = fs::temp_directory_path() / (std::string("dmhs_compare_") + name + "_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

vtkNew<vtkDoubleArray> array(const char* name, int comps, std::initializer_list<double> v) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(comps);
  for (double x : v) a->InsertNextValue(x);
  return a;
}
}  // namespace

TEST(Readers, FoamCellsHaveTheirPolygonCentroidAndArea) {
  // Trapezoid (0,0) (2,0) (1.5,1) (0.5,1), area 1.5, centroid (1, 4/9); triangle
  // (2,0) (3,0) (2,1), area 1/2, centroid (7/3, 1/3); extruded to z = 0.1.
  vtkNew<vtkPoints> pts;
  const double xy[6][2] = {{0, 0}, {2, 0}, {1.5, 1}, {0.5, 1}, {3, 0}, {2, 1}};
  for (double z : {0.0, 0.1})
    for (const auto& p : xy) pts->InsertNextPoint(p[0], p[1], z);
  vtkNew<vtkUnstructuredGrid> g;
  g->SetPoints(pts);
  // The hexahedron listed with a side face first (as OpenFOAM's converter may write
  // it): points 0-1-7-6 lie in the x-z plane y = 0.
  const vtkIdType hex[8] = {0, 1, 7, 6, 3, 2, 8, 9}, wedge[6] = {1, 4, 5, 7, 10, 11};
  g->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
  g->InsertNextCell(VTK_WEDGE, 6, wedge);
  g->GetCellData()->AddArray(array("U", 3, {1, 2, 0, 3, 4, 0}));
  g->GetCellData()->AddArray(array("p", 1, {2, -1}));
  g->GetCellData()->AddArray(array("shear_stress", 1, {0.5, 0.25}));
  const fs::path f = temp_dir("foam") / "internal.vtu";
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetFileName(f.c_str());
  w->SetInputData(g);
  ASSERT_EQ(w->Write(), 1);

  const Samples s = read_foam_cells(f, 1000.0);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s.weight[0], 1.5, 1e-14);
  EXPECT_NEAR(s.x[0], 1.0, 1e-14);
  EXPECT_NEAR(s.y[0], 4.0 / 9.0, 1e-14);
  EXPECT_NEAR(s.weight[1], 0.5, 1e-14);
  EXPECT_NEAR(s.x[1], 7.0 / 3.0, 1e-14);
  EXPECT_NEAR(s.y[1], 1.0 / 3.0, 1e-14);
  EXPECT_EQ(s.field("velocity").at(1, 1), 4.0);
  EXPECT_EQ(s.field("pressure").at(0), 2000.0);  // kinematic 2 m^2/s^2 times 1000 kg/m^3
  EXPECT_EQ(s.field("pressure").at(1), -1000.0);
  EXPECT_THROW(s.field("mean_velocity"), std::runtime_error);
  EXPECT_THROW(read_foam_cells(f.parent_path() / "missing.vtu", 1.0), std::runtime_error);
  fs::remove_all(f.parent_path());
}

TEST(Readers, PatchFacesHaveTheirTraceCentreLengthNormalAndWallShearInPa) {
  // One face of a one-cell-thick mesh: the segment (1,1) -> (4,5) (length 5) extruded in z.
  vtkNew<vtkPoints> pts;
  pts->InsertNextPoint(1, 1, 0);
  pts->InsertNextPoint(4, 5, 0);
  pts->InsertNextPoint(4, 5, 0.1);
  pts->InsertNextPoint(1, 1, 0.1);
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  poly->AllocateEstimate(1, 4);
  const vtkIdType quad[4] = {0, 1, 2, 3};
  poly->InsertNextCell(VTK_QUAD, 4, quad);
  poly->GetCellData()->AddArray(array("wallShearStress", 3, {3e-3, 4e-3, 0}));  // kinematic, |.| = 5e-3
  const fs::path f = temp_dir("patch") / "walls.vtp";
  vtkNew<vtkXMLPolyDataWriter> w;
  w->SetFileName(f.c_str());
  w->SetInputData(poly);
  ASSERT_EQ(w->Write(), 1);
  const Samples s = read_foam_patch(f, 1000.0);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s.x[0], 2.5, 1e-14);
  EXPECT_NEAR(s.y[0], 3.0, 1e-14);
  EXPECT_NEAR(s.weight[0], 5.0, 1e-14);
  EXPECT_NEAR(s.field("wall_shear_stress").at(0), 5.0, 1e-12);
  // normal perpendicular to the trace (3, 4) / 5, either sign
  EXPECT_NEAR(std::abs(s.field("normal").at(0, 0) * 3 + s.field("normal").at(0, 1) * 4), 0.0, 1e-14);
  EXPECT_NEAR(std::hypot(s.field("normal").at(0, 0), s.field("normal").at(0, 1)), 1.0, 1e-14);
  fs::remove_all(f.parent_path());
}

TEST(Readers, ParticleSnapshotKeepsTheFluidWithVolumeMassOverDensity) {
  vtkNew<vtkPoints> pts;
  pts->InsertNextPoint(0.1, 0.2, 0);
  pts->InsertNextPoint(0.3, 0.4, 0);
  pts->InsertNextPoint(0.5, 0.6, 0);
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  auto* pd = poly->GetPointData();
  pd->AddArray(array("velocity", 3, {1, 2, 0, 3, 4, 0, 5, 6, 0}));
  pd->AddArray(array("density", 1, {1000, 1010, 990}));
  pd->AddArray(array("pressure", 1, {1, 2, 3}));
  pd->AddArray(array("shear_stress", 1, {0.1, 0.2, 0.3}));
  pd->AddArray(array("mass", 1, {2.0, 2.0, 2.0}));
  vtkNew<vtkIntArray> phase;
  phase->SetName("phase");
  for (int v : {0, 1, 0}) phase->InsertNextValue(v);  // the middle one is a wall particle
  pd->AddArray(phase);
  const fs::path f = temp_dir("particles") / "p.vtp";
  vtkNew<vtkXMLPolyDataWriter> w;
  w->SetFileName(f.c_str());
  w->SetInputData(poly);
  ASSERT_EQ(w->Write(), 1);

  const Samples s = read_particle_snapshot(f);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s.x[1], 0.5);
  EXPECT_DOUBLE_EQ(s.weight[0], 2.0 / 1000);
  EXPECT_DOUBLE_EQ(s.weight[1], 2.0 / 990);
  EXPECT_EQ(s.field("velocity").at(1, 0), 5.0);
  EXPECT_EQ(s.field("shear_stress").at(1), 0.3);
  fs::remove_all(f.parent_path());
}

// The case description: the paper variant's extent along the channel (x_range_m) is
// read so that the comparator can restrict itself to the particle run's periodic
// domain; a case without it spans [0, periodic length].
TEST(Readers, FoamCaseInfoReadsTheBoundaryVariantAndTheExtentAlongTheChannel) {
  const fs::path d = temp_dir("caseinfo");
  {
    std::ofstream(d / "dmhs_case.json") << R"({"density_kg_per_m3": 1056, "periodic_length_m": 0.086,
      "boundary": "paper", "x_range_m": [-0.01, 0.096], "level": 2, "cells": 7, "average_start_s": 0.5})";
  }
  const FoamCaseInfo paper = read_foam_case_info(d);
  EXPECT_EQ(paper.boundary, "paper");
  EXPECT_DOUBLE_EQ(paper.x_min, -0.01);
  EXPECT_DOUBLE_EQ(paper.x_max, 0.096);
  EXPECT_DOUBLE_EQ(paper.length, 0.086);
  {
    std::ofstream(d / "dmhs_case.json") << R"({"density_kg_per_m3": 1056, "periodic_length_m": 0.086,
      "boundary": "matched"})";
  }
  const FoamCaseInfo matched = read_foam_case_info(d);
  EXPECT_DOUBLE_EQ(matched.x_min, 0.0);
  EXPECT_DOUBLE_EQ(matched.x_max, 0.086);
  fs::remove_all(d);
}
