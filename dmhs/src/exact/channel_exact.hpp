#pragma once
// Exact solutions for plane channel flow between walls at y = -Z and y = +Z,
// driven by a uniform body acceleration g(t) along x (SI units).
//
// All solutions solve the 1D unsteady Stokes problem
//     du/dt = g(t) + nu d2u/dy2,     u(-Z, t) = u(+Z, t) = 0,
// which is exact for a periodic channel because the advective term vanishes
// (u = u(y, t) only) and the pressure is uniform.
#include <cmath>
#include <complex>

namespace dmhs::exact {

struct ChannelFluid {
  double half_width;  // Z [m]
  double nu;          // kinematic viscosity [m^2/s]
};

/// Steady plane Poiseuille flow under constant g: u = g (Z^2 - y^2) / (2 nu).
class SteadyPoiseuille {
 public:
  SteadyPoiseuille(ChannelFluid f, double g) : f_(f), g_(g) {}
  double velocity(double y) const { return g_ * (f_.half_width * f_.half_width - y * y) / (2.0 * f_.nu); }
  /// Wall shear stress divided by the dynamic viscosity at y = -Z: du/dy = g Z / nu.
  double wall_shear_rate() const { return g_ * f_.half_width / f_.nu; }
  double centreline_velocity() const { return velocity(0.0); }

 private:
  ChannelFluid f_;
  double g_;
};

/// Start-up from rest under constant g (Morris, Fox & Zhu 1997, eq. 21), with
/// walls at y' = 0 and D = 2Z (y' = y + Z):
///   u = g y'(D - y')/(2 nu)
///       - sum_n 4 g D^2/(nu pi^3 (2n+1)^3) sin((2n+1) pi y'/D) exp(-(2n+1)^2 pi^2 nu t/D^2)
class PoiseuilleStartup {
 public:
  PoiseuilleStartup(ChannelFluid f, double g, int terms = 400) : f_(f), g_(g), terms_(terms) {}
  double velocity(double y, double t) const;
  /// du/dy at the lower wall y = -Z (wall shear stress = mu * this).
  double wall_shear_rate(double t) const;

 private:
  ChannelFluid f_;
  double g_;
  int terms_;
};

/// Oscillatory forcing g0 sin(omega t + phi), periodic state (plane Womersley flow):
///   u = Im{ (g0/(i omega)) [1 - cosh(k y)/cosh(k Z)] e^{i(omega t + phi)} },
///   k = sqrt(i omega/nu) = (1 + i)/delta,   delta = sqrt(2 nu/omega).
class WomersleyPeriodic {
 public:
  WomersleyPeriodic(ChannelFluid f, double g0, double omega, double phase = 0.0);
  double velocity(double y, double t) const;
  /// du/dy at the lower wall y = -Z.
  double wall_shear_rate(double t) const;
  /// Complex amplitude U(y) with u = Im{U(y) e^{i(omega t + phi)}}; |U(0)| is the centreline amplitude.
  std::complex<double> complex_amplitude(double y) const;
  double stokes_layer() const { return std::sqrt(2.0 * f_.nu / omega_); }
  double womersley_number() const { return f_.half_width * std::sqrt(omega_ / f_.nu); }

 private:
  ChannelFluid f_;
  double g0_, omega_, phase_;
  std::complex<double> k_;
};

/// Oscillatory forcing g0 sin(omega t + phi) started from rest: eigenfunction series.
/// With lambda_n = (2n+1) pi/(2Z), kappa_n = nu lambda_n^2 and the cosine expansion of
/// the constant 1 on (-Z, Z), c_n = 4 (-1)^n / ((2n+1) pi), each mode obeys
///   a_n' = c_n g0 sin(omega t + phi) - kappa_n a_n,   a_n(0) = 0,
/// so that a_n = c_n g0 { [kappa sin(wt+phi) - w cos(wt+phi)]
///                       - [kappa sin(phi) - w cos(phi)] e^{-kappa t} } / (kappa^2 + w^2)
/// and u(y, t) = sum_n a_n(t) cos(lambda_n y).
class WomersleyStartup {
 public:
  WomersleyStartup(ChannelFluid f, double g0, double omega, double phase = 0.0, int terms = 4000);
  /// Velocity from the full eigenfunction series (converges as 1/n^3).
  double velocity(double y, double t) const;
  /// du/dy at y = -Z: closed-form periodic part plus the fast-converging transient series.
  double wall_shear_rate(double t) const;

 private:
  ChannelFluid f_;
  double g0_, omega_, phase_;
  int terms_;
  WomersleyPeriodic periodic_;
};

}  // namespace dmhs::exact
