#pragma once
// Leaflet motion in normalised form, and how far apart two runs' motions are.
//
// A run's leaflets.csv (tip positions and opening against time) is resampled on
// the normalised time tau = t / T - S over the analysed cycles (T = 1 / f the
// forcing period, S the start-up cycles left out), with
//   tip displacement  (x_tip - x_tip(0), y_tip - y_tip(0)) / L  (the lower tip's
//                     y mirrored, so that both leaflets opening reads the same),
//   opening           opening / (2 Z).
// The distance between runs a and b is the RMS over tau (and over both tips) of
//   |r_a(tau) - r_b(tau)|  for the tip displacements [leaflet lengths], and
//   |o_a(tau) - o_b(tau)|  for the openings [channel widths].
#include <string>
#include <vector>

#include "io/probe_table.hpp"

namespace dmhs::similarity {

struct NormalisedMotion {
  std::vector<double> tau;
  std::vector<double> upper_dx, upper_dy, lower_dx, lower_dy;  // [L]
  std::vector<double> opening;                                 // [2Z]
};

struct MotionScales {
  double leaflet_length = 0;  // L [m]
  double half_width = 0;      // Z [m]
  double period = 0;          // T [s]
  double startup_cycles = 1;  // S
  double cycles = 2;          // analysed cycles
  int samples_per_cycle = 200;
};

/// Throws std::runtime_error when the series does not cover the analysed cycles.
NormalisedMotion normalised_motion(const ProbeTable& leaflets, const MotionScales& s);

struct MotionDistance {
  double tip = 0;      // [L]
  double opening = 0;  // [2Z]
};

/// Both motions on the same tau grid (same cycles and samples).
MotionDistance motion_distance(const NormalisedMotion& a, const NormalisedMotion& b);

/// RMS tip displacement from rest over the analysed cycles (both tips) [L]: the
/// distance of the motion from a leaflet that does not move, the scale against which
/// a distance between two motions is small or not.
double tip_amplitude(const NormalisedMotion& a);

}  // namespace dmhs::similarity
