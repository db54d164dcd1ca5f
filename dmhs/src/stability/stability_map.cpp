#include "stability/stability_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <toml++/toml.h>

#include "io/probe_table.hpp"
#include "particles/initial_particles.hpp"
#include "run/finished_run.hpp"
#include "run/run_scene.hpp"
#include "scene/resolved_scene.hpp"
#include "scene/scene_error.hpp"
#include "scene/scene_reader.hpp"

namespace dmhs::stability {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string str_key(const toml::table& t, const std::string& where, const char* key, bool required) {
  const auto v = t[key].value<std::string>();
  if (!v && required) throw SceneError(fmt::format("{}: {} must be a non-empty string", where, key));
  return v.value_or("");
}

MapAxis read_axis(const toml::table& map, const std::string& where, const char* which) {
  const toml::table* t = map[which].as_table();
  if (!t) throw SceneError(fmt::format("{}.{}: missing table [map.{}] with key, label and values", where, which, which));
  const std::string w = where + "." + which;
  MapAxis a;
  a.key = str_key(*t, w, "key", true);
  a.label = str_key(*t, w, "label", false);
  if (a.label.empty()) a.label = a.key;
  const toml::array* vals = (*t)["values"].as_array();
  if (!vals || vals->empty()) throw SceneError(fmt::format("{}.values: must be a non-empty array of numbers", w));
  a.integer = true;
  for (const auto& v : *vals) {
    if (!v.is_number()) throw SceneError(fmt::format("{}.values: must hold numbers only", w));
    a.integer = a.integer && v.is_integer();
    a.values.push_back(v.value<double>().value_or(0.0));
  }
  if (!std::is_sorted(a.values.begin(), a.values.end()) ||
      std::adjacent_find(a.values.begin(), a.values.end()) != a.values.end())
    throw SceneError(fmt::format("{}.values: must be strictly increasing", w));
  return a;
}

std::string value_text(const MapAxis& a, double v) {
  return a.integer ? fmt::format("{}", static_cast<long long>(std::llround(v))) : fmt::format("{:g}", v);
}

/// Last component of a key: "numerics.dt_factor" -> "dt_factor".
std::string short_key(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

/// RMS over the run of the two leaflet tips' distance from the reference run's, over
/// L: sqrt(mean_t (|r_u - r_u,ref|^2 + |r_l - r_l,ref|^2) / 2), with the reference
/// interpolated linearly in time onto the run's samples over the common time span.
double tip_distance(const ProbeTable& a, const ProbeTable& ref, double leaflet_length) {
  const auto ta = a.series("time_s"), tr = ref.series("time_s");
  const char* cols[4] = {"upper_tip_x_m", "upper_tip_y_m", "lower_tip_x_m", "lower_tip_y_m"};
  std::vector<std::vector<double>> ca, cr;
  for (const char* c : cols) {
    ca.push_back(a.series(c));
    cr.push_back(ref.series(c));
  }
  if (ta.size() < 2 || tr.size() < 2) throw std::runtime_error("leaflets.csv holds fewer than two samples");
  double sum = 0;
  int n = 0;
  std::size_t j = 0;
  for (std::size_t k = 0; k < ta.size(); ++k) {
    if (ta[k] < tr.front() || ta[k] > tr.back()) continue;
    while (j + 2 < tr.size() && tr[j + 1] < ta[k]) ++j;
    const double w = tr[j + 1] > tr[j] ? std::clamp((ta[k] - tr[j]) / (tr[j + 1] - tr[j]), 0.0, 1.0) : 0.0;
    double d2 = 0;
    for (int c = 0; c < 4; ++c) {
      const double r = (1 - w) * cr[c][j] + w * cr[c][j + 1];
      d2 += (ca[c][k] - r) * (ca[c][k] - r);
    }
    sum += 0.5 * d2;
    ++n;
  }
  if (n == 0) throw std::runtime_error("the run and its reference share no time span");
  return std::sqrt(sum / n) / leaflet_length;
}

/// Fills a point from a run's metrics.json.
void take_metrics(MapPoint& p, const json& m) {
  p.simulated_s = m.value("simulated_time_s", 0.0);
  p.wall_s = m.value("wall_time_s", 0.0);
  p.particles = m.contains("particles") ? m["particles"].value("total", 0LL) : 0;
  p.cost = m.value("particle_steps", 0.0);
  if (m.contains("leaflets")) p.chain_substeps = m["leaflets"].value("chain_substeps", 0);
  if (m.value("status", "") == "failed" && m.contains("failure")) {
    const json& f = m["failure"];
    p.outcome = "failed";
    p.mode = f.value("mode", "");
    p.cause_tag = f.value("cause_tag", "");
    p.detail = f.value("what", "") + " at " + f.value("when", "") + "; likely cause: " + f.value("likely_cause", "");
    p.failed_at_s = f.value("last_valid_time_s", -1.0);
  } else if (m.contains("reference") && m["reference"].contains("max_profile_rel_l2")) {
    p.error = m["reference"]["max_profile_rel_l2"].get<double>();
  }
}

/// Accuracy "mesh": each point that ran, against its map's reference OpenFOAM point
/// (every selected map has run by now), then classified.
void measure_against_meshes(const MapOptions& opt, const std::vector<const MapSpec*>& selected,
                            std::vector<MapPoint>& points) {
  // Whether each reference ran through, taken before any point is classified (a
  // reference is itself a point of a "mesh" map, whose outcome changes below).
  std::vector<std::ptrdiff_t> ref_of(selected.size(), -1);
  std::vector<char> ref_ran(selected.size(), 0);
  for (std::size_t k = 0; k < selected.size(); ++k) {
    const MapSpec* s = selected[k];
    if (s->accuracy != "mesh") continue;
    const auto ref = std::find_if(points.begin(), points.end(), [&](const MapPoint& q) {
      return q.map == s->reference_map && q.x == s->reference_x;
    });
    if (ref == points.end()) continue;
    ref_of[k] = ref - points.begin();
    ref_ran[k] = ref->outcome == "ran";
  }
  for (std::size_t k = 0; k < selected.size(); ++k) {
    const MapSpec* s = selected[k];
    if (s->accuracy != "mesh") continue;
    const MapPoint* ref = ref_of[k] < 0 ? nullptr : &points[static_cast<std::size_t>(ref_of[k])];
    for (MapPoint& p : points) {
      if (p.map != s->name || p.outcome != "ran") continue;
      if (&p == ref) {
        p.detail = "the reference case: the errors of this family are measured against it";
      } else if (!ref || !ref_ran[k]) {
        p.detail = fmt::format("error not measured: the reference case ({} at {:g}) did not run through",
                               s->reference_map, s->reference_x);
      } else {
        try {
          p.error = opt.mesh_error(opt.out / "runs" / s->name / p.name, s->solver == "openfoam",
                                   opt.out / "runs" / ref->map / ref->name, s->window_t0, s->window_t1);
        } catch (const std::exception& e) {
          p.detail = std::string("error not measured: ") + e.what();
        }
      }
      p.outcome = p.error < 0 ? "unmeasured" : p.error <= s->threshold ? "accurate" : "inaccurate";
    }
  }
}

}  // namespace

MapManifest read_map_manifest(const fs::path& file) {
  if (!fs::exists(file)) throw SceneError(fmt::format("stability: manifest {} not found", file.string()));
  toml::table root;
  try {
    root = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw SceneError(fmt::format("stability: {}: {}", file.string(), e.description()));
  }
  const toml::array* maps = root["map"].as_array();
  if (!maps || maps->empty()) throw SceneError(fmt::format("stability: {} has no [[map]] entries", file.string()));
  MapManifest m;
  std::set<std::string> names;
  for (std::size_t i = 0; i < maps->size(); ++i) {
    const toml::table* t = maps->get(i)->as_table();
    if (!t) throw SceneError(fmt::format("stability: map[{}] must be a table", i));
    MapSpec s;
    s.name = str_key(*t, fmt::format("map[{}]", i), "name", true);
    const std::string where = "map " + s.name;
    if (s.name.find_first_of("/ \\") != std::string::npos)
      throw SceneError(fmt::format("{}: name must not hold '/', '\\' or spaces", where));
    if (!names.insert(s.name).second) throw SceneError(fmt::format("{}: name given twice", where));
    s.title = str_key(*t, where, "title", false);
    s.note = str_key(*t, where, "note", false);
    s.scene = fs::absolute(file.parent_path() / str_key(*t, where, "scene", true));
    if (!fs::exists(s.scene)) throw SceneError(fmt::format("{}: scene {} not found", where, s.scene.string()));
    if (const toml::array* sets = (*t)["set"].as_array())
      for (const auto& v : *sets) {
        const auto str = v.value<std::string>();
        if (!str) throw SceneError(fmt::format("{}.set: must hold strings section.key=value", where));
        s.sets.push_back(*str);
      }
    s.x = read_axis(*t, where, "x");
    if ((*t)["y"]) s.y = read_axis(*t, where, "y");
    s.accuracy = str_key(*t, where, "accuracy", true);
    if (s.accuracy != "exact" && s.accuracy != "reference" && s.accuracy != "mesh")
      throw SceneError(fmt::format("{}.accuracy = \"{}\"; allowed \"exact\", \"reference\" or \"mesh\"", where,
                                   s.accuracy));
    if (s.accuracy == "mesh") {
      s.reference_map = str_key(*t, where, "reference", true);
      s.reference_x = (*t)["reference_x"].value<double>().value_or(std::numeric_limits<double>::quiet_NaN());
      const toml::array* w = (*t)["window"].as_array();
      if (!w || w->size() != 2 || !(*w)[0].is_number() || !(*w)[1].is_number())
        throw SceneError(fmt::format("{}.window: accuracy \"mesh\" needs window = [t0, t1] (the averaging window, s)",
                                     where));
      s.window_t0 = (*w)[0].value<double>().value_or(0.0);
      s.window_t1 = (*w)[1].value<double>().value_or(0.0);
      if (!(s.window_t0 >= 0) || !(s.window_t1 >= s.window_t0))
        throw SceneError(fmt::format("{}.window = [{:g}, {:g}]: allowed 0 <= t0 <= t1", where, s.window_t0,
                                     s.window_t1));
    }
    if (s.accuracy == "reference" && !s.y)
      throw SceneError(fmt::format("{}.accuracy = \"reference\" compares with the first y value: needs [map.y]", where));
    const auto th = (*t)["threshold"].value<double>();
    if (!th || !(*th > 0)) throw SceneError(fmt::format("{}.threshold: must be a number > 0 (the error limit)", where));
    s.threshold = *th;
    s.solver = (*t)["solver"].value<std::string>().value_or("dmhs");
    s.family = (*t)["family"].value<std::string>().value_or(s.name);
    s.beyond_limits = (*t)["beyond_limits"].value<bool>().value_or(true);
    if (s.solver != "dmhs" && s.solver != "openfoam")
      throw SceneError(fmt::format("{}.solver = \"{}\"; allowed \"dmhs\" or \"openfoam\"", where, s.solver));
    if (s.solver == "openfoam" && s.accuracy == "reference")
      throw SceneError(fmt::format("{}.accuracy: an OpenFOAM map is measured against the exact solution or a mesh "
                                   "level; allowed \"exact\" or \"mesh\"",
                                   where));
    m.maps.push_back(std::move(s));
  }
  // The reference of each "mesh" map: an OpenFOAM map of this manifest and one of its
  // x values (default the last).
  for (MapSpec& s : m.maps) {
    if (s.accuracy != "mesh") continue;
    const auto ref = std::find_if(m.maps.begin(), m.maps.end(), [&](const MapSpec& r) { return r.name == s.reference_map; });
    if (ref == m.maps.end() || ref->solver != "openfoam" || ref->y)
      throw SceneError(fmt::format("map {}.reference = \"{}\": must name a one-axis OpenFOAM map of this manifest",
                                   s.name, s.reference_map));
    if (std::isnan(s.reference_x)) s.reference_x = ref->x.values.back();
    if (std::find(ref->x.values.begin(), ref->x.values.end(), s.reference_x) == ref->x.values.end())
      throw SceneError(fmt::format("map {}.reference_x = {:g}: not an x value of map {}", s.name, s.reference_x,
                                   ref->name));
  }
  return m;
}

std::vector<MapPoint> run_maps(const MapOptions& opt, const MapManifest& m) {
  for (const std::string& name : opt.only)
    if (std::none_of(m.maps.begin(), m.maps.end(), [&](const MapSpec& s) { return s.name == name; }))
      throw SceneError(fmt::format("stability: --only {}: no such map in the manifest", name));
  std::vector<const MapSpec*> selected;
  for (const MapSpec& s : m.maps)
    if (opt.only.empty() || std::find(opt.only.begin(), opt.only.end(), s.name) != opt.only.end())
      selected.push_back(&s);
  for (const MapSpec* s : selected) {
    if (s->solver == "openfoam" && !opt.foam)
      throw SceneError(fmt::format("stability: map {} needs the OpenFOAM runner (run it with `dmhs stability`)", s->name));
    if (s->accuracy == "mesh" && !opt.mesh_error)
      throw SceneError(fmt::format("stability: map {} needs the comparator (run it with `dmhs sweep`)", s->name));
    if (s->accuracy == "mesh" &&
        std::none_of(selected.begin(), selected.end(), [&](const MapSpec* r) { return r->name == s->reference_map; }))
      throw SceneError(fmt::format("stability: map {} is measured against map {}: select that one too (--only)", s->name,
                                   s->reference_map));
  }
  std::size_t total = 0;
  for (const MapSpec* s : selected) total += s->x.values.size() * (s->y ? s->y->values.size() : 1);

  std::vector<MapPoint> points;
  std::size_t count = 0;
  for (const MapSpec* s : selected) {
    const std::size_t ny = s->y ? s->y->values.size() : 1;
    const std::size_t first = points.size();
    for (std::size_t iy = 0; iy < ny; ++iy)
      for (double xv : s->x.values) {
        MapPoint p;
        p.map = s->name;
        p.x = xv;
        std::vector<std::string> sets = s->sets;
        if (s->solver == "dmhs" && s->beyond_limits) sets.push_back("numerics.beyond_limits=true");
        sets.push_back(s->x.key + "=" + value_text(s->x, xv));
        p.name = short_key(s->x.key) + "-" + value_text(s->x, xv);
        if (s->y) {
          p.has_y = true;
          p.y = s->y->values[iy];
          sets.push_back(s->y->key + "=" + value_text(*s->y, p.y));
          p.name += "__" + short_key(s->y->key) + "-" + value_text(*s->y, p.y);
        }
        ++count;
        const fs::path dir = opt.out / "runs" / s->name / p.name;
        std::optional<ResolvedScene> rs;
        try {
          rs = with_counted_particles(resolve(read_scene_file(s->scene.string(), sets)));
        } catch (const SceneError& e) {
          p.outcome = "refused";
          p.detail = e.what();
        }
        if (rs && s->solver == "openfoam") {
          if (!opt.quiet) {
            fmt::print("stability: {}/{} {} {} (OpenFOAM) ...", count, total, s->name, p.name);
            std::fflush(stdout);
          }
          try {
            opt.foam(*rs, dir, p, s->accuracy == "exact");
          } catch (const SceneError&) {
            throw;  // the scene does not suit the map: bad input, stop
          } catch (const std::exception& e) {  // e.g. gmsh or checkMesh failed for this point
            p.outcome = "failed";
            p.mode = "set-up";
            p.cause_tag = "set-up";
            p.detail = e.what();
          }
        } else if (rs) {
          p.dt_over_limit = rs->derived.dt / rs->derived.dt_limit;
          p.h = rs->derived.dx;
          p.mach = rs->derived.u_max / rs->derived.sound_speed;
          if (auto done = finished_run_metrics(dir, *rs, {"ok", "failed"})) {
            p.reused = true;
            take_metrics(p, *done);
          } else {
            RunOptions ro;
            ro.out_dir = dir;
            ro.quiet = true;
            ro.threads = opt.threads;
            ro.resume = resumable_run(dir, *rs);
            if (!ro.resume && fs::exists(dir)) fs::remove_all(dir);
            if (!opt.quiet) {
              fmt::print("stability: {}/{} {} {} ...", count, total, s->name, p.name);
              std::fflush(stdout);
            }
            try {
              const RunResult r = run_scene(*rs, ro);
              take_metrics(p, r.metrics);
            } catch (const std::exception& e) {  // e.g. the particle set-up could not be built
              p.outcome = "failed";
              p.mode = "set-up";
              p.cause_tag = "set-up";
              p.detail = e.what();
            }
          }
          if (p.outcome.empty()) p.outcome = "ran";  // classified below, once every reference has run
        }
        if (!opt.quiet) {
          const std::string what = (p.outcome == "ran" ? std::string("ran through") : p.outcome) +
                                   (p.mode.empty() ? "" : " (" + p.mode + ")") + (p.reused ? ", reused" : "");
          if ((p.reused && s->solver == "dmhs") || !rs) fmt::print("stability: {}/{} {} {}: {}\n", count, total, s->name, p.name, what);
          else fmt::print(" {} ({:.0f} s)\n", what, p.wall_s);
        }
        points.push_back(std::move(p));
      }
    // Errors against the reference points, then the outcome of every point that ran.
    const double L = [&] {
      try {
        return resolve(read_scene_file(s->scene.string(), s->sets)).scene.valve.leaflet_length;
      } catch (const SceneError&) {
        return 0.0;
      }
    }();
    for (std::size_t k = first; k < points.size(); ++k) {
      MapPoint& p = points[k];
      if (p.outcome != "ran" || s->accuracy == "mesh") continue;  // mesh: below, once its reference has run
      if (s->accuracy == "reference") {
        const auto ref = std::find_if(points.begin() + static_cast<std::ptrdiff_t>(first), points.end(),
                                      [&](const MapPoint& q) { return q.x == p.x && q.y == s->y->values.front(); });
        if (ref != points.end() && ref->outcome != "failed" && ref->outcome != "refused" && L > 0) {
          const fs::path rd = opt.out / "runs" / s->name / ref->name, pd = opt.out / "runs" / s->name / p.name;
          try {
            p.error = tip_distance(read_probe_csv(pd / "leaflets.csv"), read_probe_csv(rd / "leaflets.csv"), L);
          } catch (const std::exception& e) {
            p.detail = std::string("error not measured: ") + e.what();
          }
        } else {
          p.detail = "error not measured: the reference point (first y value) did not run through";
        }
      }
      p.outcome = p.error < 0 ? "unmeasured" : p.error <= s->threshold ? "accurate" : "inaccurate";
    }
  }
  measure_against_meshes(opt, selected, points);
  return points;
}

json maps_json(const std::vector<MapPoint>& points, const MapManifest& m) {
  json out;
  out["outcomes"] = {{"accurate", "ran through, error <= threshold"},
                     {"inaccurate", "ran through, error > threshold"},
                     {"unmeasured", "ran through, error not measured (its reference failed, or it is the reference)"},
                     {"failed", "stopped by the stability guard (mode and likely cause from its diagnosis)"},
                     {"refused", "refused by the scene check before running"}};
  json maps = json::array();
  for (const MapSpec& s : m.maps) {
    json pts = json::array();
    std::map<std::string, int> counts, modes;
    for (const MapPoint& p : points) {
      if (p.map != s.name) continue;
      json j = {{"name", p.name},
                {"x", p.x},
                {"outcome", p.outcome},
                {"dt_over_limit", p.dt_over_limit},
                {"mach_design", p.mach},
                {"simulated_time_s", p.simulated_s},
                {"wall_time_s", p.wall_s},
                {"particles", p.particles},
                {"chain_substeps", p.chain_substeps},
                {"reused", p.reused}};
      if (p.has_y) j["y"] = p.y;
      if (p.error >= 0) j["error"] = p.error;
      if (!p.mode.empty()) j["mode"] = p.mode;
      if (!p.cause_tag.empty()) j["cause"] = p.cause_tag;
      if (p.failed_at_s >= 0) j["failed_at_s"] = p.failed_at_s;
      if (p.courant_max >= 0) j["courant_max"] = p.courant_max;
      if (p.h > 0) j["h_m"] = p.h;
      if (p.cost > 0) j["cost"] = p.cost;
      if (!p.detail.empty()) j["detail"] = p.detail;
      ++counts[p.outcome];
      if (!p.mode.empty()) ++modes[p.mode + " (" + p.cause_tag + ")"];
      pts.push_back(std::move(j));
    }
    if (pts.empty()) continue;
    // In words, row by row: runs of consecutive x values with the same outcome (and,
    // for failures, the same mode and cause), e.g. "accurate for dt_factor 0.25-1.25
    // (error <= 0.00081); failed for 1.5-2 (density blow-up: time step)".
    std::vector<std::string> rows;
    const std::vector<double> ys = s.y ? s.y->values : std::vector<double>{0.0};
    for (double yv : ys) {
      std::vector<const MapPoint*> row;
      for (const MapPoint& p : points)
        if (p.map == s.name && (!s.y || p.y == yv)) row.push_back(&p);
      const auto label = [](const MapPoint& p) {
        return p.outcome == "failed" ? fmt::format("failed ({}: {})", p.mode, p.cause_tag) : p.outcome;
      };
      std::vector<std::string> parts;
      for (std::size_t a = 0; a < row.size();) {
        std::size_t b = a;
        double worst = -1;
        while (b < row.size() && label(*row[b]) == label(*row[a])) worst = std::max(worst, row[b++]->error);
        const std::string range = b - a == 1 ? value_text(s.x, row[a]->x)
                                              : value_text(s.x, row[a]->x) + "-" + value_text(s.x, row[b - 1]->x);
        parts.push_back(fmt::format("{} for {}{}", label(*row[a]), range,
                                    worst >= 0 ? fmt::format(" (error <= {:.2g})", worst) : std::string()));
        a = b;
      }
      std::string line = s.y ? fmt::format("{} = {}: ", short_key(s.y->key), value_text(*s.y, yv)) : "";
      line += short_key(s.x.key) + ": ";
      for (std::size_t k = 0; k < parts.size(); ++k) line += (k ? "; " : "") + parts[k];
      rows.push_back(line);
    }
    maps.push_back({{"name", s.name},
                    {"title", s.title},
                    {"note", s.note},
                    {"scene", s.scene.filename().string()},
                    {"set", s.sets},
                    {"x", {{"key", s.x.key}, {"label", s.x.label}, {"values", s.x.values}}},
                    {"y", s.y ? json{{"key", s.y->key}, {"label", s.y->label}, {"values", s.y->values}} : json()},
                    {"accuracy", s.accuracy},
                    {"reference", s.accuracy == "mesh" ? json{{"map", s.reference_map},
                                                              {"x", s.reference_x},
                                                              {"window_s", {s.window_t0, s.window_t1}}}
                                                       : json()},
                    {"solver", s.solver},
                    {"family", s.family},
                    {"threshold", s.threshold},
                    {"counts", counts},
                    {"failure_modes", modes},
                    {"rows", rows},
                    {"points", pts}});
  }
  out["maps"] = maps;
  return out;
}

}  // namespace dmhs::stability
