#include "similarity/similarity_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "io/probe_table.hpp"
#include "particles/initial_particles.hpp"
#include "run/finished_run.hpp"
#include "run/run_scene.hpp"
#include "scene/resolved_scene.hpp"
#include "scene/scene_error.hpp"
#include "scene/scene_reader.hpp"
#include "scene/toml_section.hpp"
#include "similarity/scene_groups.hpp"

namespace dmhs::similarity {

namespace fs = std::filesystem;

const std::vector<std::string>& StudyManifest::level_sets(const std::string& level) const {
  std::vector<std::string> names;
  for (const auto& [name, sets] : levels) {
    if (name == level) return sets;
    names.push_back(name);
  }
  throw SceneError(fmt::format("similarity: --level {} is not in similarity.toml; allowed: {}", level,
                               fmt::join(names, ", ")));
}

StudyManifest read_manifest(const fs::path& dir) {
  const fs::path file = dir / "similarity.toml";
  const toml::table root = parse_toml_file(file, "similarity");
  StudyManifest m;
  auto positive = [&](const char* key, double& v) {
    if (const toml::node* n = root.get(key)) {
      const auto x = n->value<double>();
      if (!x || !(*x >= 0)) throw SceneError(fmt::format("similarity.toml: {} must be a number >= 0", key));
      v = *x;
    }
  };
  positive("startup_cycles", m.startup_cycles);
  positive("cycles", m.cycles);
  if (!(m.cycles > 0)) throw SceneError("similarity.toml: cycles must be > 0");
  if (const toml::table* lv = root["levels"].as_table())
    for (const auto& [name, node] : *lv) {
      std::vector<std::string> sets;
      if (const toml::array* a = node.as_table() ? (*node.as_table())["set"].as_array() : nullptr)
        for (const auto& s : *a) {
          const auto str = s.value<std::string>();
          if (!str) throw SceneError(fmt::format("similarity.toml: levels.{}.set must hold strings", name.str()));
          sets.push_back(*str);
        }
      m.levels.emplace_back(std::string(name.str()), std::move(sets));
    }
  const toml::array* runs = root["run"].as_array();
  if (!runs || runs->empty()) throw SceneError("similarity.toml: no [[run]] entries");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < runs->size(); ++i) {
    const toml::table* t = (*runs)[i].as_table();
    if (!t) throw SceneError(fmt::format("similarity.toml: run[{}] must be a table", i));
    StudyRun r;
    for (auto [key, target] : {std::pair{"name", &r.name}, {"group", &r.group}, {"route", &r.route}}) {
      const auto v = (*t)[key].value<std::string>();
      if (!v || v->empty()) throw SceneError(fmt::format("similarity.toml: run[{}].{} must be a non-empty string", i, key));
      *target = *v;
    }
    const auto scene = (*t)["scene"].value<std::string>();
    if (!scene) throw SceneError(fmt::format("similarity.toml: run[{}].scene must be a file name", i));
    r.scene = fs::absolute(dir / *scene);
    if (!fs::exists(r.scene)) throw SceneError(fmt::format("similarity.toml: run {}: scene {} not found", r.name, r.scene.string()));
    if (!seen.insert(r.name).second) throw SceneError(fmt::format("similarity.toml: run name {} given twice", r.name));
    m.runs.push_back(std::move(r));
  }
  return m;
}

namespace {

struct Prepared {
  ResolvedScene rs;
  MotionScales scales;
};

Prepared prepare(const StudyRun& r, const StudyOptions& opt, const StudyManifest& m) {
  const double S = opt.startup_cycles.value_or(m.startup_cycles), C = opt.cycles.value_or(m.cycles);
  std::vector<std::string> sets = m.level_sets(opt.level);
  const Scene plain = read_scene_file(r.scene.string(), sets);
  if (plain.forcing.kind != ForcingKind::sinusoidal || !(plain.forcing.frequency > 0))
    throw SceneError(fmt::format("similarity: run {}: needs sinusoidal forcing (forcing.frequency > 0)", r.name));
  if (plain.geometry != GeometryKind::valve || plain.membrane.model != MembraneModel::mass_spring)
    throw SceneError(fmt::format("similarity: run {}: needs a valve with membrane.model = \"mass_spring\"", r.name));
  const double T = 1.0 / plain.forcing.frequency;
  sets.push_back(fmt::format("run.end_time={:.17g}", (S + C) * T));
  Prepared p{with_counted_particles(resolve(read_scene_file(r.scene.string(), sets))), {}};
  p.scales = {p.rs.scene.valve.leaflet_length, p.rs.scene.channel.half_width, T, S, C, 200};
  return p;
}

}  // namespace

