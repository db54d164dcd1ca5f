#include "foam/foam_postprocess.hpp"

#include <fmt/format.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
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

namespace {

// One monitored signal: samples (t, v).
struct Series {
  std::string name;
  std::vector<double> t, v;
};

// g(t) from the log (the last meanVelocityForce line of each time step) as the
// driving pressure drop rho g Lx [Pa]; also written to postProcessing/dmhs/driving_force.csv.
Series driving_force_series(const fs::path& case_dir, const nlohmann::json& info) {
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
  const double rho = info.value("density_kg_per_m3", 0.0), L = info.value("periodic_length_m", 0.0);
  Series out{"driving_pressure_drop_pa", t, {}};
  std::string csv = "time_s,g_x_m_per_s2,driving_pressure_drop_pa\n";
  for (std::size_t k = 0; k < t.size(); ++k) {
    out.v.push_back(rho * g[k] * L);
    csv += fmt::format("{:.10g},{:.10g},{:.10g}\n", t[k], g[k], rho * g[k] * L);
  }
  fs::create_directories(case_dir / "postProcessing/dmhs");
  write_text_atomic(case_dir / "postProcessing/dmhs/driving_force.csv", csv);
  return out;
}

// The numeric rows of a function object's output file ("t v ...", "t (u v w) ...";
// comment lines start with #), parentheses dropped.
std::vector<std::vector<double>> read_rows(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    for (char& ch : line)
      if (ch == '(' || ch == ')') ch = ' ';
    std::istringstream ss(line);
    std::vector<double> r;
    double x = 0;
    while (ss >> x) r.push_back(x);
    if (!r.empty()) rows.push_back(std::move(r));
  }
  return rows;
}

// The rows of postProcessing/FO/<start>/FILE over a run and its continuations (one
// <start> directory per start time), in time order; a row at or before the last
// time already read (a restart repeats its start) is dropped.
std::vector<std::vector<double>> function_object_rows(const fs::path& case_dir, const std::string& fo,
                                                      const std::string& file) {
  std::vector<std::pair<double, fs::path>> starts;
  const fs::path root = case_dir / "postProcessing" / fo;
  if (!fs::exists(root)) return {};
  for (const auto& e : fs::directory_iterator(root)) {
    const std::string name = e.path().filename().string();
    char* endp = nullptr;
    const double t = std::strtod(name.c_str(), &endp);
    if (e.is_directory() && endp != name.c_str() && *endp == '\0' && fs::exists(e.path() / file))
      starts.emplace_back(t, e.path() / file);
  }
  std::sort(starts.begin(), starts.end());
  std::vector<std::vector<double>> rows;
  for (const auto& [t0, path] : starts)
    for (auto& r : read_rows(path))
      if (rows.empty() || r[0] > rows.back()[0]) rows.push_back(std::move(r));
  return rows;
}

// Inlet/outlet set-up: rho (<p>_inlet - <p>_outlet) [Pa] from the area-averaged
// section pressures; also written to postProcessing/dmhs/section_pressure_drop.csv.
Series section_pressure_drop_series(const fs::path& case_dir, const nlohmann::json& info) {
  const auto in = function_object_rows(case_dir, "inletPressure", "surfaceFieldValue.dat");
  const auto out_rows = function_object_rows(case_dir, "outletPressure", "surfaceFieldValue.dat");
  const std::size_t n = std::min(in.size(), out_rows.size());
  const double rho = info.value("density_kg_per_m3", 0.0);
  Series out{"inlet_outlet_pressure_drop_pa", {}, {}};
  std::string csv = "time_s,section_pressure_drop_pa\n";
  for (std::size_t k = 0; k < n; ++k) {
    if (in[k].size() < 2 || out_rows[k].size() < 2) break;
    out.t.push_back(in[k][0]);
    out.v.push_back(rho * (in[k][1] - out_rows[k][1]));
    csv += fmt::format("{:.10g},{:.10g}\n", in[k][0], out.v.back());
  }
  fs::create_directories(case_dir / "postProcessing/dmhs");
  write_text_atomic(case_dir / "postProcessing/dmhs/section_pressure_drop.csv", csv);
  return out;
}

// The flow rate per unit depth as a bulk velocity Q / (2 Z) [m/s], Q = <u> A_fluid / Lx,
// from the volume-mean velocity (volumeMeanU function object); also written to
// postProcessing/dmhs/bulk_velocity.csv.
Series bulk_velocity_series(const fs::path& case_dir, const nlohmann::json& info) {
  Series out{"bulk_velocity_m_per_s", {}, {}};
  const auto rows = function_object_rows(case_dir, "volumeMeanU", "volFieldValue.dat");
  if (rows.empty()) return out;
  const auto range = info.value("x_range_m", std::vector<double>{0.0, 0.0});
  const double Lx = range.size() == 2 ? range[1] - range[0] : 0.0, Z = info.value("half_width_m", 0.0);
  const double scale = Lx > 0 && Z > 0 ? info.value("fluid_area_m2", 0.0) / (2 * Z * Lx) : 0.0;
  std::string csv = "time_s,bulk_velocity_m_per_s\n";
  for (const auto& r : rows) {
    if (r.size() < 2) continue;
    const double t = r[0], ux = r[1];
    out.t.push_back(t);
    out.v.push_back(ux * scale);
    csv += fmt::format("{:.10g},{:.10g}\n", t, ux * scale);
  }
  fs::create_directories(case_dir / "postProcessing/dmhs");
  write_text_atomic(case_dir / "postProcessing/dmhs/bulk_velocity.csv", csv);
  return out;
}

}  // namespace

