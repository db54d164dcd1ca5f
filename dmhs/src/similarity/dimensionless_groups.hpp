#pragma once
// The seed paper's dimensionless groups of a flexible valve in pulsatile flow
// (eqs 3-6 of "Discrete multi-physics: a mesh-free model of blood flow in
// flexible biological valve") and the Womersley number:
//
//   Re     = rho U Z / mu                      (3)  inertia over viscosity
//   N_f    = rho f^2 d^5 / (F / L)             (4)  oscillating-flow stress over bending
//   Lambda = Z / L                             (5)  channel half-width over leaflet length
//   N_R    = Re N_f = rho^2 f^2 d^5 U Z L / (mu F)   (6)
//   alpha  = Z sqrt(omega / nu), omega = 2 pi f     Stokes-layer thinness
//
// with rho, mu the fluid's density and viscosity, U the reference velocity (the
// paper's: the maximum velocity in the channel), Z the channel half-width, L the
// leaflet length, f the forcing frequency, d the leaflet thickness and F its
// flexural rigidity. N_f is dimensionless with F in N m^2 (E I of the strip);
// a 2D scene's F is per unit depth (N m), and its N_f, N_R are those of a strip
// one metre deep, the convention the paper's simulations follow.
#include <optional>

namespace dmhs::similarity {

struct GroupInputs {
  double density = 0;      // rho [kg/m^3]
  double viscosity = 0;    // mu [Pa s]
  double velocity = 0;     // U [m/s]
  double half_width = 0;   // Z [m]
  double frequency = 0;    // f [Hz]; 0 for a steady flow
  std::optional<double> leaflet_length;      // L [m]
  std::optional<double> thickness;           // d [m]
  std::optional<double> flexural_rigidity;   // F [N m^2], per metre of depth in 2D
};

struct Groups {
  double reynolds = 0;
  std::optional<double> womersley;      // needs f > 0
  std::optional<double> aspect;         // Lambda, needs L
  std::optional<double> frequency_number;  // N_f, needs f, d, F, L
  std::optional<double> similarity;     // N_R = Re N_f
};

/// Throws std::invalid_argument naming the input when one is not positive.
Groups groups_of(const GroupInputs& in);

}  // namespace dmhs::similarity