std::vector<StudyMember> run_study(const StudyOptions& opt, const StudyManifest& m) {
  std::vector<StudyRun> selected;
  for (const StudyRun& r : m.runs)
    if (opt.only.empty() || std::find(opt.only.begin(), opt.only.end(), r.name) != opt.only.end()) selected.push_back(r);
  for (const std::string& name : opt.only)
    if (std::none_of(m.runs.begin(), m.runs.end(), [&](const StudyRun& r) { return r.name == name; }))
      throw SceneError(fmt::format("similarity: --only {}: no such run in similarity.toml", name));
  // Every scene is read and resolved before anything runs: bad input stops here.
  std::vector<Prepared> prepared;
  for (const StudyRun& r : selected) prepared.push_back(prepare(r, opt, m));

  std::vector<StudyMember> members;
  for (std::size_t i = 0; i < selected.size(); ++i) {
    const StudyRun& r = selected[i];
    const Prepared& p = prepared[i];
    StudyMember mem;
    mem.run = r;
    const SceneGroups g = scene_groups(p.rs);
    mem.reynolds = g.groups.reynolds;
    mem.n_f = *g.groups.frequency_number;
    mem.n_r = *g.groups.similarity;
    mem.lambda = *g.groups.aspect;
    mem.womersley = *g.groups.womersley;
    const fs::path dir = opt.out / "runs" / r.name;
    const auto start = std::chrono::steady_clock::now();
    if (finished_run_metrics(dir, p.rs, {"ok"})) {
      mem.status = "reused";
      if (!opt.quiet) fmt::print("similarity: {}/{} {}: reusing the finished run in {}\n", i + 1, selected.size(), r.name, dir.string());
    } else {
      RunOptions ro;
      ro.out_dir = dir;
      ro.quiet = true;
      ro.threads = opt.threads;
      ro.resume = resumable_run(dir, p.rs);
      if (!ro.resume && fs::exists(dir)) fs::remove_all(dir);
      if (!opt.quiet)
        fmt::print("similarity: {}/{} {} ({} group, route {}, N_R = {:.4g}): {} {:.3g} s simulated ...\n", i + 1,
                   selected.size(), r.name, r.group, r.route, mem.n_r, ro.resume ? "resuming," : "running",
                   p.rs.scene.run.end_time);
      std::fflush(stdout);
      try {
        const RunResult res = run_scene(p.rs, ro);
        mem.status = res.ok ? "ok" : "stopped by the stability guard: " + res.failure->message();
      } catch (const std::exception& e) {
        mem.status = std::string("failed: ") + e.what();
      }
      mem.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!opt.quiet) fmt::print("similarity: {}: {} ({:.0f} s)\n", r.name, mem.status.substr(0, 200), mem.wall_seconds);
    }
    if (mem.status == "ok" || mem.status == "reused") {
      if (mem.status == "reused") {
        const auto j = nlohmann::json::parse(read_text_file(dir / "metrics.json"));
        mem.wall_seconds = j.value("wall_time_s", 0.0);
      }
      mem.motion = normalised_motion(read_probe_csv(dir / "leaflets.csv"), p.scales);
    }
    members.push_back(std::move(mem));
  }
  return members;
}

