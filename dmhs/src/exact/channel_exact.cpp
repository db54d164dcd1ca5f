#include "exact/channel_exact.hpp"

#include <numbers>

namespace dmhs::exact {

using std::numbers::pi;

double PoiseuilleStartup::velocity(double y, double t) const {
  const double D = 2.0 * f_.half_width;
  const double yp = y + f_.half_width;
  double u = g_ * yp * (D - yp) / (2.0 * f_.nu);
  for (int n = 0; n < terms_; ++n) {
    const double m = 2.0 * n + 1.0;
    const double decay = std::exp(-m * m * pi * pi * f_.nu * t / (D * D));
    if (decay < 1e-300) break;
    u -= 4.0 * g_ * D * D / (f_.nu * pi * pi * pi * m * m * m) * std::sin(m * pi * yp / D) * decay;
  }
  return u;
}

double PoiseuilleStartup::wall_shear_rate(double t) const {
  // d/dy' at y' = 0 of the series above.
  const double D = 2.0 * f_.half_width;
  double dudy = g_ * D / (2.0 * f_.nu);
  for (int n = 0; n < terms_ * 50; ++n) {  // terms fall off as exp(-m^2 ...)/m^2
    const double m = 2.0 * n + 1.0;
    const double decay = std::exp(-m * m * pi * pi * f_.nu * t / (D * D));
    if (decay < 1e-300) break;
    dudy -= 4.0 * g_ * D / (f_.nu * pi * pi * m * m) * decay;
  }
  return dudy;
}

WomersleyPeriodic::WomersleyPeriodic(ChannelFluid f, double g0, double omega, double phase)
    : f_(f), g0_(g0), omega_(omega), phase_(phase) {
  k_ = std::sqrt(std::complex<double>(0.0, omega_ / f_.nu));
}

std::complex<double> WomersleyPeriodic::complex_amplitude(double y) const {
  const std::complex<double> i(0.0, 1.0);
  return (g0_ / (i * omega_)) * (1.0 - std::cosh(k_ * y) / std::cosh(k_ * f_.half_width));
}

double WomersleyPeriodic::velocity(double y, double t) const {
  const std::complex<double> i(0.0, 1.0);
  return std::imag(complex_amplitude(y) * std::exp(i * (omega_ * t + phase_)));
}

double WomersleyPeriodic::wall_shear_rate(double t) const {
  // dU/dy = -(g0/(i w)) k sinh(k y)/cosh(k Z); at y = -Z: (g0/(i w)) k tanh(k Z).
  const std::complex<double> i(0.0, 1.0);
  const std::complex<double> dUdy = (g0_ / (i * omega_)) * k_ * std::tanh(k_ * f_.half_width);
  return std::imag(dUdy * std::exp(i * (omega_ * t + phase_)));
}

WomersleyStartup::WomersleyStartup(ChannelFluid f, double g0, double omega, double phase, int terms)
    : f_(f), g0_(g0), omega_(omega), phase_(phase), terms_(terms), periodic_(f, g0, omega, phase) {}

double WomersleyStartup::velocity(double y, double t) const {
  const double Z = f_.half_width;
  const double s = std::sin(omega_ * t + phase_), c = std::cos(omega_ * t + phase_);
  const double s0 = std::sin(phase_), c0 = std::cos(phase_);
  double u = 0.0;
  for (int n = 0; n < terms_; ++n) {
    const double m = 2.0 * n + 1.0;
    const double lambda = m * pi / (2.0 * Z);
    const double kappa = f_.nu * lambda * lambda;
    const double cn = 4.0 * ((n % 2 == 0) ? 1.0 : -1.0) / (m * pi);
    const double denom = kappa * kappa + omega_ * omega_;
    const double an = cn * g0_ * ((kappa * s - omega_ * c) - (kappa * s0 - omega_ * c0) * std::exp(-kappa * t)) / denom;
    u += an * std::cos(lambda * y);
  }
  return u;
}

double WomersleyStartup::wall_shear_rate(double t) const {
  // The periodic part of the series sums to the closed form; what is left is the
  // transient  -sum_n c_n g0 [kappa sin(phi) - w cos(phi)] e^{-kappa t}/(kappa^2+w^2) cos(lambda y),
  // whose y-derivative at y = -Z is  -sum_n (2/Z) g0 [..] e^{-kappa t}/(kappa^2+w^2)
  // (since c_n lambda_n (-1)^n = 2/Z); it converges as 1/n^4 even at t = 0.
  const double Z = f_.half_width;
  const double s0 = std::sin(phase_), c0 = std::cos(phase_);
  double transient = 0.0;
  for (int n = 0; n < terms_ * 10; ++n) {
    const double m = 2.0 * n + 1.0;
    const double lambda = m * pi / (2.0 * Z);
    const double kappa = f_.nu * lambda * lambda;
    const double denom = kappa * kappa + omega_ * omega_;
    transient -= (2.0 / Z) * g0_ * (kappa * s0 - omega_ * c0) * std::exp(-kappa * t) / denom;
  }
  return periodic_.wall_shear_rate(t) + transient;
}

}  // namespace dmhs::exact
