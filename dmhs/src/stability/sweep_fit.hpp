#pragma once
// Speed against accuracy (issue 8): a sweep is a set of one-axis maps over
// resolution (stability_map.hpp), one map per method and scene family, whose points
// carry an error, a wall time and a cost. From them:
//   observed order p    least-squares fit of log e = log C + p log h over the points
//                       that ran (h the particle spacing or the core cell size);
//   cost exponent q     least-squares fit of log W = log K - q log h (W wall time),
//                       and the same for the cost in particle- or cell-steps;
//   Pareto front        the points of a family that no other point beats in both
//                       wall time and error;
//   target resolution   for a requested error E: h_E = (E / C)^(1/p), its expected
//                       cost from the cost fit and its wall time as that cost over
//                       the method's measured throughput (sum of wall times over
//                       sum of costs: robust where short runs make the wall-time fit
//                       noisy; the wall-time fit where no cost is known) -- an
//                       extrapolation, said to be one when h_E lies outside the
//                       swept range.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stability/stability_map.hpp"

namespace dmhs::stability {

struct PowerLaw {
  double coefficient = 0, exponent = 0;  // y = coefficient x^exponent
  int points = 0;
  double r2 = 0;  // of the fit in logs
};

/// Least squares in logs of y = c x^p over the pairs with x, y > 0; nullopt with
/// fewer than two such pairs or a single distinct x.
std::optional<PowerLaw> fit_power_law(const std::vector<double>& x, const std::vector<double>& y);

struct MethodFit {
  std::string map, family, solver;
  PowerLaw error;        // e(h)
  PowerLaw wall;         // W(h) [s]
  std::optional<PowerLaw> cost;  // particle- or cell-steps against h
  double h_min = 0, h_max = 0;   // swept range of the points that ran [m]
  double seconds_per_cost = 0;   // sum of wall times / sum of costs (0: no cost)
};

/// One fit per map of the points (maps whose points ran at two or more resolutions).
std::vector<MethodFit> fit_methods(const std::vector<MapPoint>& points, const MapManifest& m);

/// Indices into points of the family's Pareto front (wall time against error, points
/// that ran with an error).
std::vector<std::size_t> pareto_front(const std::vector<MapPoint>& points, const std::string& family,
                                      const MapManifest& m);

struct TargetChoice {
  std::string map, solver;
  double h = 0;                 // spacing or core cell size expected to reach the error [m]
  double expected_wall_s = 0;
  double expected_cost = 0;     // 0 when no cost fit
  bool extrapolated = false;    // h outside the swept range
};

/// For each method of the family, the coarsest resolution expected to reach error E
/// and its expected cost; the cheapest first. Methods whose error does not fall with
/// h (p <= 0) are left out.
std::vector<TargetChoice> target_resolution(const std::vector<MethodFit>& fits, const std::string& family,
                                            double error);

/// sweep.json: the points (maps_json), fits, Pareto fronts per family.
nlohmann::json sweep_json(const std::vector<MapPoint>& points, const MapManifest& m);

/// The fits back from sweep.json (for `dmhs check --target-error`).
std::vector<MethodFit> fits_from_json(const nlohmann::json& sweep);

}  // namespace dmhs::stability
