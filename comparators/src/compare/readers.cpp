#include "compare/readers.hpp"

#include <fmt/format.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <toml++/toml.h>

namespace dmhs::compare {

namespace fs = std::filesystem;

namespace {

void require(const fs::path& p) {
  if (!fs::exists(p)) throw std::runtime_error(fmt::format("{}: no such file", p.string()));
}

vtkDataArray* array_or_throw(vtkFieldData* d, const char* name, const fs::path& file) {
  vtkDataArray* a = d ? d->GetArray(name) : nullptr;
  if (!a) throw std::runtime_error(fmt::format("{}: no array '{}'", file.string(), name));
  return a;
}

Field copy_field(vtkDataArray* a, int components) {
  Field f;
  f.components = components;
  const vtkIdType n = a->GetNumberOfTuples();
  f.values.reserve(static_cast<std::size_t>(n * components));
  for (vtkIdType i = 0; i < n; ++i)
    for (int c = 0; c < components; ++c) f.values.push_back(a->GetComponent(i, c));
  return f;
}

double time_value(vtkFieldData* fd) {
  vtkDataArray* t = fd ? fd->GetArray("TimeValue") : nullptr;
  return t && t->GetNumberOfTuples() > 0 ? t->GetTuple1(0) : 0.0;
}

vtkNew<vtkXMLPolyDataReader> read_vtp(const fs::path& vtp) {
  require(vtp);
  vtkNew<vtkXMLPolyDataReader> r;
  r->SetFileName(vtp.c_str());
  r->Update();
  if (r->GetErrorCode() != 0 || !r->GetOutput())
    throw std::runtime_error(fmt::format("{}: cannot read as VTK PolyData", vtp.string()));
  return r;
}

}  // namespace

ParticleRunInfo read_particle_run_info(const fs::path& run_dir) {
  const fs::path f = run_dir / "scene.resolved.toml";
  require(f);
  toml::table t;
  try {
    t = toml::parse_file(f.string());
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: {}", f.string(), e.what()));
  }
  auto num = [&](const char* path) {
    const auto v = t.at_path(path).value<double>();
    if (!v) throw std::runtime_error(fmt::format("{}: no number '{}'", f.string(), path));
    return *v;
  };
  ParticleRunInfo i;
  i.dx = num("derived.dx");
  i.support = num("derived.support_radius");
  i.length = num("derived.length");
  i.density = num("fluid.density");
  i.valve = t.at_path("geometry.type").value<std::string>().value_or("") == "valve";
  i.half_width = num("geometry.half_width");
  if (i.valve) {
    i.chamber_radius = num("valve.chamber_radius");
    i.leaflet_length = num("valve.leaflet_length");
    i.leaflet_thickness = num("valve.leaflet_thickness");
    i.opening_angle = num("valve.opening_angle");
  }
  return i;
}

std::vector<TimedFile> read_particle_series(const fs::path& run_dir) {
  const fs::path f = run_dir / "particles.pvd";
  require(f);
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  // <DataSet timestep="0.5" ... file="snapshots/particles_00001.vtp"/>
  const std::regex ds(R"re(<DataSet[^>]*timestep="([^"]+)"[^>]*file="([^"]+)")re");
  std::vector<TimedFile> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), ds); it != std::sregex_iterator(); ++it)
    out.push_back({std::stod((*it)[1].str()), run_dir / (*it)[2].str()});
  if (out.empty()) throw std::runtime_error(fmt::format("{}: no snapshots listed", f.string()));
  std::sort(out.begin(), out.end(), [](const TimedFile& a, const TimedFile& b) { return a.time < b.time; });
  return out;
}

Samples read_particle_snapshot(const fs::path& vtp) {
  const auto r = read_vtp(vtp);
  vtkPolyData* poly = r->GetOutput();
  vtkPointData* pd = poly->GetPointData();
  vtkDataArray* phase = array_or_throw(pd, "phase", vtp);
  vtkDataArray* mass = array_or_throw(pd, "mass", vtp);
  vtkDataArray* rho = array_or_throw(pd, "density", vtp);
  vtkDataArray* vel = array_or_throw(pd, "velocity", vtp);
  vtkDataArray* p = array_or_throw(pd, "pressure", vtp);
  vtkDataArray* tau = array_or_throw(pd, "shear_stress", vtp);
  vtkDataArray* wall_force = pd->GetArray("wall_viscous_force");  // optional (older runs lack it)
  Samples s;
  s.time = time_value(poly->GetFieldData());
  Field v{2, {}}, pf{1, {}}, tf{1, {}}, wf{2, {}};
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    if (phase->GetTuple1(i) != 0) continue;  // fluid only
    double x[3];
    poly->GetPoint(i, x);
    s.x.push_back(x[0]);
    s.y.push_back(x[1]);
    s.weight.push_back(mass->GetTuple1(i) / rho->GetTuple1(i));
    v.values.push_back(vel->GetComponent(i, 0));
    v.values.push_back(vel->GetComponent(i, 1));
    pf.values.push_back(p->GetTuple1(i));
    tf.values.push_back(tau->GetTuple1(i));
    if (wall_force) {
      wf.values.push_back(wall_force->GetComponent(i, 0));
      wf.values.push_back(wall_force->GetComponent(i, 1));
    }
  }
  s.fields["velocity"] = std::move(v);
  s.fields["pressure"] = std::move(pf);
  s.fields["shear_stress"] = std::move(tf);
  if (wall_force) s.fields["wall_viscous_force"] = std::move(wf);
  return s;
}

