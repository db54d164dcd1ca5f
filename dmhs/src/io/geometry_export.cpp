#include "io/geometry_export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "geometry/domain_shape.hpp"
#include "io/atomic_file.hpp"
#include "io/vtk_snapshot.hpp"
#include "particles/initial_particles.hpp"

namespace dmhs {

namespace {

std::vector<BoundaryCurve> curves_of(const DomainShape& shape, double spacing) {
  if (shape.valve()) return shape.valve()->boundary_curves(spacing);
  const double Z = shape.half_width(), L = shape.length();
  return {BoundaryCurve{"lower_wall", {{0.0, -Z}, {L, -Z}}, false},
          BoundaryCurve{"upper_wall", {{0.0, Z}, {L, Z}}, false}};
}

/// SVG picture, 1 px = scale m; y flipped so that +y is up.
std::string setup_svg(const ParticleSet& ps, const std::vector<BoundaryCurve>& curves, double length, double dx) {
  double ymax = 0;
  for (double y : ps.y) ymax = std::max(ymax, std::abs(y));
  ymax += dx;
  const double width_px = 1600.0, scale = width_px / length, height_px = 2 * ymax * scale;
  auto X = [&](double x) { return x * scale; };
  auto Y = [&](double y) { return (ymax - y) * scale; };
  std::string o = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"0 0 {:.1f} {:.1f}\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      width_px, height_px, width_px, height_px);
  const double r = std::max(0.4, 0.4 * dx * scale);
  const char* colour[3] = {"#2f6fd0", "#808080", "#d03030"};  // fluid, wall, leaflet
  for (int kind = 0; kind < 3; ++kind) {
    o += fmt::format("<g fill=\"{}\">\n", colour[kind]);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const int k = ps.phase[i] == Phase::fluid ? 0 : ps.face(i) != 0.0 ? 2 : 1;
      if (k == kind) o += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\"/>\n", X(ps.x[i]), Y(ps.y[i]), r);
    }
    o += "</g>\n";
  }
  for (const auto& c : curves) {
    o += "<polyline fill=\"none\" stroke=\"black\" stroke-width=\"1\" points=\"";
    for (const auto& p : c.points) o += fmt::format("{:.2f},{:.2f} ", X(p.x), Y(p.y));
    if (c.closed && !c.points.empty()) o += fmt::format("{:.2f},{:.2f}", X(c.points[0].x), Y(c.points[0].y));
    o += "\"/>\n";
  }
  o += fmt::format(
      "<text x=\"8\" y=\"18\" font-family=\"sans-serif\" font-size=\"14\">blue: fluid, grey: wall, red: leaflet "
      "particles; black: boundary curves; dx = {:.4g} m</text>\n</svg>\n",
      dx);
  return o;
}

}  // namespace

void export_geometry(const ResolvedScene& rs, const std::filesystem::path& dir) {
  const DomainShape shape(rs);
  const auto& d = rs.derived;
  // Curves sampled finely enough for a mesh generator at any resolution we run.
  const double spacing = std::min(d.dx, 2.0 * shape.half_width() / 200.0);
  const auto curves = curves_of(shape, spacing);
  InitialParticleReport report;
  const ParticleSet ps = make_initial_particles(rs, shape, [](double) { return 0.0; }, &report);

  std::filesystem::create_directories(dir);
  nlohmann::json j;
  j["scene"] = rs.scene.name;
  j["geometry"] = shape.valve() ? "valve" : "channel";
  j["length_m"] = shape.length();
  j["half_width_m"] = shape.half_width();
  j["sampling_spacing_m"] = spacing;
  if (const ValveGeometry* v = shape.valve()) {
    const auto& s = v->spec();
    j["valve"] = {{"chamber_radius_m", s.chamber_radius},
                  {"chamber_centre_m", {v->chamber_x(), 0.0}},
                  {"leaflet_length_m", s.leaflet_length},
                  {"leaflet_thickness_m", s.leaflet_thickness},
                  {"opening_angle_rad", s.opening_angle},
                  {"leaflet_roots_m", {{v->leaflet_root(0).x, v->leaflet_root(0).y}, {v->leaflet_root(1).x, v->leaflet_root(1).y}}},
                  {"leaflet_tips_m", {{v->leaflet_tip(0).x, v->leaflet_tip(0).y}, {v->leaflet_tip(1).x, v->leaflet_tip(1).y}}}};
  }
  std::vector<std::vector<std::pair<double, double>>> lines;
  std::vector<bool> closed;
  for (const auto& c : curves) {
    nlohmann::json pts = nlohmann::json::array();
    std::vector<std::pair<double, double>> line;
    for (const auto& p : c.points) {
      pts.push_back({p.x, p.y});
      line.emplace_back(p.x, p.y);
    }
    j["curves"].push_back({{"name", c.name}, {"closed", c.closed}, {"points", pts}});
    lines.push_back(std::move(line));
    closed.push_back(c.closed);
  }
  write_text_atomic(dir / "boundary_curves.json", j.dump(1) + "\n");
  write_polylines_vtp(dir / "boundary_curves.vtp", lines, closed);
  write_particles_vtp(dir / "setup_particles.vtp", ps, 0.0);
  write_text_atomic(dir / "setup.svg", setup_svg(ps, curves, shape.length(), d.dx));
  nlohmann::json r{{"dx_m", d.dx},
                   {"particles", {{"fluid", report.fluid}, {"wall", report.wall}, {"leaflet", report.leaflet}}},
                   {"relaxation_steps", d.relaxation_steps},
                   {"density_relaxation_steps", d.density_relaxation_steps},
                   {"max_density_deviation_near_curved_wall", report.worst_density_near_curved_wall}};
  write_text_atomic(dir / "setup.json", r.dump(2) + "\n");
}

}  // namespace dmhs
