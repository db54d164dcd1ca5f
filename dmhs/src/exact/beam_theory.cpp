#include "exact/beam_theory.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace dmhs::exact {

double cantilever_tip_load_deflection(double P, double L, double EI) { return P * L * L * L / (3.0 * EI); }

double cantilever_uniform_load_deflection(double q, double L, double EI) { return q * L * L * L * L / (8.0 * EI); }

double cantilever_first_frequency(double EI, double mu, double L) {
  return cantilever_beta1_L * cantilever_beta1_L / (2.0 * M_PI) * std::sqrt(EI / (mu * L * L * L * L));
}

std::vector<double> chain_linear_deflection(const std::vector<double>& x, const std::vector<double>& F,
                                            double k_hinge) {
  const std::size_t n = x.size();
  if (F.size() != n || n < 3) throw std::invalid_argument("chain_linear_deflection: need matching x and F, >= 3 beads");
  // Hinges at beads 1 .. n-2 (the root bead and every free bead but the tip).
  std::vector<double> turn(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    double M = 0;
    for (std::size_t j = i + 1; j < n; ++j) M += F[j] * (x[j] - x[i]);
    turn[i] = M / (2.0 * k_hinge);
  }
  std::vector<double> w(n, 0.0);
  for (std::size_t j = 2; j < n; ++j)
    for (std::size_t i = 1; i < j; ++i) w[j] += turn[i] * (x[j] - x[i]);
  return w;
}

double chain_tip_load_deflection(double P, int N, double l, double k_hinge) {
  return P * l * l * N * (N + 1.0) * (2.0 * N + 1.0) / (12.0 * k_hinge);
}

namespace {
// State (x, y, theta, kappa) along s; kappa' = -(P / EI) cos(theta).
using State = std::array<double, 4>;
State rhs(const State& q, double a) { return {std::cos(q[2]), std::sin(q[2]), q[3], -a * std::cos(q[2])}; }

State integrate(double kappa0, double a, double L, int steps) {
  State q{0, 0, 0, kappa0};
  const double h = L / steps;
  for (int k = 0; k < steps; ++k) {
    const State k1 = rhs(q, a);
    State t;
    for (int c = 0; c < 4; ++c) t[c] = q[c] + 0.5 * h * k1[c];
    const State k2 = rhs(t, a);
    for (int c = 0; c < 4; ++c) t[c] = q[c] + 0.5 * h * k2[c];
    const State k3 = rhs(t, a);
    for (int c = 0; c < 4; ++c) t[c] = q[c] + h * k3[c];
    const State k4 = rhs(t, a);
    for (int c = 0; c < 4; ++c) q[c] += h / 6.0 * (k1[c] + 2 * k2[c] + 2 * k3[c] + k4[c]);
  }
  return q;
}
}  // namespace

ElasticaTip elastica_tip_load(double P, double L, double EI, int steps) {
  if (!(L > 0) || !(EI > 0) || !(P >= 0)) throw std::invalid_argument("elastica: need L, EI > 0 and P >= 0");
  const double a = P / EI;
  // theta'(0) = M(0) / EI = P x_tip / EI lies in [0, P L / EI]; theta'(L) grows with it.
  double lo = 0, hi = a * L;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * (a * L + 1e-300); ++it) {
    const double mid = 0.5 * (lo + hi);
    (integrate(mid, a, L, steps)[3] > 0 ? hi : lo) = mid;
  }
  const State q = integrate(0.5 * (lo + hi), a, L, steps);
  return {q[1], L - q[0], q[2]};
}

}  // namespace dmhs::exact