Samples read_particle_mean_fields(const fs::path& vtp, double dx) {
  const auto r = read_vtp(vtp);
  vtkPolyData* poly = r->GetOutput();
  vtkPointData* pd = poly->GetPointData();
  Samples s;
  s.time = time_value(poly->GetFieldData());
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double x[3];
    poly->GetPoint(i, x);
    s.x.push_back(x[0]);
    s.y.push_back(x[1]);
    s.weight.push_back(dx * dx);
  }
  s.fields["velocity"] = copy_field(array_or_throw(pd, "mean_velocity", vtp), 2);
  s.fields["velocity_rms"] = copy_field(array_or_throw(pd, "velocity_rms", vtp), 2);
  s.fields["pressure"] = copy_field(array_or_throw(pd, "mean_pressure", vtp), 1);
  s.fields["shear_stress"] = copy_field(array_or_throw(pd, "mean_shear_stress", vtp), 1);
  return s;
}

std::vector<TimedFile> read_foam_series(const fs::path& case_dir) {
  const fs::path vtk = case_dir / "VTK";
  if (!fs::is_directory(vtk))
    throw std::runtime_error(fmt::format("{}: no VTK folder (run `dmhs foam run` on the case)", case_dir.string()));
  fs::path series;
  for (const auto& e : fs::directory_iterator(vtk))
    if (e.path().string().ends_with(".vtm.series")) series = e.path();
  if (series.empty()) throw std::runtime_error(fmt::format("{}: no .vtm.series file", vtk.string()));
  nlohmann::json j;
  try {
    std::ifstream in(series);
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: {}", series.string(), e.what()));
  }
  std::vector<TimedFile> out;
  for (const auto& f : j.at("files")) {
    const std::string name = f.at("name").get<std::string>();  // <case>_<index>.vtm
    const fs::path vtu = vtk / name.substr(0, name.size() - 4) / "internal.vtu";
    if (fs::exists(vtu)) out.push_back({f.at("time").get<double>(), vtu});
  }
  if (out.empty()) throw std::runtime_error(fmt::format("{}: no internal.vtu listed", series.string()));
  std::sort(out.begin(), out.end(), [](const TimedFile& a, const TimedFile& b) { return a.time < b.time; });
  return out;
}

FoamCaseInfo read_foam_case_info(const fs::path& case_dir) {
  const fs::path f = case_dir / "dmhs_case.json";
  require(f);
  nlohmann::json j;
  try {
    std::ifstream in(f);
    j = nlohmann::json::parse(in);
    FoamCaseInfo i;
    i.density = j.at("density_kg_per_m3").get<double>();
    i.length = j.at("periodic_length_m").get<double>();
    i.level = j.value("level", -1);
    i.average_start = j.value("average_start_s", 0.0);
    i.cells = j.value("cells", 0LL);
    i.boundary = j.value("boundary", "");
    i.x_max = i.length;
    if (j.contains("x_range_m")) {
      i.x_min = j["x_range_m"].at(0).get<double>();
      i.x_max = j["x_range_m"].at(1).get<double>();
    }
    return i;
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("{}: {}", f.string(), e.what()));
  }
}

