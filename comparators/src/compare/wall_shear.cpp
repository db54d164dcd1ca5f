#include "compare/wall_shear.hpp"

#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStaticPointLocator.h>

#include <cmath>
#include <tuple>
#include <limits>

#include "compare/metrics.hpp"
#include "compare/readers.hpp"

namespace dmhs::compare {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// Flip each face normal to point into the fluid: towards the nearest cell centroid.
void orient_into_fluid(Samples& faces, const Samples& cells) {
  vtkNew<vtkPoints> pts;
  for (std::size_t i = 0; i < cells.size(); ++i) pts->InsertNextPoint(cells.x[i], cells.y[i], 0.0);
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  vtkNew<vtkStaticPointLocator> loc;
  loc->SetDataSet(poly);
  loc->BuildLocator();
  Field& n = faces.fields.at("normal");
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const double at[3] = {faces.x[f], faces.y[f], 0.0};
    const auto c = static_cast<std::size_t>(loc->FindClosestPoint(at));
    if ((cells.x[c] - faces.x[f]) * n.values[2 * f] + (cells.y[c] - faces.y[f]) * n.values[2 * f + 1] < 0) {
      n.values[2 * f] = -n.values[2 * f];
      n.values[2 * f + 1] = -n.values[2 * f + 1];
    }
  }
}

// Largest finite value among the faces with side * y > 0, and where it is.
json peak(const std::vector<double>& v, const Samples& faces, double side) {
  std::size_t k = faces.size();
  for (std::size_t i = 0; i < v.size(); ++i)
    if (side * faces.y[i] > 0 && !std::isnan(v[i]) && (k == faces.size() || v[i] > v[k])) k = i;
  if (k == faces.size()) return nullptr;
  return {{"value_pa", v[k]}, {"at_m", {faces.x[k], faces.y[k]}}};
}

// The wall shear stress averaged over the faces within `width`/2 of each face
// (length-weighted, same side of the axis): the peaks of a field that is singular at
// the corners (the leaflet's root face is a forward-facing step, the downstream
// junction a re-entrant corner) are resolution-dependent; averaged over a fixed
// length they converge.
std::vector<double> filtered(const std::vector<double>& v, const Samples& faces, double width) {
  std::vector<double> out(v.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < v.size(); ++i) {
    double s = 0, w = 0;
    bool all = true;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (faces.y[i] * faces.y[k] <= 0 || std::hypot(faces.x[i] - faces.x[k], faces.y[i] - faces.y[k]) > 0.5 * width)
        continue;
      if (std::isnan(v[k])) all = false;
      s += faces.weight[k] * v[k];
      w += faces.weight[k];
    }
    if (all && w > 0) out[i] = s / w;
  }
  return out;
}

}  // namespace

json wall_shear_comparison(const std::vector<fs::path>& mesh_vtus, double density, const Samples& cells,
                           const std::vector<Samples>& particle_samples, const InterpolationOptions& base,
                           double filter_width) {
  json out = json::object();
  for (const char* patch : {"walls", "leaflets"}) {
    Samples faces;
    std::vector<double> mesh_sum;
    int n_mesh = 0;
    for (const auto& vtu : mesh_vtus) {
      const fs::path f = vtu.parent_path() / "boundary" / (std::string(patch) + ".vtp");
      if (!fs::exists(f)) continue;
      Samples s = read_foam_patch(f, density);
      if (n_mesh == 0) {
        faces = s;
        mesh_sum.assign(s.size(), 0.0);
      }
      for (std::size_t i = 0; i < s.size(); ++i) mesh_sum[i] += s.field("wall_shear_stress").values[i];
      ++n_mesh;
    }
    if (n_mesh == 0) {
      out[patch] = {{"note", "no boundary patch file in the mesh samples"}};
      continue;
    }
    for (double& v : mesh_sum) v /= n_mesh;
    orient_into_fluid(faces, cells);
    InterpolationOptions o = base;
    o.method = Method::mls;
    o.fluid_nx = component(faces.field("normal"), 0);
    o.fluid_ny = component(faces.field("normal"), 1);
    std::vector<double> part(faces.size(), 0.0);
    std::vector<char> covered(faces.size(), 1);
    for (const Samples& p : particle_samples) {
      const auto r = interpolate(p, faces.x, faces.y, {"shear_stress"}, o);
      for (std::size_t i = 0; i < faces.size(); ++i) {
        covered[i] = covered[i] && r.covered[i];
        part[i] += r.covered[i] ? r.fields.at("shear_stress").values[i] : 0.0;
      }
    }
    std::size_t n_cov = 0;
    for (std::size_t i = 0; i < faces.size(); ++i) {
      part[i] = covered[i] ? part[i] / static_cast<double>(particle_samples.size())
                           : std::numeric_limits<double>::quiet_NaN();
      n_cov += covered[i];
    }
    const auto e = error_norms(part, mesh_sum, faces.weight, std::vector<char>(faces.size(), 1), faces.x, faces.y);
    json j{{"faces", faces.size()},
           {"faces_covered", n_cov},
           {"mesh_samples", n_mesh},
           {"errors", to_json(e, "Pa")}};
    // Peaks on each side of the axis (upper and lower wall or leaflet): the flow is
    // symmetric on average, so one global peak could pick either side.
    // Raw peaks, and peaks of the field averaged over `filter_width` along the boundary.
    const auto part_f = filtered(part, faces, filter_width), mesh_f = filtered(mesh_sum, faces, filter_width);
    for (const auto& [name, side] : {std::pair<const char*, double>{"upper", 1.0}, {"lower", -1.0}}) {
      json q = json::object();
      for (const auto& [kind, a, b] : {std::tuple<const char*, const std::vector<double>*, const std::vector<double>*>{
                                           "raw", &part, &mesh_sum},
                                       {"filtered", &part_f, &mesh_f}}) {
        json pk_p = peak(*a, faces, side), pk_m = peak(*b, faces, side);
        json r{{"particle_peak", pk_p}, {"mesh_peak", pk_m}};
        if (!pk_p.is_null() && !pk_m.is_null()) {
          const double vp = pk_p["value_pa"], vm = pk_m["value_pa"];
          r["peak_rel_difference"] = (vp - vm) / vm;
          r["peak_distance_m"] = std::hypot(pk_p["at_m"][0].get<double>() - pk_m["at_m"][0].get<double>(),
                                            pk_p["at_m"][1].get<double>() - pk_m["at_m"][1].get<double>());
        }
        q[kind] = r;
      }
      j[name] = q;
    }
    j["filter_width_m"] = filter_width;
    out[patch] = j;
  }
  return out;
}

}  // namespace dmhs::compare
