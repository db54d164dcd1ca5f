#pragma once
// Particle-to-point interpolation (particles of the fluid phase only: the readers
// drop walls and leaflets). With the Wendland C2 kernel W of support r_c and the
// particle volumes V_j, at a target point x:
//
//   Shepard (zeroth order):   f(x) = sum_j V_j W_j f_j / sum_j V_j W_j
//       exact for constant fields, on any particle arrangement;
//   MLS (first order):        f(x) = a_0, where a = M^-1 sum_j V_j W_j p_j f_j,
//       p_j = (1, (x_j - x)/r_c, (y_j - y)/r_c), M = sum_j V_j W_j p_j p_j^T,
//       exact for linear fields, on any arrangement with M regular.
//
// Coverage: a point is covered when its kernel sum S = sum_j V_j W_j reaches
// `min_kernel_sum` (S = 1 inside a full support, 1/2 on a flat wall, 1/4 in a right-
// angled corner; default 0.2) and, for MLS, when M's eigenvalues are not more than
// 1e4 apart (the fit is not extrapolating from a sliver of particles). Uncovered
// points get NaN in every field and are counted, never filled.
#include <string>
#include <vector>

#include "compare/samples.hpp"

namespace dmhs::compare {

enum class Method { shepard, mls };

Method method_from_name(const std::string& name);  // "shepard" or "mls"; throws otherwise
const char* method_name(Method m);

struct InterpolationOptions {
  Method method = Method::shepard;
  double support = 0;         // kernel support radius r_c [m]
  double period_x = 0;        // periodic length along x [m]; 0 = not periodic
  double min_kernel_sum = 0.2;
  double max_condition = 1e4;  // MLS: largest / smallest eigenvalue of the scaled moment matrix
  // Optional one-sided support: with a unit normal (fluid_nx[i], fluid_ny[i]) per target
  // pointing into the fluid, only particles with (x_j - x_i) . n_i > 0 count (a point on
  // a thin leaflet must not see the fluid on its other side). Empty: all particles.
  std::vector<double> fluid_nx, fluid_ny;
};

struct Interpolated {
  std::map<std::string, Field> fields;  // NaN where not covered
  std::vector<char> covered;
  std::vector<double> kernel_sum;
  std::size_t covered_count = 0;
  double coverage() const { return covered.empty() ? 0.0 : static_cast<double>(covered_count) / static_cast<double>(covered.size()); }
};

/// Interpolate the named fields of `from` onto the points (tx, ty).
Interpolated interpolate(const Samples& from, const std::vector<double>& tx, const std::vector<double>& ty,
                         const std::vector<std::string>& names, const InterpolationOptions& opt);

/// Wendland C2 kernel in 2D with support radius rc: W = 7 / (pi rc^2) (1 - q)^4 (1 + 4 q), q = r / rc < 1.
double wendland_c2_2d(double r, double rc);

}  // namespace dmhs::compare
