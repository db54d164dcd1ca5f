#include "compare/wall_shear.hpp"

#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStaticPointLocator.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <limits>

#include "compare/metrics.hpp"
#include "compare/readers.hpp"

namespace dmhs::compare {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// A point locator over the samples' positions (z = 0); it keeps its data set alive.
struct Locator {
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkStaticPointLocator> loc;
  explicit Locator(const Samples& s) {
    vtkNew<vtkPoints> pts;
    for (std::size_t i = 0; i < s.size(); ++i) pts->InsertNextPoint(s.x[i], s.y[i], 0.0);
    poly->SetPoints(pts);
    loc->SetDataSet(poly);
    loc->BuildLocator();
  }
  vtkStaticPointLocator* operator->() { return loc.GetPointer(); }
};

// Faces i and k lie in one window of `width` along the boundary: the same side of the
// axis y = 0 and centres within width/2.
bool in_window(const Samples& faces, std::size_t i, std::size_t k, double width) {
  return faces.y[i] * faces.y[k] > 0 &&
         std::hypot(faces.x[i] - faces.x[k], faces.y[i] - faces.y[k]) <= 0.5 * width;
}

// Flip each face normal to point into the fluid: towards the nearest cell centroid.
void orient_into_fluid(Samples& faces, const Samples& cells) {
  Locator loc(cells);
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
      if (!in_window(faces, i, k, width)) continue;
      if (std::isnan(v[k])) all = false;
      s += faces.weight[k] * v[k];
      w += faces.weight[k];
    }
    if (all && w > 0) out[i] = s / w;
  }
  return out;
}

// One patch's peaks on each side of the axis, of a particle and a mesh field on its faces.
json peaks_by_side(const std::vector<double>& part, const std::vector<double>& mesh, const Samples& faces,
                   double side) {
  json pk_p = peak(part, faces, side), pk_m = peak(mesh, faces, side);
  json r{{"particle_peak", pk_p}, {"mesh_peak", pk_m}};
  if (!pk_p.is_null() && !pk_m.is_null()) {
    const double vp = pk_p["value_pa"], vm = pk_m["value_pa"];
    r["peak_rel_difference"] = (vp - vm) / vm;
    r["peak_distance_m"] = std::hypot(pk_p["at_m"][0].get<double>() - pk_m["at_m"][0].get<double>(),
                                      pk_p["at_m"][1].get<double>() - pk_m["at_m"][1].get<double>());
  }
  return r;
}

}  // namespace

FaceTraction traction_on_faces(const Samples& faces, const std::vector<Samples>& particle_samples, double spread) {
  FaceTraction t;
  for (const Samples& p : particle_samples)
    if (!p.fields.count("wall_viscous_force")) return t;
  Locator loc(faces);
  const Field& n = faces.field("normal");
  t.force.assign(faces.size(), 0.0);
  t.hits.assign(faces.size(), 0);
  vtkNew<vtkIdList> near;
  std::vector<double> w;
  for (const Samples& p : particle_samples) {
    const Field& f = p.field("wall_viscous_force");
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double fx = f.at(i, 0), fy = f.at(i, 1);
      if (fx == 0.0 && fy == 0.0) continue;  // no wall particle within its support
      const double at[3] = {p.x[i], p.y[i], 0.0};
      const auto k0 = static_cast<std::size_t>(loc->FindClosestPoint(at));
      const double c[3] = {faces.x[k0], faces.y[k0], 0.0};
      loc->FindPointsWithinRadius(spread, c, near);
      w.assign(static_cast<std::size_t>(near->GetNumberOfIds()), 0.0);
      double sw = 0;
      for (vtkIdType q = 0; q < near->GetNumberOfIds(); ++q) {
        const auto k = static_cast<std::size_t>(near->GetId(q));
        const double d = std::hypot(faces.x[k] - c[0], faces.y[k] - c[1]);
        w[static_cast<std::size_t>(q)] = std::max(0.0, 1.0 - d / spread) * faces.weight[k];
        sw += w[static_cast<std::size_t>(q)];
      }
      if (!(sw > 0)) {  // (spread below the face size: the nearest face takes it all)
        near->Reset();
        near->InsertNextId(static_cast<vtkIdType>(k0));
        w.assign(1, 1.0);
        sw = 1.0;
      }
      for (vtkIdType q = 0; q < near->GetNumberOfIds(); ++q) {
        const auto k = static_cast<std::size_t>(near->GetId(q));
        const double share = w[static_cast<std::size_t>(q)] / sw / static_cast<double>(particle_samples.size());
        t.force[k] -= share * (fx * n.at(k, 1) - fy * n.at(k, 0));
      }
      ++t.hits[k0];
    }
  }
  return t;
}

std::vector<double> windowed_traction(const std::vector<double>& force, const std::vector<int>& hits,
                                      const Samples& faces, double width) {
  std::vector<double> out(force.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < force.size(); ++i) {
    double s = 0, w = 0;
    int h = 0;
    for (std::size_t k = 0; k < force.size(); ++k) {
      if (!in_window(faces, i, k, width)) continue;
      s += force[k];
      w += faces.weight[k];
      h += hits[k];
    }
    if (h > 0 && w > 0) out[i] = std::abs(s) / w;
  }
  return out;
}

