#include "compare/mesh_on_mesh.hpp"

#include <fmt/format.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkProbeFilter.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "compare/readers.hpp"

namespace dmhs::compare {

namespace fs = std::filesystem;

namespace {

std::vector<TimedFile> in_window(const fs::path& case_dir, double t0, double t1) {
  const auto all = read_foam_series(case_dir);
  const double eps = 1e-9 * std::max(1.0, std::abs(t1));
  std::vector<TimedFile> in;
  for (const auto& f : all)
    if (f.time >= t0 - eps && f.time <= t1 + eps) in.push_back(f);
  if (in.empty())
    throw std::runtime_error(fmt::format("{}: no written time in the window [{:g}, {:g}] s (written from {:g} to {:g} s)",
                                         case_dir.string(), t0, t1, all.front().time, all.back().time));
  return in;
}

}  // namespace

MeshOnMesh compare_mesh_on_mesh(const fs::path& coarse_case, const fs::path& fine_case, double t0, double t1) {
  if (!(t1 >= t0)) throw std::runtime_error(fmt::format("window [{:g}, {:g}] s: the end is before the start", t0, t1));
  const FoamCaseInfo ci = read_foam_case_info(coarse_case), fi = read_foam_case_info(fine_case);
  if (std::abs(ci.length - fi.length) > 1e-9 * fi.length)
    throw std::runtime_error(fmt::format("periodic lengths differ: {} {:g} m, {} {:g} m (not the same scene?)",
                                         coarse_case.string(), ci.length, fine_case.string(), fi.length));
  const auto coarse_files = in_window(coarse_case, t0, t1), fine_files = in_window(fine_case, t0, t1);

  // Coarse side: the mean of its cell velocities over its written times.
  Samples cells;
  std::vector<double> cu, cv;
  for (const auto& f : coarse_files) {
    Samples c = read_foam_cells(f.file, ci.density);
    if (cu.empty()) {
      cu.assign(c.size(), 0.0);
      cv.assign(c.size(), 0.0);
    } else if (c.size() != cu.size()) {
      throw std::runtime_error(fmt::format("{}: {} cells, earlier times of the case {}", f.file.string(), c.size(),
                                           cu.size()));
    }
    const Field& vel = c.field("velocity");
    for (std::size_t i = 0; i < c.size(); ++i) {
      cu[i] += vel.at(i, 0) / static_cast<double>(coarse_files.size());
      cv[i] += vel.at(i, 1) / static_cast<double>(coarse_files.size());
    }
    if (cells.size() == 0) cells = std::move(c);
  }

  // Fine side: the mean of its point velocities, on the grid of its first time.
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkDoubleArray> mean;
  mean->SetName("U_mean");
  mean->SetNumberOfComponents(3);
  for (const auto& f : fine_files) {
    vtkNew<vtkXMLUnstructuredGridReader> r;
    r->SetFileName(f.file.c_str());
    r->Update();
    vtkUnstructuredGrid* g = r->GetOutput();
    if (r->GetErrorCode() != 0 || !g || g->GetNumberOfCells() == 0)
      throw std::runtime_error(fmt::format("{}: cannot read as a VTK unstructured grid", f.file.string()));
    vtkDataArray* u = g->GetPointData()->GetArray("U");
    if (!u || u->GetNumberOfComponents() < 2)
      throw std::runtime_error(fmt::format("{}: no point array 'U' (convert the case with point values)",
                                           f.file.string()));
    if (grid->GetNumberOfCells() == 0) {
      grid->DeepCopy(g);
      mean->SetNumberOfTuples(g->GetNumberOfPoints());
      mean->Fill(0.0);
    } else if (g->GetNumberOfPoints() != grid->GetNumberOfPoints()) {
      throw std::runtime_error(fmt::format("{}: {} points, earlier times of the case {}", f.file.string(),
                                           g->GetNumberOfPoints(), grid->GetNumberOfPoints()));
    }
    const double w = 1.0 / static_cast<double>(fine_files.size());
    for (vtkIdType k = 0; k < g->GetNumberOfPoints(); ++k)
      for (int c = 0; c < 2; ++c) mean->SetComponent(k, c, mean->GetComponent(k, c) + w * u->GetComponent(k, c));
  }
  grid->GetPointData()->AddArray(mean);

  // The coarse centroids in the fine mesh's mid-plane, probed.
  double b[6];
  grid->GetBounds(b);
  vtkNew<vtkPoints> pts;
  for (std::size_t i = 0; i < cells.size(); ++i) pts->InsertNextPoint(cells.x[i], cells.y[i], 0.5 * (b[4] + b[5]));
  vtkNew<vtkPolyData> probes;
  probes->SetPoints(pts);
  vtkNew<vtkProbeFilter> probe;
  probe->SetInputData(probes);
  probe->SetSourceData(grid);
  probe->Update();
  vtkDataSet* out = probe->GetOutput();
  vtkDataArray* fu = out->GetPointData()->GetArray("U_mean");
  vtkDataArray* valid = out->GetPointData()->GetArray(probe->GetValidPointMaskArrayName());
  if (!fu || !valid) throw std::runtime_error("vtkProbeFilter returned no probed velocity");

  // Norms over the coarse cells found inside the fine mesh (NaN elsewhere: skipped).
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  MeshOnMesh r;
  r.coarse_samples = coarse_files.size();
  r.fine_samples = fine_files.size();
  r.cells = cells.size();
  std::vector<double> fu_x(cells.size()), fu_y(cells.size()), fmag(cells.size()), cmag(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const auto k = static_cast<vtkIdType>(i);
    const bool found = valid->GetComponent(k, 0) != 0;
    if (!found) ++r.cells_outside;
    fu_x[i] = found ? fu->GetComponent(k, 0) : nan;
    fu_y[i] = found ? fu->GetComponent(k, 1) : nan;
    fmag[i] = std::hypot(fu_x[i], fu_y[i]);
    cmag[i] = std::hypot(cu[i], cv[i]);
  }
  const std::vector<char> all(cells.size(), 1);
  r.speed = error_norms(cmag, fmag, cells.weight, all, cells.x, cells.y);
  r.u = error_norms(cu, fu_x, cells.weight, all, cells.x, cells.y);
  r.v = error_norms(cv, fu_y, cells.weight, all, cells.x, cells.y);
  return r;
}

}  // namespace dmhs::compare
