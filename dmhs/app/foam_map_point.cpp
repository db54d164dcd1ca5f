#include "foam_map_point.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "analysis/channel_reference.hpp"
#include "compare/comparison.hpp"
#include "compare/mesh_on_mesh.hpp"
#include "compare/readers.hpp"
#include "foam/foam_case.hpp"
#include "io/atomic_file.hpp"
#include "run/finished_run.hpp"
#include "scene/scene_error.hpp"

namespace dmhs::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// Kind of a failed run's cause, from run_case's message (foam_case.cpp check_log).
std::string cause_tag(const std::string& cause) {
  if (cause.find("NaN") != std::string::npos) return "NaN";
  if (cause.find("floating-point") != std::string::npos) return "floating-point exception";
  if (cause.find("residual") != std::string::npos) return "diverging residuals";
  if (cause.find("crashed") != std::string::npos) return "crash";
  return "other";
}

/// Relative L2 error of u_x against the scene's exact channel solution at time t,
/// area-weighted over the cells (the particle side's definition, run_scene.cpp):
///   sqrt(sum A (u - u_exact)^2 / sum A u_exact^2).
double profile_error(const compare::Samples& cells, const ChannelReference& ref, double t) {
  const compare::Field& u = cells.field("velocity");
  double num = 0, den = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const double exact = ref.velocity(cells.y[i], t);
    num += cells.weight[i] * (u.at(i, 0) - exact) * (u.at(i, 0) - exact);
    den += cells.weight[i] * exact * exact;
  }
  return den > 0 ? std::sqrt(num / den) : 0.0;
}

void fill(stability::MapPoint& p, const json& j) {
  p.outcome = j.value("outcome", "");
  p.mode = j.value("mode", "");
  p.cause_tag = j.value("cause", "");
  p.detail = j.value("detail", "");
  p.error = j.value("error", -1.0);
  p.courant_max = j.value("courant_max", -1.0);
  p.wall_s = j.value("wall_time_s", 0.0);
  p.simulated_s = j.value("simulated_time_s", 0.0);
  p.particles = j.value("cells", 0LL);
  p.h = j.value("h_m", 0.0);
  p.cost = j.value("cost", 0.0);
}

}  // namespace

void run_foam_map_point(const ResolvedScene& rs, const fs::path& dir, stability::MapPoint& p, bool exact_error) {
  const auto& s = rs.scene;
  const auto ref = channel_reference(rs);
  if (exact_error && (s.geometry != GeometryKind::channel || !ref || s.reference.times.empty()))
    throw SceneError(fmt::format("stability: OpenFOAM map point {}: measured against the exact channel solution at "
                                 "reference.times, so the scene must be a channel with one (see `dmhs check`)",
                                 p.name));
  const std::string resolved = resolved_scene_toml(rs);
  if (fs::exists(dir / "point.json") && read_text_file(dir / "scene.resolved.toml") == resolved) {
    fill(p, json::parse(read_text_file(dir / "point.json")));
    p.reused = true;
    return;
  }
  if (fs::exists(dir)) fs::remove_all(dir);
  const auto start = std::chrono::steady_clock::now();
  foam::GenerateOptions g;
  g.out = dir;
  const json info = foam::generate_case(rs, g);
  const json status = foam::run_case({dir, 1, false, 0.0});
  json j;
  j["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  j["courant_max"] = status.value("max_courant", -1.0);
  j["cells"] = info.value("cells", 0LL);
  j["simulated_time_s"] = info.value("end_time_s", 0.0);
  j["h_m"] = info["cell_size_m"].value("core", 0.0);
  j["cost"] = static_cast<double>(status.value("time_steps", 0LL)) * info.value("cells", 0.0);  // cell-steps
  if (status.value("status", "") != "ok") {
    const std::string cause = status.value("cause", "unknown");
    j["outcome"] = "failed";
    j["mode"] = "diverged";
    j["cause"] = cause_tag(cause);
    j["detail"] = cause;
  } else if (!exact_error) {
    j["outcome"] = "ran";  // its error is measured by the map against its reference case
  } else {
    // The largest error over the scene's reference times, each at the written time
    // nearest to it (the scene's snapshots should fall on them).
    const auto series = compare::read_foam_series(dir);
    double worst = 0, worst_gap = 0;
    for (double tr : s.reference.times) {
      const auto near = std::min_element(series.begin(), series.end(), [&](const auto& a, const auto& b) {
        return std::abs(a.time - tr) < std::abs(b.time - tr);
      });
      worst = std::max(worst, profile_error(compare::read_foam_cells(near->file, s.fluid.density), *ref, near->time));
      worst_gap = std::max(worst_gap, std::abs(near->time - tr));
    }
    j["outcome"] = "ran";
    j["error"] = worst;
    j["detail"] = fmt::format("u_x against {} at the written times nearest to reference.times (at most {:.3g} s "
                              "apart)",
                              ref->name, worst_gap);
  }
  write_text_atomic(dir / "scene.resolved.toml", resolved);
  write_text_atomic(dir / "point.json", j.dump(2) + "\n");
  fill(p, j);
}

double mesh_map_point_error(const fs::path& point_dir, bool foam_point, const fs::path& reference_dir, double t0,
                            double t1) {
  if (foam_point) return compare::compare_mesh_on_mesh(point_dir, reference_dir, t0, t1).speed.rel_l2;
  compare::CompareOptions o;
  o.particles = point_dir;
  o.mesh = reference_dir;
  o.out = point_dir / "comparison";
  o.mode = compare::CompareOptions::Mode::window;
  o.t0 = t0;
  o.t1 = t1;
  o.method = compare::Method::mls;
  o.overwrite = true;
  const json j = compare::run_comparison(o);
  return j.at("errors").at("fluid").at("velocity_magnitude").at("rel_l2").get<double>();
}

}  // namespace dmhs::app
