#include "foam/foam_postprocess.hpp"

#include <fmt/format.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

#include "analysis/steadiness.hpp"
#include "io/atomic_file.hpp"

namespace dmhs::foam {

namespace fs = std::filesystem;

int add_shear_stress_to_vtk(const fs::path& case_dir, double mu, double rho) {
  int updated = 0;
  if (!fs::exists(case_dir / "VTK")) return 0;
  for (const auto& entry : fs::directory_iterator(case_dir / "VTK")) {
    const fs::path file = entry.path() / "internal.vtu";
    if (!entry.is_directory() || !fs::exists(file)) continue;
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(file.c_str());
    reader->Update();
    vtkUnstructuredGrid* grid = reader->GetOutput();
    vtkDataArray* grad = grid->GetCellData()->GetArray("grad(U)");
    if (!grad || grad->GetNumberOfComponents() != 9) continue;
    vtkNew<vtkDoubleArray> tau;
    tau->SetName("shear_stress");
    tau->SetNumberOfTuples(grad->GetNumberOfTuples());
    for (vtkIdType c = 0; c < grad->GetNumberOfTuples(); ++c) {
      double g[9];
      grad->GetTuple(c, g);  // row-major (d/dx_i u_j) -- S is symmetric either way
      double ss = 0;         // S:S
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          const double s = 0.5 * (g[3 * i + j] + g[3 * j + i]);
          ss += s * s;
        }
      tau->SetValue(c, mu * std::sqrt(2 * ss));
    }
    grid->GetCellData()->AddArray(tau);
    // The time-averaged shear stress from fieldAverage of |devReff|: tau = rho |devReff| / sqrt 2.
    if (vtkDataArray* m = grid->GetCellData()->GetArray("mag(turbulenceProperties:devReff)Mean")) {
      vtkNew<vtkDoubleArray> mean;
      mean->SetName("mean_shear_stress");
      mean->SetNumberOfTuples(m->GetNumberOfTuples());
      for (vtkIdType c = 0; c < m->GetNumberOfTuples(); ++c) mean->SetValue(c, rho * m->GetTuple1(c) / std::sqrt(2.0));
      grid->GetCellData()->AddArray(mean);
    }
    const fs::path tmp = entry.path() / ".internal.vtu.tmp";
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToBinary();
    if (writer->Write() != 1) throw std::runtime_error("cannot write " + tmp.string());
    fs::rename(tmp, file);
    ++updated;
  }
  return updated;
}

nlohmann::json driving_force_statistics(const fs::path& case_dir, const nlohmann::json& info) {
  std::ifstream in(case_dir / "log.pimpleFoam");
  std::vector<double> t, g;
  std::string line;
  const std::regex time_re(R"(^Time = (\S+))"), g_re(R"(pressure gradient = (\S+))");
  double now = 0, last_g = 0;
  bool have = false;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, time_re)) {
      if (have) t.push_back(now), g.push_back(last_g);
      now = std::stod(m[1].str());
      have = false;
    } else if (std::regex_search(line, m, g_re)) {
      last_g = std::stod(m[1].str());
      have = true;
    }
  }
  if (have) t.push_back(now), g.push_back(last_g);
  nlohmann::json out;
  if (t.size() < 3) return out;
  const double rho = info.value("density_kg_per_m3", 0.0), L = info.value("periodic_length_m", 0.0);
  std::string csv = "time_s,g_x_m_per_s2,driving_pressure_drop_pa\n";
  for (std::size_t k = 0; k < t.size(); ++k) csv += fmt::format("{:.10g},{:.10g},{:.10g}\n", t[k], g[k], rho * g[k] * L);
  fs::create_directories(case_dir / "postProcessing/dmhs");
  write_text_atomic(case_dir / "postProcessing/dmhs/driving_force.csv", csv);
  const double a = std::min(info.value("average_start_s", 0.0), t.back()), b = t.back();
  const auto w = window_statistics(t, g, a, b);
  out["driving_pressure_drop_pa"] = {{"mean", rho * L * w.mean},
                                     {"standard_error", rho * L * w.standard_error},
                                     {"window_s", {a, b}}};
  const double sw = info.value("steady_window_s", 0.0);
  if (sw > 0) {
    const auto first = first_steady_time(t, {g}, sw, info.value("steady_tolerance", 0.01));
    out["first_steady_time_s"] = first ? first->time : -1.0;
    out["steady_test"] = "two-window means of g (analysis/steadiness.hpp), window " + fmt::format("{:g} s", sw);
  }
  return out;
}

namespace {
// "time value" rows of a surfaceFieldValue.dat file (comment lines start with #).
void read_series(const fs::path& file, std::vector<double>& t, std::vector<double>& v) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double a = 0, b = 0;
    if (ss >> a >> b) t.push_back(a), v.push_back(b);
  }
}
}  // namespace

nlohmann::json section_pressure_drop_statistics(const fs::path& case_dir, const nlohmann::json& info) {
  std::vector<double> ti, pi, to, po;
  read_series(case_dir / "postProcessing/inletPressure/0/surfaceFieldValue.dat", ti, pi);
  read_series(case_dir / "postProcessing/outletPressure/0/surfaceFieldValue.dat", to, po);
  nlohmann::json out;
  const std::size_t n = std::min(ti.size(), to.size());
  if (n < 3) return out;
  const double rho = info.value("density_kg_per_m3", 0.0);
  std::vector<double> t(ti.begin(), ti.begin() + static_cast<std::ptrdiff_t>(n)), dp(n);
  std::string csv = "time_s,section_pressure_drop_pa\n";
  for (std::size_t k = 0; k < n; ++k) {
    dp[k] = rho * (pi[k] - po[k]);
    csv += fmt::format("{:.10g},{:.10g}\n", t[k], dp[k]);
  }
  fs::create_directories(case_dir / "postProcessing/dmhs");
  write_text_atomic(case_dir / "postProcessing/dmhs/section_pressure_drop.csv", csv);
  const double a = std::min(info.value("average_start_s", 0.0), t.back()), b = t.back();
  const auto w = window_statistics(t, dp, a, b);
  out["inlet_outlet_pressure_drop_pa"] = {{"mean", w.mean}, {"standard_error", w.standard_error}, {"window_s", {a, b}}};
  const double sw = info.value("steady_window_s", 0.0);
  if (sw > 0) {
    const auto first = first_steady_time(t, {dp}, sw, info.value("steady_tolerance", 0.01));
    out["first_steady_time_s"] = first ? first->time : -1.0;
    out["steady_test"] = "two-window means of the pressure drop (analysis/steadiness.hpp), window " +
                         fmt::format("{:g} s", sw);
  }
  return out;
}

}  // namespace dmhs::foam
