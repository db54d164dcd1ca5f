#include "compare/comparison.hpp"

#include <fmt/format.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "compare/metrics.hpp"
#include "compare/readers.hpp"
#include "compare/regions.hpp"
#include "compare/vortex_centres.hpp"
#include "compare/wall_shear.hpp"

namespace dmhs::compare {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The samples of one side that the time matching selects.
std::vector<TimedFile> select_times(const std::vector<TimedFile>& all, const CompareOptions& o, const char* side) {
  if (o.mode == CompareOptions::Mode::time) {
    const auto best = std::min_element(all.begin(), all.end(), [&](const TimedFile& a, const TimedFile& b) {
      return std::abs(a.time - o.t0) < std::abs(b.time - o.t0);
    });
    if (std::abs(best->time - o.t0) > o.time_tolerance)
      throw std::runtime_error(fmt::format("--time {:g} s: the nearest {} sample is at {:g} s, more than the tolerance "
                                           "{:g} s away (samples from {:g} to {:g} s)",
                                           o.t0, side, best->time, o.time_tolerance, all.front().time,
                                           all.back().time));
    return {*best};
  }
  const double eps = 1e-9 * std::max(1.0, std::abs(o.t1));
  std::vector<TimedFile> in;
  for (const auto& f : all) {
    if (f.time < o.t0 - eps || f.time > o.t1 + eps) continue;
    if (o.mode == CompareOptions::Mode::phase) {
      // distance to the nearest time at phase phi: t = (k + phi) P
      const double k = std::round(f.time / o.period - o.phase);
      if (std::abs(f.time - (k + o.phase) * o.period) > o.time_tolerance) continue;
    }
    in.push_back(f);
  }
  if (in.empty() && o.mode == CompareOptions::Mode::phase)
    throw std::runtime_error(fmt::format("--phase {:g} --period {:g} s: no {} sample within {:g} s of that phase in "
                                         "[{:g}, {:g}] s (samples from {:g} to {:g} s)",
                                         o.phase, o.period, side, o.time_tolerance, o.t0, o.t1, all.front().time,
                                         all.back().time));
  if (in.empty())
    throw std::runtime_error(fmt::format("--window {:g} {:g} s: no {} sample in it (samples from {:g} to {:g} s)", o.t0,
                                         o.t1, side, all.front().time, all.back().time));
  return in;
}

// Running mean of fields on fixed points; a point stays covered only while every
// sample covers it.
struct Mean {
  std::map<std::string, Field> sum;
  std::vector<char> covered;
  std::vector<double> min_kernel_sum;
  int samples = 0;
  void add(const std::map<std::string, Field>& f, const std::vector<char>& cov, const std::vector<double>* ks) {
    if (samples == 0) {
      sum = f;
      covered = cov;
      if (ks) min_kernel_sum = *ks;
    } else {
      for (auto& [name, s] : sum)
        for (std::size_t i = 0; i < s.values.size(); ++i) s.values[i] += f.at(name).values[i];
      for (std::size_t i = 0; i < covered.size(); ++i) covered[i] = covered[i] && cov[i];
      if (ks)
        for (std::size_t i = 0; i < min_kernel_sum.size(); ++i) min_kernel_sum[i] = std::min(min_kernel_sum[i], (*ks)[i]);
    }
    ++samples;
  }
  std::map<std::string, Field> mean() const {
    auto m = sum;
    for (auto& [name, f] : m)
      for (double& v : f.values) v /= samples;
    for (auto& [name, f] : m)
      for (std::size_t i = 0; i < covered.size(); ++i)
        if (!covered[i])
          for (int c = 0; c < f.components; ++c) f.values[i * f.components + c] = nan;
    return m;
  }
};

// f minus its area-weighted mean over the points where both sides are finite.
std::vector<double> less_mean(const std::vector<double>& f, const std::vector<double>& other,
                              const std::vector<double>& w) {
  double s = 0, a = 0;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (!std::isnan(f[i]) && !std::isnan(other[i])) s += w[i] * f[i], a += w[i];
  std::vector<double> out(f);
  for (double& v : out) v -= a > 0 ? s / a : 0.0;
  return out;
}

json read_json_or_null(const fs::path& f) {
  if (!fs::exists(f)) return nullptr;
  try {
    std::ifstream in(f);
    return json::parse(in);
  } catch (const std::exception&) {
    return nullptr;
  }
}

// Median and largest GCI of the reference's velocity stations, and the GCI of its
// scalar results, from the grid-convergence JSON (reports/grid_convergence.py).
json reference_uncertainty(const fs::path& file) {
  if (file.empty()) return nullptr;
  const json j = read_json_or_null(file);
  if (j.is_null() || !j.contains("quantities"))
    throw std::runtime_error(fmt::format("--reference-gci {}: not a grid-convergence JSON (no 'quantities')",
                                         file.string()));
  std::vector<double> station;
  json scalars = json::object();
  for (const auto& [name, q] : j.at("quantities").items()) {
    if (name.rfind("|U", 0) == 0) station.push_back(q.at("gci_fine").get<double>());
    else
      scalars[name] = {{"gci_fine", q.at("gci_fine")}, {"reliable", q.value("reliable", false)},
                       {"extrapolated", q.value("extrapolated", nan)},
                       // (the order the GCI is judged against: 2, or a corner's Stokes exponent)
                       {"formal_order", q.value("formal_order", 2.0)}};
  }
  std::sort(station.begin(), station.end());
  json out{{"file", file.string()},
           {"kind", j.value("kind", "")},
           {"levels", j.value("levels", json::array())},
           {"cells", j.value("cells", json::array())},
           {"scalars", scalars}};
  if (!station.empty())
    out["velocity_stations"] = {{"points", station.size()},
                                {"median_gci_fine", station[station.size() / 2]},
                                {"max_gci_fine", station.back()}};
  return out;
}

// Exact fields for the interpolation error: the plane-Poiseuille shape 1 - (y/Z)^2
// and a smooth 2D field cos(2 pi x / Lx) cos(pi y / (2 Y)), Y the domain's half height.
double poiseuille_shape(double, double y, double Z, double, double) { return 1 - (y / Z) * (y / Z); }
double smooth_2d(double x, double y, double, double Lx, double Y) {
  return std::cos(2 * std::numbers::pi * x / Lx) * std::cos(0.5 * std::numbers::pi * y / Y);
}

json interpolation_error(const Samples& particles, const Samples& cells, const InterpolationOptions& base,
                         const ParticleRunInfo& info, const std::vector<char>& fluid) {
  const double Y = info.valve ? info.chamber_radius : info.half_width;
  json out = json::object();
  using Exact = double (*)(double, double, double, double, double);
  for (const auto& [name, f] : {std::pair<const char*, Exact>{"poiseuille_shape", poiseuille_shape},
                                std::pair<const char*, Exact>{"smooth_2d", smooth_2d}}) {
    Samples s;
    s.x = particles.x;
    s.y = particles.y;
    s.weight = particles.weight;
    Field v{1, {}};
    for (std::size_t i = 0; i < s.size(); ++i) v.values.push_back(f(s.x[i], s.y[i], info.half_width, info.length, Y));
    s.fields["f"] = v;
    std::vector<double> exact(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) exact[i] = f(cells.x[i], cells.y[i], info.half_width, info.length, Y);
    for (const Method m : {Method::shepard, Method::mls}) {
      InterpolationOptions o = base;
      o.method = m;
      const auto r = interpolate(s, cells.x, cells.y, {"f"}, o);
      out[name][method_name(m)] =
          to_json(error_norms(r.fields.at("f").values, exact, cells.weight, fluid, cells.x, cells.y), "1");
    }
  }
  return out;
}

vtkNew<vtkDoubleArray> cell_array(const char* name, const std::vector<double>& v, int comps = 1) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(comps);
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size() / comps));
  for (std::size_t i = 0; i < v.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), v[i]);
  return a;
}

