#include "io/vtk_snapshot.hpp"

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkCellData.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <stdexcept>

#include "io/atomic_file.hpp"

namespace dmhs {

namespace {
// A VTK array over the particle set's own storage, not a copy (the writer only reads
// it; save = 1: VTK never frees it). Saves the copy's memory at every snapshot.
template <class VtkArray, class T>
vtkNew<VtkArray> borrowed(const char* name, const std::vector<T>& v) {
  static_assert(sizeof(T) == sizeof(typename VtkArray::ValueType));
  vtkNew<VtkArray> a;
  a->SetName(name);
  a->SetArray(reinterpret_cast<typename VtkArray::ValueType*>(const_cast<T*>(v.data())),
              static_cast<vtkIdType>(v.size()), 1);
  return a;
}

// Add each field as a point array (2-component fields become 3-vectors with z = 0).
void add_point_fields(vtkPolyData* poly, const std::vector<PointField>& fields) {
  const vtkIdType n = poly->GetNumberOfPoints();
  for (const auto& f : fields) {
    if (f.values.size() != static_cast<std::size_t>(n) * static_cast<std::size_t>(f.components))
      throw std::invalid_argument(fmt::format("point field '{}' has {} values for {} points", f.name, f.values.size(), n));
    vtkNew<vtkDoubleArray> a;
    a->SetName(f.name.c_str());
    const int nc = f.components == 2 ? 3 : f.components;
    a->SetNumberOfComponents(nc);
    a->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i)
      for (int c = 0; c < nc; ++c)
        a->SetComponent(i, c, c < f.components ? f.values[static_cast<std::size_t>(i * f.components + c)] : 0.0);
    poly->GetPointData()->AddArray(a);
  }
}

void write_poly_atomic(const std::filesystem::path& path, vtkPolyData* poly) {
  const auto tmp = temporary_path_for(path);
  vtkNew<vtkXMLPolyDataWriter> w;
  w->SetFileName(tmp.string().c_str());
  w->SetInputData(poly);
  w->SetDataModeToAppended();
  w->SetCompressorTypeToZLib();
  if (w->Write() != 1) {
    std::filesystem::remove(tmp);
    throw std::runtime_error(fmt::format("VTK writer failed on {}", path.string()));
  }
  commit_file(tmp, path);
}

}  // namespace

void write_particles_vtp(const std::filesystem::path& path, const ParticleSet& ps, double time,
                         const std::vector<PointField>& extra) {
  const auto n = static_cast<vtkIdType>(ps.size());
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(n);
  vtkNew<vtkCellArray> verts;
  for (vtkIdType i = 0; i < n; ++i) {
    pts->SetPoint(i, ps.x[static_cast<std::size_t>(i)], ps.y[static_cast<std::size_t>(i)], 0.0);
    verts->InsertNextCell(1, &i);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  poly->SetVerts(verts);
  vtkNew<vtkDoubleArray> vel;
  vel->SetName("velocity");
  vel->SetNumberOfComponents(3);
  vel->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; ++i)
    vel->SetTuple3(i, ps.vx[static_cast<std::size_t>(i)], ps.vy[static_cast<std::size_t>(i)], 0.0);
  auto* pd = poly->GetPointData();
  pd->AddArray(vel);
  pd->AddArray(borrowed<vtkDoubleArray>("density", ps.rho));
  pd->AddArray(borrowed<vtkDoubleArray>("pressure", ps.p));
  pd->AddArray(borrowed<vtkDoubleArray>("mass", ps.m));
  pd->AddArray(borrowed<vtkUnsignedCharArray>("phase", ps.phase));  // Phase is one byte (fluid 0, wall 1)
  pd->AddArray(borrowed<vtkIntArray>("id", ps.id));
  add_point_fields(poly, extra);
  vtkNew<vtkDoubleArray> t;
  t->SetName("TimeValue");
  t->InsertNextValue(time);
  poly->GetFieldData()->AddArray(t);

  write_poly_atomic(path, poly);
}


