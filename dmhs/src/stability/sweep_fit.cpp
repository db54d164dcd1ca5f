#include "stability/sweep_fit.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace dmhs::stability {

using nlohmann::json;

std::optional<PowerLaw> fit_power_law(const std::vector<double>& x, const std::vector<double>& y) {
  // log y = a + p log x:  p = cov(lx, ly) / var(lx),  a = mean(ly) - p mean(lx).
  std::vector<double> lx, ly;
  for (std::size_t k = 0; k < x.size() && k < y.size(); ++k)
    if (x[k] > 0 && y[k] > 0) {
      lx.push_back(std::log(x[k]));
      ly.push_back(std::log(y[k]));
    }
  const auto n = static_cast<double>(lx.size());
  if (lx.size() < 2) return std::nullopt;
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < lx.size(); ++k) mx += lx[k] / n, my += ly[k] / n;
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t k = 0; k < lx.size(); ++k) {
    sxx += (lx[k] - mx) * (lx[k] - mx);
    sxy += (lx[k] - mx) * (ly[k] - my);
    syy += (ly[k] - my) * (ly[k] - my);
  }
  if (!(sxx > 0)) return std::nullopt;
  PowerLaw f;
  f.exponent = sxy / sxx;
  f.coefficient = std::exp(my - f.exponent * mx);
  f.points = static_cast<int>(lx.size());
  f.r2 = syy > 0 ? sxy * sxy / (sxx * syy) : 1.0;
  return f;
}

namespace {
bool ran(const MapPoint& p) { return (p.outcome == "accurate" || p.outcome == "inaccurate") && p.error > 0; }

json law_json(const PowerLaw& f) {
  return {{"coefficient", f.coefficient}, {"exponent", f.exponent}, {"points", f.points}, {"r2", f.r2}};
}
PowerLaw law_from(const json& j) {
  return {j.at("coefficient").get<double>(), j.at("exponent").get<double>(), j.at("points").get<int>(),
          j.value("r2", 0.0)};
}
}  // namespace

std::vector<MethodFit> fit_methods(const std::vector<MapPoint>& points, const MapManifest& m) {
  std::vector<MethodFit> fits;
  for (const MapSpec& s : m.maps) {
    std::vector<double> h, e, w, c;
    for (const MapPoint& p : points)
      if (p.map == s.name && ran(p) && p.h > 0) {
        h.push_back(p.h);
        e.push_back(p.error);
        w.push_back(p.wall_s);
        c.push_back(p.cost);
      }
    const auto fe = fit_power_law(h, e), fw = fit_power_law(h, w);
    if (!fe || !fw) continue;
    double sw = 0, sc = 0;
    for (std::size_t k = 0; k < w.size(); ++k) sw += w[k], sc += c[k];
    MethodFit f{s.name,
                s.family,
                s.solver,
                *fe,
                *fw,
                fit_power_law(h, c),
                *std::min_element(h.begin(), h.end()),
                *std::max_element(h.begin(), h.end()),
                sc > 0 ? sw / sc : 0.0};
    fits.push_back(f);
  }
  return fits;
}

std::vector<std::size_t> pareto_front(const std::vector<MapPoint>& points, const std::string& family,
                                      const MapManifest& m) {
  std::set<std::string> maps;
  for (const MapSpec& s : m.maps)
    if (s.family == family) maps.insert(s.name);
  std::vector<std::size_t> members, front;
  for (std::size_t k = 0; k < points.size(); ++k)
    if (maps.count(points[k].map) && ran(points[k])) members.push_back(k);
  for (std::size_t a : members) {
    const bool dominated = std::any_of(members.begin(), members.end(), [&](std::size_t b) {
      const MapPoint &pa = points[a], &pb = points[b];
      return b != a && pb.wall_s <= pa.wall_s && pb.error <= pa.error && (pb.wall_s < pa.wall_s || pb.error < pa.error);
    });
    if (!dominated) front.push_back(a);
  }
  return front;
}

std::vector<TargetChoice> target_resolution(const std::vector<MethodFit>& fits, const std::string& family,
                                            double error) {
  std::vector<TargetChoice> out;
  for (const MethodFit& f : fits) {
    if (f.family != family || !(f.error.exponent > 0)) continue;
    TargetChoice t;
    t.map = f.map;
    t.solver = f.solver;
    t.h = std::pow(error / f.error.coefficient, 1.0 / f.error.exponent);  // e = C h^p
    t.expected_cost = f.cost ? f.cost->coefficient * std::pow(t.h, f.cost->exponent) : 0.0;
    t.expected_wall_s = f.cost && f.seconds_per_cost > 0 ? t.expected_cost * f.seconds_per_cost
                                                          : f.wall.coefficient * std::pow(t.h, f.wall.exponent);
    t.extrapolated = t.h < f.h_min * (1 - 1e-9) || t.h > f.h_max * (1 + 1e-9);
    out.push_back(t);
  }
  std::sort(out.begin(), out.end(),
            [](const TargetChoice& a, const TargetChoice& b) { return a.expected_wall_s < b.expected_wall_s; });
  return out;
}

json sweep_json(const std::vector<MapPoint>& points, const MapManifest& m) {
  json j = maps_json(points, m);
  json fits = json::array();
  for (const MethodFit& f : fit_methods(points, m))
    fits.push_back({{"map", f.map},
                    {"family", f.family},
                    {"solver", f.solver},
                    {"error_vs_h", law_json(f.error)},
                    {"wall_s_vs_h", law_json(f.wall)},
                    {"cost_vs_h", f.cost ? law_json(*f.cost) : json()},
                    {"observed_order", f.error.exponent},
                    {"h_range_m", {f.h_min, f.h_max}},
                    {"seconds_per_cost", f.seconds_per_cost}});
  j["fits"] = fits;
  std::set<std::string> families;
  for (const MapSpec& s : m.maps) families.insert(s.family);
  json fronts = json::object();
  for (const std::string& fam : families) {
    json names = json::array();
    for (std::size_t k : pareto_front(points, fam, m)) names.push_back(points[k].map + "/" + points[k].name);
    fronts[fam] = names;
  }
  j["pareto_front"] = fronts;
  return j;
}

std::vector<MethodFit> fits_from_json(const json& sweep) {
  std::vector<MethodFit> out;
  for (const json& f : sweep.at("fits")) {
    MethodFit m;
    m.map = f.at("map").get<std::string>();
    m.family = f.at("family").get<std::string>();
    m.solver = f.at("solver").get<std::string>();
    m.error = law_from(f.at("error_vs_h"));
    m.wall = law_from(f.at("wall_s_vs_h"));
    if (!f.at("cost_vs_h").is_null()) m.cost = law_from(f.at("cost_vs_h"));
    m.h_min = f.at("h_range_m")[0].get<double>();
    m.h_max = f.at("h_range_m")[1].get<double>();
    m.seconds_per_cost = f.value("seconds_per_cost", 0.0);
    out.push_back(m);
  }
  return out;
}

}  // namespace dmhs::stability