// Write a VTK XML file (binary) under a temporary name, then rename it into place.
template <class Writer, class Data>
void write_vtk_atomic(const fs::path& target, Data* data) {
  const fs::path tmp = target.parent_path() / fmt::format(".{}.tmp", target.filename().string());
  vtkNew<Writer> writer;
  writer->SetFileName(tmp.c_str());
  writer->SetInputData(data);
  writer->SetDataModeToBinary();
  if (writer->Write() != 1) throw std::runtime_error("cannot write " + tmp.string());
  fs::rename(tmp, target);
}

// wall_shear.vtp: the boundary faces' centres with both methods' wall shear stress
// (ParaView: plot over the points, or colour the boundary).
void write_boundary_vtp(const fs::path& target, const Samples& b) {
  vtkNew<vtkPoints> pts;
  for (std::size_t i = 0; i < b.size(); ++i) pts->InsertNextPoint(b.x[i], b.y[i], 0.0);
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  poly->GetPointData()->AddArray(cell_array("face_length_m", b.weight));
  for (const auto& [name, f] : b.fields) {
    std::vector<double> v = f.values;
    if (f.components == 2) {  // as 3-vectors
      v.clear();
      for (std::size_t i = 0; i < b.size(); ++i) v.insert(v.end(), {f.at(i, 0), f.at(i, 1), 0.0});
    }
    poly->GetPointData()->AddArray(cell_array(name.c_str(), v, f.components == 2 ? 3 : 1));
  }
  write_vtk_atomic<vtkXMLPolyDataWriter>(target, poly.GetPointer());
}

