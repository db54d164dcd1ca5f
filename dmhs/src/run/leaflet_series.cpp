#include "run/leaflet_series.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "geometry/valve_geometry.hpp"

namespace dmhs {

namespace {

constexpr const char* kColumns[] = {"time_s",
                                    "upper_tip_x_m",
                                    "upper_tip_y_m",
                                    "lower_tip_x_m",
                                    "lower_tip_y_m",
                                    "opening_m",
                                    "flow_rate_m2_per_s",
                                    "section_pressure_drop_pa",
                                    "driving_pressure_drop_pa",
                                    "upper_fluid_force_x_n_per_m",
                                    "upper_fluid_force_y_n_per_m",
                                    "lower_fluid_force_x_n_per_m",
                                    "lower_fluid_force_y_n_per_m",
                                    "contacts"};

double column(const std::vector<std::string>& columns, const std::vector<double>& row, const std::string& name) {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? std::numeric_limits<double>::quiet_NaN()
                             : row[static_cast<std::size_t>(it - columns.begin())];
}

}  // namespace

LeafletSeries::LeafletSeries(const ResolvedScene& rs)
    : half_width_(rs.scene.channel.half_width), thickness_(rs.scene.valve.leaflet_thickness) {
  ValveSpec v = rs.scene.valve;
  v.length = rs.derived.length;
  const ValveGeometry g(v);
  for (int k = 0; k < 2; ++k) root_x_[k] = g.leaflet_root(k).x;
}

std::string LeafletSeries::header() const {
  std::string h;
  for (const char* c : kColumns) h += std::string(h.empty() ? "" : ",") + c;
  return h + "\n";
}

std::string LeafletSeries::row(const Simulation& sim, const std::vector<std::string>& columns,
                               const std::vector<double>& probe_row) const {
  const auto& L = *sim.leaflets();
  const auto& up = L.chains()[0];
  const auto& lo = L.chains()[1];
  const auto fu = L.fluid_force(0), fl = L.fluid_force(1);
  return fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n",
                     sim.time(), up.x.back(), up.y.back(), lo.x.back(), lo.y.back(), L.minimum_gap() - thickness_,
                     column(columns, probe_row, "flux_velocity_m_per_s") * 2.0 * half_width_,
                     column(columns, probe_row, "section_pressure_drop_pa"),
                     column(columns, probe_row, "driving_pressure_drop_pa"), fu[0], fu[1], fl[0], fl[1],
                     L.contact_events());
}

nlohmann::json LeafletSeries::metrics(const Simulation& sim, const std::string& csv) const {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  double open_min = 1e300, open_max = -1e300, asym = 0, tip_x_min[2] = {1e300, 1e300};
  double tip_y_min[2] = {1e300, 1e300}, tip_y_max[2] = {-1e300, -1e300};
  long long rows = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) v.push_back(std::stod(cell));
    if (v.size() < 6) continue;
    ++rows;
    open_min = std::min(open_min, v[5]);
    open_max = std::max(open_max, v[5]);
    for (int k = 0; k < 2; ++k) {
      tip_x_min[k] = std::min(tip_x_min[k], v[static_cast<std::size_t>(1 + 2 * k)]);
      tip_y_min[k] = std::min(tip_y_min[k], v[static_cast<std::size_t>(2 + 2 * k)]);
      tip_y_max[k] = std::max(tip_y_max[k], v[static_cast<std::size_t>(2 + 2 * k)]);
    }
    // Mirror symmetry about the axis: upper tip (x, y) against lower tip (x, -y).
    asym = std::max(asym, std::hypot(v[1] - v[3], v[2] + v[4]));
  }
  const auto& L = *sim.leaflets();
  nlohmann::json j;
  j["samples"] = rows;
  j["opening_min_m"] = rows ? open_min : 0.0;
  j["opening_max_m"] = rows ? open_max : 0.0;
  j["tip_asymmetry_max_m"] = asym;
  for (int k = 0; k < 2; ++k) {
    const char* name = k == 0 ? "upper" : "lower";
    // Reversal: the tip upstream of its own root.
    j[name] = {{"tip_x_min_m", tip_x_min[k]},
               {"root_x_m", root_x_[k]},
               {"tip_upstream_of_root_max_m", std::max(0.0, root_x_[k] - tip_x_min[k])},
               {"tip_y_min_m", tip_y_min[k]},
               {"tip_y_max_m", tip_y_max[k]}};
  }
  j["chain_substeps"] = L.substeps();
  j["step_limited_by"] = L.substeps() > 1 ? "chain" : "fluid";
  j["crossings"] = sim.crossings().total();
  return j;
}

}  // namespace dmhs