void keep_snapshot_fields(const ParticleSet& ps, ParticleSet& kept) {
  kept.x = ps.x;
  kept.y = ps.y;
  kept.vx = ps.vx;
  kept.vy = ps.vy;
  kept.rho = ps.rho;
  kept.p = ps.p;
  kept.m = ps.m;
  kept.phase = ps.phase;
  kept.id = ps.id;
}

void write_points_vtp(const std::filesystem::path& path, const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<PointField>& fields, double time) {
  const auto n = static_cast<vtkIdType>(x.size());
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(n);
  vtkNew<vtkCellArray> verts;
  for (vtkIdType i = 0; i < n; ++i) {
    pts->SetPoint(i, x[static_cast<std::size_t>(i)], y[static_cast<std::size_t>(i)], 0.0);
    verts->InsertNextCell(1, &i);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  poly->SetVerts(verts);
  add_point_fields(poly, fields);
  vtkNew<vtkDoubleArray> t;
  t->SetName("TimeValue");
  t->InsertNextValue(time);
  poly->GetFieldData()->AddArray(t);
  write_poly_atomic(path, poly);
}

void write_polylines_vtp(const std::filesystem::path& path,
                         const std::vector<std::vector<std::pair<double, double>>>& lines,
                         const std::vector<bool>& closed) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkIntArray> curve;
  curve->SetName("curve");
  for (std::size_t c = 0; c < lines.size(); ++c) {
    std::vector<vtkIdType> ids;
    for (const auto& [px, py] : lines[c]) ids.push_back(pts->InsertNextPoint(px, py, 0.0));
    if (c < closed.size() && closed[c] && !ids.empty()) ids.push_back(ids.front());
    cells->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    curve->InsertNextValue(static_cast<int>(c));
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  poly->SetLines(cells);
  poly->GetCellData()->AddArray(curve);
  write_poly_atomic(path, poly);
}

ParticleSet read_particles_vtp(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error(fmt::format("{}: no such file", path.string()));
  vtkNew<vtkXMLPolyDataReader> r;
  r->SetFileName(path.string().c_str());
  r->Update();
  vtkPolyData* poly = r->GetOutput();
  if (!poly || !poly->GetPoints()) throw std::runtime_error(fmt::format("{}: not a particle snapshot", path.string()));
  const auto n = static_cast<std::size_t>(poly->GetNumberOfPoints());
  ParticleSet ps;
  ps.resize(n);
  auto* pd = poly->GetPointData();
  auto need = [&](const char* name) {
    auto* a = pd->GetArray(name);
    if (!a) throw std::runtime_error(fmt::format("{}: missing point array '{}'", path.string(), name));
    return a;
  };
  auto *vel = need("velocity"), *rho = need("density"), *p = need("pressure"), *ph = need("phase"), *id = need("id");
  auto* mass = pd->GetArray("mass");  // optional (0 when absent)
  for (std::size_t i = 0; i < n; ++i) {
    double xyz[3];
    poly->GetPoint(static_cast<vtkIdType>(i), xyz);
    const auto k = static_cast<vtkIdType>(i);
    ps.x[i] = xyz[0];
    ps.y[i] = xyz[1];
    ps.vx[i] = vel->GetComponent(k, 0);
    ps.vy[i] = vel->GetComponent(k, 1);
    ps.rho[i] = rho->GetComponent(k, 0);
    ps.p[i] = p->GetComponent(k, 0);
    ps.phase[i] = static_cast<Phase>(static_cast<int>(ph->GetComponent(k, 0)));
    ps.id[i] = static_cast<std::int32_t>(id->GetComponent(k, 0));
    ps.m[i] = mass ? mass->GetComponent(k, 0) : 0.0;
  }
  return ps;
}

void PvdSeries::add(double time, const std::string& relative_file) {
  entries_.emplace_back(time, relative_file);
  write();
}

void PvdSeries::write() const {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n";
  for (const auto& [t, f] : entries_)
    s += fmt::format("    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, f);
  s += "  </Collection>\n</VTKFile>\n";
  write_text_atomic(path_, s);
}

}  // namespace dmhs
