#pragma once
// What a valve run measures beyond the channel probes:
//  * probes at fixed points: just downstream of each leaflet tip and at the chamber
//    centre (first-order MLS-interpolated u, v, p, analysis/point_sampler.hpp);
//  * pressure drops: the driving drop rho0 g Lx the body force supplies per period
//    (in a periodic domain it replaces the mean pressure gradient), and the drop
//    between a section one half-width upstream of the chamber and one downstream,
//      dp_sections = <p>(x_u) - <p>(x_d) + rho0 g (x_d - x_u),
//    with <p> the mean over the section; the valve's loss is the driving drop less
//    the plane-Poiseuille drop 3 mu U Lx / Z^2 of a valve-free channel;
//  * statistical steadiness (analysis/steadiness.hpp) of the kinetic energy, the
//    kinetic energy in the chamber caps (the slowest part) and the driving body
//    force, then an Eulerian time average over the scene's window of
//    velocity, pressure and shear stress at the initial fluid lattice sites (first-order
//    MLS sampling, Shepard only where a support is degenerate), with
//    the rms velocity fluctuations (mean_fields.vtp).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/point_sampler.hpp"
#include "integrator/simulation.hpp"
#include "io/probe_table.hpp"

namespace dmhs {

class ValveOutputs {
 public:
  ValveOutputs(const ResolvedScene& rs, const Simulation& sim);

  std::vector<std::string> probe_columns() const;
  std::vector<double> probe_values(const Simulation& sim) const;

  /// Call after every step: decides when averaging starts (statistical steadiness
  /// from the probe table, or the scene's fixed start) and takes the samples.
  void update(Simulation& sim, const ProbeTable& probes);
  bool averaging_done() const { return done_; }

  nlohmann::json state() const;              // for checkpoints
  void restore(const nlohmann::json& state);
  nlohmann::json metrics(const ProbeTable& probes) const;
  /// mean_fields.vtp (only once samples exist).
  void write(const std::filesystem::path& out_dir) const;

 private:
  double section_pressure(const SampledFields& f, std::size_t first) const;
  double section_max_velocity(const SampledFields& f, std::size_t first) const;

  ResolvedScene rs_;
  // Set while probes_ is built (declared first: members initialise in this order).
  std::size_t section_points_;
  double x_up_, x_down_;
  PointSampler probes_;    // upper tip, lower tip, chamber centre, then the two sections
  PointSampler field_points_;
  // Averaging state.
  bool enabled_ = false, started_ = false, done_ = false;
  double start_ = 0, next_sample_ = 0, steady_time_ = -1;
  std::vector<double> steady_changes_;
  std::vector<double> steady_significance_;  // change / sqrt(SE_1^2 + SE_2^2) per signal
  double passing_since_ = -1;                // time since which the test has held [s], -1: not holding
  long long samples_ = 0;
  long long fallbacks_ = 0;  // mean-field points sampled by Shepard (degenerate support), summed over samples
  std::vector<double> su_, sv_, sp_, st_, suu_, svv_, sw_;
};

}  // namespace dmhs
