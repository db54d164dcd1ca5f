// A mesh level against a finer one (compare/mesh_on_mesh.hpp) on hand-made cases:
// rectangular one-cell-thick meshes carrying a smooth exact field, written at three
// times of which the window keeps two whose mean is the exact field.
//   * coarse cell values = the exact field at the centroids: the error left is the
//     transfer of the fine side alone, bilinear interpolation of u = 1 - (y/H)^2 in
//     cells of height h_f, at most |u''| h_f^2 / 8 = (h_f / H)^2 / 4 (6.25e-4 at
//     h_f = H / 20) over an rms of sqrt(8/15) = 0.73: a relative L2 error below 1e-3;
//   * coarse values 10 % too large everywhere: the relative L2 error of |u| is 0.1,
//     up to that transfer error;
//   * coarse cells outside the fine mesh are counted and skipped.
#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <unistd.h>

#include "compare/mesh_on_mesh.hpp"

using namespace dmhs::compare;
namespace fs = std::filesystem;

namespace {

constexpr double L = 0.08, H = 0.01;  // [m]

double exact_u(double, double y) { return 1.0 - (y / H) * (y / H); }
double exact_v(double x, double) { return 0.1 * std::sin(2 * std::numbers::pi * x / L); }

struct Mesh {
  int nx, ny;
  double y0, y1;  // extent across [m]
};

vtkNew<vtkDoubleArray> named(const char* name, int comps) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(comps);
  return a;
}

// internal.vtu of a structured quad mesh extruded to one cell thick, with the exact
// field times `factor` as point data U and as cell data U (at the centroids).
void write_internal(const fs::path& vtu, const Mesh& m, double factor) {
  vtkNew<vtkPoints> pts;
  const double dx = L / m.nx, dy = (m.y1 - m.y0) / m.ny, dz = 1e-4;
  auto id = [&](int i, int j, int k) { return static_cast<vtkIdType>(k * (m.nx + 1) * (m.ny + 1) + j * (m.nx + 1) + i); };
  auto pu = named("U", 3);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j <= m.ny; ++j)
      for (int i = 0; i <= m.nx; ++i) {
        const double x = i * dx, y = m.y0 + j * dy;
        pts->InsertNextPoint(x, y, k * dz);
        pu->InsertNextTuple3(factor * exact_u(x, y), factor * exact_v(x, y), 0.0);
      }
  vtkNew<vtkUnstructuredGrid> g;
  g->SetPoints(pts);
  auto cu = named("U", 3), cp = named("p", 1), ct = named("shear_stress", 1);
  for (int j = 0; j < m.ny; ++j)
    for (int i = 0; i < m.nx; ++i) {
      const vtkIdType hex[8] = {id(i, j, 0),     id(i + 1, j, 0),     id(i + 1, j + 1, 0), id(i, j + 1, 0),
                                id(i, j, 1),     id(i + 1, j, 1),     id(i + 1, j + 1, 1), id(i, j + 1, 1)};
      g->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
      const double x = (i + 0.5) * dx, y = m.y0 + (j + 0.5) * dy;
      cu->InsertNextTuple3(factor * exact_u(x, y), factor * exact_v(x, y), 0.0);
      cp->InsertNextValue(0.0);
      ct->InsertNextValue(0.0);
    }
  g->GetPointData()->AddArray(pu);
  g->GetCellData()->AddArray(cu);
  g->GetCellData()->AddArray(cp);
  g->GetCellData()->AddArray(ct);
  fs::create_directories(vtu.parent_path());
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetFileName(vtu.c_str());
  w->SetInputData(g);
  ASSERT_EQ(w->Write(), 1);
}

// A case directory as `dmhs foam run` leaves it: dmhs_case.json and VTK/ with the
// series file; the field at time t_k is the exact one times factors[k].
fs::path write_case(const std::string& name, const Mesh& m, const std::vector<std::pair<double, double>>& times,
                    double length = L) {
  const fs::path d = fs::temp_directory_path() / ("dmhs_mom_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d / "VTK");
  std::ofstream(d / "dmhs_case.json") << "{\"density_kg_per_m3\": 1000, \"periodic_length_m\": " << length << "}";
  std::ofstream series(d / "VTK" / "c.vtm.series");
  series << "{\"file-series-version\": \"1.0\", \"files\": [";
  for (std::size_t k = 0; k < times.size(); ++k) {
    write_internal(d / "VTK" / ("c_" + std::to_string(k)) / "internal.vtu", m, times[k].second);
    series << (k ? ", " : "") << "{\"name\": \"c_" << k << ".vtm\", \"time\": " << times[k].first << "}";
  }
  series << "]}";
  return d;
}

}  // namespace

TEST(MeshOnMesh, ErrorIsTheCoarseSidesOwnUpToTheFineSidesTransferError) {
  // Window [0.4, 1]: t = 0 (a far-off field) is left out, the two kept average to exact.
  const fs::path fine = write_case("fine", {80, 40, -H, H}, {{0.0, 3.0}, {0.5, 0.7}, {1.0, 1.3}});
  const fs::path exact = write_case("exact", {16, 8, -H, H}, {{0.0, 5.0}, {0.5, 1.2}, {1.0, 0.8}});
  const fs::path large = write_case("large", {16, 8, -H, H}, {{0.5, 1.1}, {1.0, 1.1}});
  const MeshOnMesh a = compare_mesh_on_mesh(exact, fine, 0.4, 1.0);
  EXPECT_EQ(a.coarse_samples, 2u);
  EXPECT_EQ(a.fine_samples, 2u);
  EXPECT_EQ(a.cells, 16u * 8u);
  EXPECT_EQ(a.cells_outside, 0u);
  EXPECT_LT(a.speed.rel_l2, 1e-3);
  EXPECT_LT(a.u.rel_l2, 1e-3);
  const MeshOnMesh b = compare_mesh_on_mesh(large, fine, 0.4, 1.0);
  EXPECT_NEAR(b.speed.rel_l2, 0.1, 1.1e-3);
  EXPECT_NEAR(b.u.rel_l2, 0.1, 1.1e-3);
  EXPECT_NEAR(b.v.rel_l2, 0.1, 1.1e-3);
  for (const auto& d : {fine, exact, large}) fs::remove_all(d);
}

TEST(MeshOnMesh, CellsOutsideTheFineMeshAreCountedAndMismatchesNamed) {
  // The coarse mesh reaches 1.2 H across on 12 rows of 0.2 H: its outer rows' centroids
  // (at +-1.1 H) lie outside the fine mesh.
  const fs::path fine = write_case("fine2", {40, 20, -H, H}, {{1.0, 1.0}});
  const fs::path wide = write_case("wide", {10, 12, -1.2 * H, 1.2 * H}, {{1.0, 1.0}});
  const MeshOnMesh r = compare_mesh_on_mesh(wide, fine, 1.0, 1.0);
  EXPECT_EQ(r.cells_outside, 2u * 10u);
  EXPECT_EQ(r.speed.skipped, 2u * 10u);
  EXPECT_EQ(r.speed.points, 10u * 10u);
  const fs::path other = write_case("other", {10, 10, -H, H}, {{1.0, 1.0}}, 0.09);
  EXPECT_THROW(compare_mesh_on_mesh(other, fine, 1.0, 1.0), std::runtime_error);  // lengths differ
  EXPECT_THROW(compare_mesh_on_mesh(wide, fine, 2.0, 3.0), std::runtime_error);   // nothing in the window
  for (const auto& d : {fine, wide, other}) fs::remove_all(d);
}