Samples read_foam_cells(const fs::path& vtu, double density) {
  require(vtu);
  vtkNew<vtkXMLUnstructuredGridReader> r;
  r->SetFileName(vtu.c_str());
  r->Update();
  vtkUnstructuredGrid* g = r->GetOutput();
  if (r->GetErrorCode() != 0 || !g || g->GetNumberOfCells() == 0)
    throw std::runtime_error(fmt::format("{}: cannot read as a VTK unstructured grid", vtu.string()));
  Samples s;
  // Centroid and area of each cell's x-y polygon: the points of the cell's lower
  // plane (z below the cell's mid-plane: 4 of a hexahedron's 8, 3 of a wedge's 6, in
  // whatever order the converter wrote them), ordered by angle about their mean (the
  // cells are convex), then the shoelace formula.
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c) {
    const int type = g->GetCellType(c);
    const int n = type == VTK_HEXAHEDRON ? 4 : type == VTK_WEDGE ? 3 : 0;
    if (n == 0)
      throw std::runtime_error(fmt::format("{}: cell {} has VTK type {} (expected hexahedra and wedges of a "
                                           "one-cell-thick 2D mesh)", vtu.string(), c, type));
    g->GetCellPoints(c, ids);
    double zmin = 1e300, zmax = -1e300;
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) {
      double p[3];
      g->GetPoint(ids->GetId(k), p);
      zmin = std::min(zmin, p[2]);
      zmax = std::max(zmax, p[2]);
    }
    std::vector<std::array<double, 2>> poly;
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) {
      double p[3];
      g->GetPoint(ids->GetId(k), p);
      if (p[2] < 0.5 * (zmin + zmax)) poly.push_back({p[0], p[1]});
    }
    if (static_cast<int>(poly.size()) != n)
      throw std::runtime_error(fmt::format("{}: cell {} is not one cell thick in z ({} points in its lower plane, "
                                           "expected {})", vtu.string(), c, poly.size(), n));
    double mx = 0, my = 0;
    for (const auto& q : poly) mx += q[0] / n, my += q[1] / n;
    std::sort(poly.begin(), poly.end(), [&](const auto& a, const auto& b) {
      return std::atan2(a[1] - my, a[0] - mx) < std::atan2(b[1] - my, b[0] - mx);
    });
    double a = 0, cx = 0, cy = 0;
    for (int k = 0; k < n; ++k) {
      const auto& p = poly[k];
      const auto& q = poly[(k + 1) % n];
      // relative to the mean, for round-off (coordinates ~0.1 m, cells ~1e-4 m)
      const double px = p[0] - mx, py = p[1] - my, qx = q[0] - mx, qy = q[1] - my;
      const double cr = px * qy - qx * py;
      a += cr;
      cx += (px + qx) * cr;
      cy += (py + qy) * cr;
    }
    a *= 0.5;
    s.x.push_back(mx + cx / (6 * a));
    s.y.push_back(my + cy / (6 * a));
    s.weight.push_back(a);
  }
  vtkCellData* cd = g->GetCellData();
  s.fields["velocity"] = copy_field(array_or_throw(cd, "U", vtu), 2);
  Field p = copy_field(array_or_throw(cd, "p", vtu), 1);
  for (double& v : p.values) v *= density;  // kinematic p / rho -> Pa
  s.fields["pressure"] = std::move(p);
  s.fields["shear_stress"] = copy_field(array_or_throw(cd, "shear_stress", vtu), 1);
  if (cd->GetArray("UMean")) s.fields["mean_velocity"] = copy_field(cd->GetArray("UMean"), 2);
  if (cd->GetArray("pMean")) {
    Field pm = copy_field(cd->GetArray("pMean"), 1);
    for (double& v : pm.values) v *= density;
    s.fields["mean_pressure"] = std::move(pm);
  }
  if (cd->GetArray("mean_shear_stress")) s.fields["mean_shear_stress"] = copy_field(cd->GetArray("mean_shear_stress"), 1);
  return s;
}

Samples read_foam_patch(const fs::path& vtp, double density) {
  const auto r = read_vtp(vtp);
  vtkPolyData* poly = r->GetOutput();
  vtkDataArray* wss = array_or_throw(poly->GetCellData(), "wallShearStress", vtp);
  Samples s;
  Field tau{1, {}}, normal{2, {}};
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < poly->GetNumberOfCells(); ++c) {
    poly->GetCellPoints(c, ids);
    // The face spans the mesh's thickness in z: its x-y trace is the segment between
    // the extreme points; centre, length and normal (perpendicular to it) from them.
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300}, mean[2] = {0, 0};
    std::vector<std::array<double, 2>> pts;
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) {
      double p[3];
      poly->GetPoint(ids->GetId(k), p);
      pts.push_back({p[0], p[1]});
      mean[0] += p[0] / static_cast<double>(ids->GetNumberOfIds());
      mean[1] += p[1] / static_cast<double>(ids->GetNumberOfIds());
    }
    // the two most distant points of the trace
    double best = -1;
    for (const auto& a : pts)
      for (const auto& b : pts) {
        const double d = std::hypot(a[0] - b[0], a[1] - b[1]);
        if (d > best) best = d, lo[0] = a[0], lo[1] = a[1], hi[0] = b[0], hi[1] = b[1];
      }
    if (!(best > 0))
      throw std::runtime_error(fmt::format("{}: face {} has no extent in the x-y plane", vtp.string(), c));
    s.x.push_back(mean[0]);
    s.y.push_back(mean[1]);
    s.weight.push_back(best);
    normal.values.push_back(-(hi[1] - lo[1]) / best);
    normal.values.push_back((hi[0] - lo[0]) / best);
    double w[3];
    wss->GetTuple(c, w);
    tau.values.push_back(density * std::hypot(w[0], w[1], w[2]));
  }
  s.fields["wall_shear_stress"] = std::move(tau);
  s.fields["normal"] = std::move(normal);
  return s;
}

}  // namespace dmhs::compare
