#pragma once
// Cantilever references for the leaflet mechanics (per unit depth, 2D):
// Euler-Bernoulli small-deflection formulas, the exact linear deflection of the
// clamped bead chain of membrane/mass_spring_chain.hpp, and the large-deflection
// elastica under a tip dead load (Bisshopp & Drucker 1945) by shooting.
#include <vector>

namespace dmhs::exact {

/// Tip deflection under a tip load P [N/m]: P L^3 / (3 EI).
double cantilever_tip_load_deflection(double P, double L, double EI);
/// Tip deflection under a uniform load q [N/m^2]: q L^4 / (8 EI).
double cantilever_uniform_load_deflection(double q, double L, double EI);
/// First natural frequency [Hz]: (beta_1 L)^2 / (2 pi) sqrt(EI / (mu L^4)), beta_1 L = 1.875104...
double cantilever_first_frequency(double EI, double mass_per_length, double L);
/// beta_1 L, the first root of 1 + cos(x) cosh(x) = 0.
constexpr double cantilever_beta1_L = 1.8751040687119611;

/// Linear transverse deflection of the clamped chain's beads under transverse bead
/// loads F_j [N/m] (j indexes the chain's beads, ghost and root included; their
/// loads are ignored): hinge i (at the root bead and each free bead but the tip)
/// carries M_i = sum_{j > i} F_j (x_j - x_i) and turns by M_i / (2 k_a); bead j moves
/// by w_j = sum_{i < j} M_i (x_j - x_i) / (2 k_a). x are the beads' distances from
/// the clamp [m].
std::vector<double> chain_linear_deflection(const std::vector<double>& x, const std::vector<double>& F,
                                            double k_hinge);
/// The same for a tip load P on a chain of N free beads and spacing l:
/// P l^2 N (N + 1)(2N + 1) / (12 k_a).
double chain_tip_load_deflection(double P, int free_beads, double spacing, double k_hinge);

/// Inextensible elastica clamped at s = 0 along x, dead load P along +y at the
/// tip s = L: EI theta'' = -P cos(theta), theta(0) = 0, theta'(L) = 0, solved by
/// bisection on theta'(0) with RK4 along s.
struct ElasticaTip {
  double deflection = 0;   // tip displacement along the load [m]
  double shortening = 0;   // L minus the tip's coordinate along the clamp direction [m]
  double tip_angle = 0;    // theta(L) [rad]
};
ElasticaTip elastica_tip_load(double P, double L, double EI, int steps = 4000);

}  // namespace dmhs::exact