void write_atomic_text(const fs::path& target, const std::string& text) {
  const fs::path tmp = target.parent_path() / fmt::format(".{}.tmp", target.filename().string());
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, target);
}

}  // namespace

json run_comparison(const CompareOptions& opt) {
  if ((opt.mode == CompareOptions::Mode::window || opt.mode == CompareOptions::Mode::phase) && !(opt.t1 > opt.t0))
    throw std::runtime_error(fmt::format("--window {:g} {:g}: the end must be later than the start", opt.t0, opt.t1));
  if (opt.mode == CompareOptions::Mode::phase && (!(opt.period > 0) || opt.phase < 0 || opt.phase >= 1))
    throw std::runtime_error(fmt::format("--phase {:g} --period {:g}: allowed phase [0, 1) and period > 0", opt.phase,
                                         opt.period));
  if (fs::exists(opt.out / "comparison.json") && !opt.overwrite)
    throw std::runtime_error(fmt::format("--out {}: holds an earlier comparison; pass --overwrite to replace it",
                                         opt.out.string()));
  // Everything is read and computed before anything is written.
  const ParticleRunInfo info = read_particle_run_info(opt.particles);
  const FoamCaseInfo foam = read_foam_case_info(opt.mesh);
  if (std::abs(foam.length - info.length) > 1e-9 * info.length)
    throw std::runtime_error(fmt::format("periodic lengths differ: particles {:g} m, mesh {:g} m (not the same scene?)",
                                         info.length, foam.length));
  const auto mesh_all = read_foam_series(opt.mesh);
  const bool steady = opt.mode == CompareOptions::Mode::steady;
  const auto mesh_files = steady ? std::vector<TimedFile>{mesh_all.back()} : select_times(mesh_all, opt, "mesh");
  std::vector<TimedFile> particle_files;
  if (!steady) particle_files = select_times(read_particle_series(opt.particles), opt, "particle");
  if (steady && opt.steady_snapshots) {
    const json m = read_json_or_null(opt.particles / "metrics.json");
    const json* a = m.is_object() && m.contains("valve") && m["valve"].contains("averaging") ? &m["valve"]["averaging"]
                                                                                             : nullptr;
    if (!a || !a->value("complete", false))
      throw std::runtime_error(fmt::format("--steady-snapshots: {} has no completed averaging window in metrics.json",
                                           opt.particles.string()));
    const double t0 = a->at("start_s").get<double>(), t1 = t0 + a->at("window_s").get<double>();
    for (const auto& f : read_particle_series(opt.particles))
      if (f.time >= t0 - 1e-9 && f.time <= t1 + 1e-9) particle_files.push_back(f);
    if (particle_files.empty())
      throw std::runtime_error(fmt::format("--steady-snapshots: no snapshot of {} in its averaging window [{:g}, {:g}] s",
                                           opt.particles.string(), t0, t1));
  }

  InterpolationOptions io;
  io.method = opt.method;
  io.support = opt.support > 0 ? opt.support : info.support;
  io.period_x = info.length;

  // Mesh side.
  Samples cells;
  Mean mesh_mean;
  for (const auto& f : mesh_files) {
    Samples c = read_foam_cells(f.file, foam.density);
    std::map<std::string, Field> fields;
    if (steady) {
      for (const char* n : {"velocity", "pressure", "shear_stress"}) {
        const std::string mean = fmt::format("mean_{}", n);
        if (!c.fields.count(mean))
          throw std::runtime_error(fmt::format("{}: no '{}' (--steady needs the case's fieldAverage means)",
                                               f.file.string(), mean));
        fields[n] = c.fields.at(mean);
      }
    } else {
      for (const char* n : {"velocity", "pressure", "shear_stress"}) fields[n] = c.fields.at(n);
    }
    mesh_mean.add(fields, std::vector<char>(c.size(), 1), nullptr);
    if (cells.size() == 0) cells = std::move(c);
  }
  const auto mesh = mesh_mean.mean();

  // Particle side, interpolated onto the cell centroids.
  const std::vector<std::string> names{"velocity", "pressure", "shear_stress"};
  Mean part_mean;
  std::vector<Samples> particle_samples;
  if (steady && !opt.steady_snapshots)
    particle_samples.push_back(read_particle_mean_fields(opt.particles / "mean_fields.vtp", info.dx));
  else
    for (const auto& f : particle_files) particle_samples.push_back(read_particle_snapshot(f.file));
  for (const Samples& p : particle_samples) {
    const auto r = interpolate(p, cells.x, cells.y, names, io);
    part_mean.add(r.fields, r.covered, &r.kernel_sum);
  }
  const Samples& last_particles = particle_samples.back();
  const auto part = part_mean.mean();

  // Errors of the particle fields against the mesh's, per region. A `paper` case
  // (inlet and outlet instead of periodic ends) may reach beyond the particle run's
  // periodic domain [0, Lx]: only the cells inside it are compared (with the
  // default inlet and outlet lengths that is every cell).
  auto regions = valve_regions(info, cells.x, cells.y, cells.weight);
  const double eps = 1e-9 * info.length;
  std::vector<char> inside(cells.size(), 1);
  std::size_t outside = 0;
  for (std::size_t i = 0; i < cells.size(); ++i)
    if (cells.x[i] < -eps || cells.x[i] > info.length + eps) inside[i] = 0, ++outside;
  for (auto& r : regions)
    for (std::size_t i = 0; i < cells.size(); ++i) r.mask[i] = r.mask[i] && inside[i];
  // With inlet and outlet the pressure falls along the channel by the drive, which
  // the periodic particle pressure carries as a body force instead: the pressure
  // fields are compared only in the matched variant.
  const bool compare_pressure = foam.boundary != "paper";
  const auto pu = component(part.at("velocity"), 0), pv = component(part.at("velocity"), 1);
  const auto mu = component(mesh.at("velocity"), 0), mv = component(mesh.at("velocity"), 1);
  const auto pmag = magnitude(part.at("velocity")), mmag = magnitude(mesh.at("velocity"));
  const auto& ptau = part.at("shear_stress").values;
  const auto& mtau = mesh.at("shear_stress").values;
  const auto pp = less_mean(part.at("pressure").values, mesh.at("pressure").values, cells.weight);
  const auto mp = less_mean(mesh.at("pressure").values, part.at("pressure").values, cells.weight);
  json errors = json::object();
  for (const auto& r : regions) {
    auto norms = [&](const std::vector<double>& a, const std::vector<double>& b, const char* unit) {
      return to_json(error_norms(a, b, cells.weight, r.mask, cells.x, cells.y), unit);
    };
    errors[r.name] = {{"velocity_magnitude", norms(pmag, mmag, "m/s")},
                      {"u", norms(pu, mu, "m/s")},
                      {"v", norms(pv, mv, "m/s")},
                      {"shear_stress", norms(ptau, mtau, "Pa")},
                      {"pressure_less_mean",
                       compare_pressure ? norms(pp, mp, "Pa")
                                        : json{{"note", "not compared: the paper variant's pressure carries the "
                                                        "drive as a mean gradient, the periodic particle run's "
                                                        "as a body force"}}}};
  }
  std::size_t covered = 0, compared = 0;
  double area = 0, covered_area = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (!inside[i]) continue;
    ++compared;
    area += cells.weight[i];
    if (part_mean.covered[i]) ++covered, covered_area += cells.weight[i];
  }
  std::vector<fs::path> wall_vtus;
  if (steady) {
    for (const auto& f : mesh_all)
      // (the initial state, t = 0, carries no wall shear stress)
      if (f.time >= foam.average_start - 1e-9 && f.time > 0) wall_vtus.push_back(f.file);
  } else {
    for (const auto& f : mesh_files) wall_vtus.push_back(f.file);
  }
  Samples boundary;
  const json wall_shear = wall_shear_comparison(wall_vtus, foam.density, cells, particle_samples, io,
                                                info.valve ? info.leaflet_thickness : 2 * info.dx, info.dx, &boundary);
  json times_p = json::array(), times_m = json::array();
  for (const auto& f : particle_files) times_p.push_back(f.time);
  for (const auto& f : mesh_files) times_m.push_back(f.time);
  const char* mode = steady                                   ? "steady"
                     : opt.mode == CompareOptions::Mode::time  ? "time"
                     : opt.mode == CompareOptions::Mode::phase ? "phase"
                                                               : "window";
  json j{{"particles", opt.particles.string()},
         {"mesh", opt.mesh.string()},
         {"mode", mode},
         {"time_s", opt.mode == CompareOptions::Mode::time ? json(opt.t0) : json(nullptr)},
         {"window_s", opt.mode == CompareOptions::Mode::window || opt.mode == CompareOptions::Mode::phase
                          ? json{opt.t0, opt.t1}
                          : json(nullptr)},
         {"phase", opt.mode == CompareOptions::Mode::phase ? json{{"phase", opt.phase}, {"period_s", opt.period}}
                                                            : json(nullptr)},
         {"particle_sample_times_s", steady && !opt.steady_snapshots ? json("mean_fields.vtp") : times_p},
         {"mesh_sample_times_s", steady ? json("fieldAverage means at the last written time") : times_m},
         {"interpolation",
          {{"method", method_name(io.method)},
           {"support_m", io.support},
           {"min_kernel_sum", io.min_kernel_sum},
           {"particle_spacing_m", info.dx}}},
         {"mesh_info",
          {{"cells", cells.size()},
           {"level", foam.level},
           {"boundary", foam.boundary},
           {"x_range_m", {foam.x_min, foam.x_max}}}},
         {"coverage",
          {{"cells_covered", covered},
           {"cells", compared},
           {"cells_outside_particle_domain", outside},
           {"fraction", compared ? static_cast<double>(covered) / static_cast<double>(compared) : 0.0},
           {"area_fraction", area > 0 ? covered_area / area : 0.0}}},
         {"errors", errors},
         {"wall_shear_stress", wall_shear},
         {"vortex_centres", vortex_centres(info, cells, pu, pv, mu, mv)},
         {"interpolation_error", interpolation_error(last_particles, cells, io, info, regions.front().mask)},
         {"reference_uncertainty", reference_uncertainty(opt.reference_gci)}};
  const json pm = read_json_or_null(opt.particles / "metrics.json"), fs_ = read_json_or_null(opt.mesh / "status.json");
  j["costs"] = {{"particle_wall_s", pm.is_object() ? pm.value("wall_time_s", nan) : nan},
                {"particle_steps", pm.is_object() ? pm.value("steps", 0LL) : 0LL},
                {"particles", pm.is_object() && pm.contains("particles") ? pm["particles"] : json(nullptr)},
                {"mesh_solver_wall_s", fs_.is_object() ? fs_.value("solver_wall_s", nan) : nan},
                {"mesh_time_steps", fs_.is_object() ? fs_.value("time_steps", 0LL) : 0LL}};

  // comparison.vtu: the mesh with both fields and their difference.
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(mesh_files.front().file.c_str());
  reader->Update();
  vtkNew<vtkUnstructuredGrid> grid;
  grid->CopyStructure(reader->GetOutput());
  auto vec3 = [](const Field& f) {
    std::vector<double> v;
    for (std::size_t i = 0; i < f.values.size() / 2; ++i) v.insert(v.end(), {f.at(i, 0), f.at(i, 1), 0.0});
    return v;
  };
  const auto pvel = vec3(part.at("velocity")), mvel = vec3(mesh.at("velocity"));
  std::vector<double> dvel(pvel.size()), dmag(pmag.size()), dtau(ptau.size()), cov(cells.size()), region(cells.size());
  for (std::size_t i = 0; i < pvel.size(); ++i) dvel[i] = pvel[i] - mvel[i];
  for (std::size_t i = 0; i < pmag.size(); ++i) {
    dmag[i] = pmag[i] - mmag[i];
    dtau[i] = ptau[i] - mtau[i];
    cov[i] = part_mean.covered[i];
    for (std::size_t k = 1; k < regions.size(); ++k)
      if (regions[k].mask[i] && !regions[k].name.starts_with("station_")) region[i] = static_cast<double>(k);
  }
  auto* cd = grid->GetCellData();
  cd->AddArray(cell_array("particle_velocity", pvel, 3));
  cd->AddArray(cell_array("mesh_velocity", mvel, 3));
  cd->AddArray(cell_array("velocity_difference", dvel, 3));
  cd->AddArray(cell_array("velocity_magnitude_difference", dmag));
  cd->AddArray(cell_array("particle_shear_stress", ptau));
  cd->AddArray(cell_array("mesh_shear_stress", mtau));
  cd->AddArray(cell_array("shear_stress_difference", dtau));
  cd->AddArray(cell_array("particle_pressure_less_mean", pp));
  cd->AddArray(cell_array("mesh_pressure_less_mean", mp));
  cd->AddArray(cell_array("covered", cov));
  cd->AddArray(cell_array("min_kernel_sum", part_mean.min_kernel_sum));
  cd->AddArray(cell_array("region", region));  // 0 other, then vtu.region_codes_from_1

  fs::create_directories(opt.out);
  const fs::path vtu = opt.out / "comparison.vtu";
  write_vtk_atomic<vtkXMLUnstructuredGridWriter>(vtu, grid.GetPointer());
  if (boundary.size() > 0) write_boundary_vtp(opt.out / "wall_shear.vtp", boundary);
  json regions_legend = json::array();
  for (std::size_t k = 1; k < regions.size(); ++k)
    if (!regions[k].name.starts_with("station_")) regions_legend.push_back(regions[k].name);
  j["vtu"] = {{"file", vtu.string()}, {"region_codes_from_1", regions_legend}};
  if (boundary.size() > 0) j["wall_shear_vtp"] = (opt.out / "wall_shear.vtp").string();
  json stations = json::array();  // upstream to downstream
  for (const auto& [name, xs] : valve_stations(info)) stations.push_back({{"name", name}, {"x_m", xs}});
  j["stations"] = stations;
  write_atomic_text(opt.out / "comparison.json", j.dump(2) + "\n");
  return j;
}

}  // namespace dmhs::compare
