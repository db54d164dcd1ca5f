#pragma once
// The time series of a run with flexible leaflets (leaflets.csv), one row per probe
// time: each leaflet's tip position, the opening (the smallest distance between the
// two leaflets' surfaces: bead centres less the leaflet thickness), the flow rate
// Q = U_flux 2Z per depth, the pressure drops across the valve (run/valve_outputs.hpp)
// and the fluid force on each leaflet; and the summary metrics.json gets from it
// (extremes of the opening, tip excursions, left/right asymmetry), the quantities
// the outcome tests of the soft, intermediate and hard membranes read.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "integrator/simulation.hpp"
#include "scene/resolved_scene.hpp"

namespace dmhs {

class LeafletSeries {
 public:
  explicit LeafletSeries(const ResolvedScene& rs);
  std::string header() const;
  /// One CSV row at the simulation's current time; `columns` and `probe_row` are the
  /// probe table's (the flow rate and pressure drops are taken from it).
  std::string row(const Simulation& sim, const std::vector<std::string>& columns,
                  const std::vector<double>& probe_row) const;
  /// Summary of the series written so far (`csv`, header included).
  nlohmann::json metrics(const Simulation& sim, const std::string& csv) const;

 private:
  double half_width_, thickness_, root_x_[2];
};

}  // namespace dmhs