json wall_shear_comparison(const std::vector<fs::path>& mesh_vtus, double density, const Samples& cells,
                           const std::vector<Samples>& particle_samples, const InterpolationOptions& base,
                           double filter_width, double spread, Samples* boundary) {
  json out = json::object();
  // Each patch's faces (oriented into the fluid) and the mesh's wall shear stress
  // averaged over the mesh samples.
  struct Patch {
    const char* name;
    Samples faces;
    std::vector<double> mesh;
    int samples = 0;
  };
  std::vector<Patch> patches;
  for (const char* name : {"walls", "leaflets"}) {
    Patch pt{name, {}, {}, 0};
    for (const auto& vtu : mesh_vtus) {
      const fs::path f = vtu.parent_path() / "boundary" / (std::string(name) + ".vtp");
      if (!fs::exists(f)) continue;
      Samples s = read_foam_patch(f, density);
      if (pt.samples == 0) {
        pt.faces = s;
        pt.mesh.assign(s.size(), 0.0);
      }
      for (std::size_t i = 0; i < s.size(); ++i) pt.mesh[i] += s.field("wall_shear_stress").values[i];
      ++pt.samples;
    }
    if (pt.samples == 0) {
      out[name] = {{"note", "no boundary patch file in the mesh samples"}};
      continue;
    }
    for (double& v : pt.mesh) v /= pt.samples;
    orient_into_fluid(pt.faces, cells);
    patches.push_back(std::move(pt));
  }
  // The traction route needs all patches' faces at once (nearest face over all).
  Samples all;
  Field all_n{2, {}};
  for (const Patch& pt : patches) {
    all.x.insert(all.x.end(), pt.faces.x.begin(), pt.faces.x.end());
    all.y.insert(all.y.end(), pt.faces.y.begin(), pt.faces.y.end());
    all.weight.insert(all.weight.end(), pt.faces.weight.begin(), pt.faces.weight.end());
    const auto& v = pt.faces.field("normal").values;
    all_n.values.insert(all_n.values.end(), v.begin(), v.end());
  }
  all.fields["normal"] = std::move(all_n);
  const FaceTraction traction = traction_on_faces(all, particle_samples, spread);

  if (boundary) {
    *boundary = Samples{};
    boundary->x = all.x;
    boundary->y = all.y;
    boundary->weight = all.weight;
    boundary->fields["normal"] = all.fields.at("normal");
  }
  auto append = [&](const char* field, const std::vector<double>& v) {
    if (!boundary) return;
    auto& f = boundary->fields[field].values;
    f.insert(f.end(), v.begin(), v.end());
  };
  std::size_t offset = 0;
  for (const Patch& pt : patches) {
    const Samples& faces = pt.faces;
    const std::vector<double>& mesh_sum = pt.mesh;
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
           {"mesh_samples", pt.samples},
           {"errors", to_json(e, "Pa")}};
    // Peaks on each side of the axis (upper and lower wall or leaflet): the flow is
    // symmetric on average, so one global peak could pick either side.
    // Raw peaks, and peaks of the field averaged over `filter_width` along the boundary;
    // with the snapshots' wall forces also the traction's, over the same width.
    const auto part_f = filtered(part, faces, filter_width), mesh_f = filtered(mesh_sum, faces, filter_width);
    std::vector<double> part_t;
    if (!traction.force.empty()) {
      const auto first = static_cast<std::ptrdiff_t>(offset), last = first + static_cast<std::ptrdiff_t>(faces.size());
      part_t = windowed_traction(std::vector<double>(traction.force.begin() + first, traction.force.begin() + last),
                                 std::vector<int>(traction.hits.begin() + first, traction.hits.begin() + last), faces,
                                 filter_width);
      const auto et = error_norms(part_t, mesh_f, faces.weight, std::vector<char>(faces.size(), 1), faces.x, faces.y);
      j["traction_errors"] = to_json(et, "Pa");
    }
    for (const auto& [name, side] : {std::pair<const char*, double>{"upper", 1.0}, {"lower", -1.0}}) {
      json q = json::object();
      q["raw"] = peaks_by_side(part, mesh_sum, faces, side);
      q["filtered"] = peaks_by_side(part_f, mesh_f, faces, side);
      if (!part_t.empty()) q["traction"] = peaks_by_side(part_t, mesh_f, faces, side);
      j[name] = q;
    }
    j["filter_width_m"] = filter_width;
    out[pt.name] = j;
    append("patch", std::vector<double>(faces.size(), std::string(pt.name) == "walls" ? 0.0 : 1.0));
    append("mesh", mesh_sum);
    append("mesh_filtered", mesh_f);
    append("particle_mls", part);
    append("particle_mls_filtered", part_f);
    if (!part_t.empty()) append("particle_traction", part_t);
    offset += faces.size();
  }
  return out;
}

}  // namespace dmhs::compare