std::vector<ProbeColumn> probe_series(const fs::path& case_dir, const nlohmann::json& info) {
  std::vector<std::string> names;
  if (info.contains("probe_names")) names = info["probe_names"].get<std::vector<std::string>>();
  const auto u = function_object_rows(case_dir, "probes", "U");
  const auto p = function_object_rows(case_dir, "probes", "p");
  if (names.empty() || u.empty()) return {};
  const std::size_t n = names.size();
  const double rho = info.value("density_kg_per_m3", 0.0);
  std::vector<ProbeColumn> cols;
  cols.push_back({"time_s", {}});
  for (const auto& name : names)
    for (const char* q : {"_u_m_per_s", "_v_m_per_s", "_p_pa"}) cols.push_back({name + q, {}});
  // Rows of U and p at the same times (both written every time step); a short last
  // row (a run cut off while writing) ends the series.
  for (std::size_t k = 0; k < u.size(); ++k) {
    if (u[k].size() < 1 + 3 * n) break;
    const bool have_p = k < p.size() && p[k].size() >= 1 + n && p[k][0] == u[k][0];
    cols[0].v.push_back(u[k][0]);
    for (std::size_t j = 0; j < n; ++j) {
      cols[1 + 3 * j].v.push_back(u[k][1 + 3 * j]);
      cols[2 + 3 * j].v.push_back(u[k][2 + 3 * j]);
      cols[3 + 3 * j].v.push_back(have_p ? rho * p[k][1 + j] : std::nan(""));
    }
  }
  std::string csv;
  for (std::size_t c = 0; c < cols.size(); ++c) csv += (c ? "," : "") + cols[c].name;
  csv += "\n";
  for (std::size_t k = 0; k < cols[0].v.size(); ++k) {
    for (std::size_t c = 0; c < cols.size(); ++c) csv += fmt::format("{}{:.10g}", c ? "," : "", cols[c].v[k]);
    csv += "\n";
  }
  fs::create_directories(case_dir / "postProcessing/dmhs");
  write_text_atomic(case_dir / "postProcessing/dmhs/probes.csv", csv);
  return cols;
}

nlohmann::json flow_statistics(const fs::path& case_dir, const nlohmann::json& info) {
  // The monitored signal of the drive: the force that holds the flux (matched,
  // flux-controlled), the flux a prescribed force gives (matched, constant or
  // sinusoidal g), or the pressure drop a fixed inlet velocity needs (paper).
  const bool matched = info.value("boundary", "matched") == "matched";
  const bool prescribed = info.contains("prescribed_g_m_per_s2") && !info["prescribed_g_m_per_s2"].is_null();
  const Series bulk = bulk_velocity_series(case_dir, info);
  const Series force = !matched     ? section_pressure_drop_series(case_dir, info)
                       : prescribed ? bulk
                                    : driving_force_series(case_dir, info);
  nlohmann::json out = nlohmann::json::object();
  if (force.t.size() < 3) return out;
  const auto probes = probe_series(case_dir, info);
  const double b = force.t.back(), a = std::min(info.value("average_start_s", 0.0), b);

  // Means and batch-means standard errors over the averaging window [a, b].
  auto stats = [&](const Series& s) {
    const auto w = window_statistics(s.t, s.v, a, b);
    return nlohmann::json{{"mean", w.mean}, {"standard_error", w.standard_error}, {"window_s", {a, b}}};
  };
  out[force.name] = stats(force);
  if (bulk.t.size() >= 3) out[bulk.name] = stats(bulk);
  nlohmann::json pm, pse;
  for (std::size_t c = 1; c < probes.size(); ++c) {
    const auto s = window_statistics(probes[0].v, probes[c].v, a, b);
    pm[probes[c].name] = s.mean;
    pse[probes[c].name] = s.standard_error;
  }
  if (!probes.empty()) out["probes"] = {{"mean", pm}, {"standard_error", pse}, {"window_s", {a, b}}};

  // The particle side's steadiness test (analysis/steadiness.hpp) on the force and
  // the probe velocities, all resampled to bin means of w/64 on one time grid (the
  // solver writes every time step; the test's window means do not need more).
  const double sw = info.value("steady_window_s", 0.0);
  if (sw > 0) {
    // A probe velocity is judged against the flow's velocity scale U (its own mean
    // may be near zero), the drive against its own mean.
    const double U = std::abs(info.value("mean_velocity_m_per_s", 0.0));
    std::vector<std::vector<double>> ts{force.t}, vs{force.v};
    std::vector<std::string> names{force.name};
    std::vector<double> scales{0.0};
    for (std::size_t c = 1; c < probes.size(); ++c)
      if (probes[c].name.find("_p_pa") == std::string::npos) {
        ts.push_back(probes[0].v);
        vs.push_back(probes[c].v);
        names.push_back(probes[c].name);
        scales.push_back(U);
      }
    const double t0 = force.t.front();
    const auto grid = uniform_bin_means(ts, vs, t0, b, sw / 64);
    const auto first =
        first_steady_time(grid.t, grid.signals, sw, info.value("steady_tolerance", 0.01), t0, scales);
    out["first_steady_time_s"] = first ? first->time : -1.0;
    out["steady_test"] = fmt::format(
        "two-window means (window {:g} s, analysis/steadiness.hpp) of {} (probe velocities relative to U)", sw,
        fmt::join(names, ", "));
    out["averaged_after_steady"] = first && first->time <= a + 1e-9;
    if (first) {
      nlohmann::json ch;
      for (std::size_t j = 0; j < names.size(); ++j)
        ch[names[j]] = {{"relative", first->changes[j].relative}, {"significance", first->changes[j].significance}};
      out["steady_changes"] = ch;
    }
  }
  return out;
}

}  // namespace dmhs::foam