namespace {

struct PairStats {
  double mean = 0, max = 0, min = 1e300;
  int count = 0;
  void add(double v) {
    mean += v;
    max = std::max(max, v);
    min = std::min(min, v);
    ++count;
  }
  nlohmann::json json(const char* unit) const {
    if (!count) return nullptr;
    return {{std::string("mean_") + unit, mean / count}, {std::string("max_") + unit, max},
            {std::string("min_") + unit, min}, {"pairs", count}};
  }
  double average() const { return count ? mean / count : 0.0; }
};

}  // namespace

nlohmann::json analyse_study(const std::vector<StudyMember>& members, const StudyOptions& opt, const StudyManifest& m) {
  using nlohmann::json;
  json j;
  j["level"] = opt.level;
  j["level_set"] = m.level_sets(opt.level);
  j["startup_cycles"] = opt.startup_cycles.value_or(m.startup_cycles);
  j["cycles"] = opt.cycles.value_or(m.cycles);
  j["members"] = json::array();
  std::vector<const StudyMember*> ok;
  for (const StudyMember& s : members) {
    j["members"].push_back({{"name", s.run.name},
                            {"group", s.run.group},
                            {"route", s.run.route},
                            {"scene", s.run.scene.filename().string()},
                            {"reynolds", s.reynolds},
                            {"n_f", s.n_f},
                            {"n_r", s.n_r},
                            {"lambda", s.lambda},
                            {"womersley", s.womersley},
                            {"status", s.status},
                            {"wall_time_s", s.wall_seconds}});
    if (s.motion) ok.push_back(&s);
  }
  const std::size_t n = ok.size();
  std::vector<std::vector<MotionDistance>> d(n, std::vector<MotionDistance>(n));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b) d[a][b] = motion_distance(*ok[a]->motion, *ok[b]->motion);
  json names = json::array(), tip = json::array(), open = json::array();
  for (std::size_t a = 0; a < n; ++a) {
    names.push_back(ok[a]->run.name);
    json rt = json::array(), ro = json::array();
    for (std::size_t b = 0; b < n; ++b) {
      rt.push_back(d[a][b].tip);
      ro.push_back(d[a][b].opening);
    }
    tip.push_back(rt);
    open.push_back(ro);
  }
  j["distance"] = {{"names", names}, {"tip_rms_over_L", tip}, {"opening_rms_over_2Z", open}};

  // Within an N_R group (the Lambda route left out: it is the law's stated minor
  // correction, reported on its own) against between groups.
  auto law_member = [](const StudyMember* s) { return s->run.route != "Lambda"; };
  PairStats within_tip, between_tip, within_open, between_open;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      if (!law_member(ok[a]) || !law_member(ok[b])) continue;
      if (ok[a]->run.group == ok[b]->run.group) {
        within_tip.add(d[a][b].tip);
        within_open.add(d[a][b].opening);
      } else {
        between_tip.add(d[a][b].tip);
        between_open.add(d[a][b].opening);
      }
    }
  j["within_groups"] = {{"tip", within_tip.json("over_L")}, {"opening", within_open.json("over_2Z")}};
  j["between_groups"] = {{"tip", between_tip.json("over_L")}, {"opening", between_open.json("over_2Z")}};

  std::vector<std::string> findings;
  std::string verdict = "undetermined";
  if (within_tip.count && between_tip.count) {
    const double ratio = within_tip.average() / between_tip.average();
    j["within_over_between_tip"] = ratio;
    const double ratio_open = within_open.average() / between_open.average();
    j["within_over_between_opening"] = ratio_open;
    const bool tip_apart = within_tip.max < between_tip.min, open_apart = within_open.max < between_open.min;
    auto describe_measure = [](const char* what, const char* unit, const PairStats& w, const PairStats& bt) {
      return fmt::format("{}: mean {:.3g} {} within groups, {:.3g} between (ratio {:.2f}); largest within {:.3g}, "
                         "smallest between {:.3g} ({})",
                         what, w.average(), unit, bt.average(), w.average() / bt.average(), w.max, bt.min,
                         w.max < bt.min ? "separated" : "overlapping");
    };
    const std::string detail = describe_measure("tip trajectory", "L", within_tip, between_tip) + "; " +
                               describe_measure("opening", "x 2Z", within_open, between_open) + ".";
    if (tip_apart && open_apart) {
      verdict = "supported";
      findings.push_back("The N_R groups separate completely: every distance within a group is below every distance "
                         "between groups. " + detail);
    } else if (ratio < 1.0 && ratio_open < 1.0) {
      verdict = "partly supported";
      findings.push_back("Runs of equal N_R move more alike on average than runs of different N_R, but not every "
                         "pair: " + detail);
    } else {
      verdict = "not supported";
      findings.push_back("Runs of equal N_R are not closer to each other on average than runs of different N_R: " +
                         detail);
    }
    // Where it breaks, route by route: each run against the base run of its N_R group
    // and against the nearest run whose N_R is clearly different (a factor
    // kClearlyDifferent or more). A route collapses if its run is closer to its own
    // base than to any such run, and closer than half the larger of the two motions
    // (tip_amplitude): two leaflets whose difference is half their motion do not
    // deform alike, however small both motions are (stiff leaflets barely move).
    constexpr double kClearlyDifferent = 3.0, kAlike = 0.5;
    j["routes"] = json::array();
    for (std::size_t a = 0; a < n; ++a) {
      const StudyMember& s = *ok[a];
      if (!law_member(ok[a]) || s.run.route == "base") continue;
      std::optional<std::size_t> base;
      for (std::size_t b = 0; b < n; ++b)
        if (ok[b]->run.group == s.run.group && ok[b]->run.route == "base") base = b;
      if (!base) continue;
      std::optional<std::size_t> other;
      for (std::size_t c = 0; c < n; ++c) {
        const double k = std::max(s.n_r / ok[c]->n_r, ok[c]->n_r / s.n_r);
        if (k >= kClearlyDifferent && (!other || d[a][c].tip < d[a][*other].tip)) other = c;
      }
      if (!other) continue;
      const MotionDistance own = d[a][*base], near = d[a][*other];
      const double scale = std::max(tip_amplitude(*s.motion), tip_amplitude(*ok[*base]->motion));
      const double relative = scale > 0 ? own.tip / scale : 0.0;
      const bool closer = own.tip < near.tip, alike = relative < kAlike;
      const bool collapses = closer && alike;
      j["routes"].push_back({{"name", s.run.name},
                             {"group", s.run.group},
                             {"route", s.run.route},
                             {"against", ok[*base]->run.name},
                             {"tip_rms_over_L", own.tip},
                             {"opening_rms_over_2Z", own.opening},
                             {"nearest_other", ok[*other]->run.name},
                             {"nearest_other_tip_rms_over_L", near.tip},
                             {"nearest_other_n_r_ratio", ok[*other]->n_r / s.n_r},
                             {"tip_amplitude_over_L", tip_amplitude(*s.motion)},
                             {"base_tip_amplitude_over_L", tip_amplitude(*ok[*base]->motion)},
                             {"relative_to_motion", relative},
                             {"collapses", collapses}});
      const std::string against = fmt::format(
          "{:.3g} L / {:.3g} x 2Z from {}, its group's base ({:.2f} x the larger motion, {:.3g} L); the nearest run "
          "of clearly different N_R, {} at N_R x {:.3g}, is {:.3g} L away",
          own.tip, own.opening, ok[*base]->run.name, relative, scale, ok[*other]->run.name, ok[*other]->n_r / s.n_r,
          near.tip);
      if (collapses)
        findings.push_back(fmt::format("Route {} ({}) collapses: {}.", s.run.route, s.run.name, against));
      else
        findings.push_back(fmt::format("Where it breaks: route {} ({}): {}{}.", s.run.route, s.run.name, against,
                                       closer ? " -- closer to its base than to it, but not alike (at least half "
                                                "the motion apart)"
                                              : " -- it moves more like a run of another N_R"));
    }
    // Runs of different groups whose N_R nevertheless nearly agree (within a factor
    // 1.5) are a test of the law across groups.
    PairStats near_equal;
    std::set<std::string> near_names;
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) {
        if (!law_member(ok[a]) || !law_member(ok[b]) || ok[a]->run.group == ok[b]->run.group) continue;
        if (std::max(ok[a]->n_r / ok[b]->n_r, ok[b]->n_r / ok[a]->n_r) >= 1.5) continue;
        near_equal.add(d[a][b].tip);
        near_names.insert(ok[a]->run.group);
        near_names.insert(ok[b]->run.group);
      }
    if (near_equal.count) {
      std::string groups;
      for (const auto& g : near_names) groups += (groups.empty() ? "" : ", ") + g;
      j["near_equal_n_r_across_groups"] = near_equal.json("over_L");
      findings.push_back(fmt::format("Groups {} have N_R within a factor 1.5 of each other: their {} pairs are {:.3g} L "
                                     "apart on average ({:.3g} to {:.3g}), against {:.3g} L within groups.",
                                     groups, near_equal.count, near_equal.average(), near_equal.min, near_equal.max,
                                     within_tip.average()));
    }
  } else {
    findings.push_back("Too few finished runs to compare groups (need two groups, one with two members).");
  }
  // The Lambda effect and the factor 10 in N_R, each against its base run.
  auto index_of = [&](const std::string& group, const std::string& route) -> std::optional<std::size_t> {
    for (std::size_t a = 0; a < n; ++a)
      if (ok[a]->run.group.rfind(group, 0) == 0 && ok[a]->run.route == route) return a;
    return std::nullopt;
  };
  json effects = json::object();
  for (std::size_t a = 0; a < n; ++a) {
    const StudyMember& s = *ok[a];
    const auto base = index_of(s.run.group.substr(0, s.run.group.find('_')), "base");
    if (!base || *base == a || (s.run.route != "Lambda" && s.run.group == ok[*base]->run.group)) continue;
    const MotionDistance e = d[a][*base];
    effects[s.run.name] = {{"against", ok[*base]->run.name},
                           {"tip_rms_over_L", e.tip},
                           {"opening_rms_over_2Z", e.opening},
                           {"lambda_ratio", s.lambda / ok[*base]->lambda},
                           {"n_r_ratio", s.n_r / ok[*base]->n_r}};
    const double typical = within_tip.count ? within_tip.average() : 0.0;
    if (s.run.route == "Lambda")
      findings.push_back(fmt::format(
          "Lambda at equal N_R: {} (Lambda {:.3g}) against {} (Lambda {:.3g}): {:.3g} L apart, {:.2f} x the mean "
          "distance within the N_R groups.",
          s.run.name, s.lambda, ok[*base]->run.name, ok[*base]->lambda, e.tip, typical > 0 ? e.tip / typical : 0.0));
    else
      findings.push_back(fmt::format(
          "N_R x {:.3g} at equal Re: {} against {}: {:.3g} L apart, {:.2f} x the mean distance within the N_R groups.",
          s.n_r / ok[*base]->n_r, s.run.name, ok[*base]->run.name, e.tip, typical > 0 ? e.tip / typical : 0.0));
  }
  j["effects"] = effects;
  for (const StudyMember& s : members)
    if (!s.motion) findings.push_back(fmt::format("{} did not finish: {}", s.run.name, s.status.substr(0, 300)));
  j["verdict"] = verdict;
  j["findings"] = findings;
  return j;
}

std::string motion_csv(const std::vector<StudyMember>& members) {
  std::string s = "name,group,route,tau,upper_dx_over_L,upper_dy_over_L,lower_dx_over_L,lower_dy_over_L,opening_over_2Z\n";
  for (const StudyMember& m : members) {
    if (!m.motion) continue;
    const NormalisedMotion& q = *m.motion;
    for (std::size_t k = 0; k < q.tau.size(); ++k)
      s += fmt::format("{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", m.run.name, m.run.group, m.run.route,
                       q.tau[k], q.upper_dx[k], q.upper_dy[k], q.lower_dx[k], q.lower_dy[k], q.opening[k]);
  }
  return s;
}

}  // namespace dmhs::similarity
