#include "membrane/mass_spring_chain.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dmhs::membrane {

double clamped_length(const ClampedChainSpec& s) { return (s.free_beads + 0.5) * s.spacing; }

MassSpringChain clamped_chain(const ClampedChainSpec& s) {
  if (s.free_beads < 1) throw std::invalid_argument("a clamped chain needs at least one free bead");
  if (!(s.spacing > 0) || !(s.mass_per_length > 0)) throw std::invalid_argument("chain spacing and mass must be positive");
  const int n = s.free_beads + 2;  // ghost, root, N free beads
  MassSpringChain c;
  c.k = s.k;
  c.x.resize(n);
  c.y.resize(n);
  c.vx.assign(n, 0.0);
  c.vy.assign(n, 0.0);
  c.fx.assign(n, 0.0);
  c.fy.assign(n, 0.0);
  c.mass.assign(n, s.mass_per_length * s.spacing);
  c.mass[n - 1] = 0.5 * s.mass_per_length * s.spacing;  // the tip bead: half a spacing of material
  c.fixed.assign(n, 0);
  c.fixed[0] = c.fixed[1] = 1;
  c.bond_rest.assign(n - 1, s.spacing);
  c.hinge_rest.assign(n - 2, s.rest_turn);
  // Rest shape: ghost and root on the clamp direction (the clamp fixes the slope),
  // then every bond turned by rest_turn from the previous one.
  const double ex = std::cos(s.angle), ey = std::sin(s.angle);
  c.x[0] = s.clamp_x - 0.5 * s.spacing * ex;
  c.y[0] = s.clamp_y - 0.5 * s.spacing * ey;
  c.x[1] = s.clamp_x + 0.5 * s.spacing * ex;
  c.y[1] = s.clamp_y + 0.5 * s.spacing * ey;
  double a = s.angle;
  for (int i = 2; i < n; ++i) {
    a += s.rest_turn;
    c.x[i] = c.x[i - 1] + s.spacing * std::cos(a);
    c.y[i] = c.y[i - 1] + s.spacing * std::sin(a);
  }
  return c;
}

double internal_forces(MassSpringChain& c) {
  const std::size_t n = c.size();
  std::fill(c.fx.begin(), c.fx.end(), 0.0);
  std::fill(c.fy.begin(), c.fy.end(), 0.0);
  double energy = 0;
  // Bonds: E = k_b (r - l0)^2, f_{b+1} = -2 k_b (r - l0) r_hat, f_b = -f_{b+1}.
  for (std::size_t b = 0; b + 1 < n; ++b) {
    const double dx = c.x[b + 1] - c.x[b], dy = c.y[b + 1] - c.y[b];
    const double r = std::sqrt(dx * dx + dy * dy), dr = r - c.bond_rest[b];
    energy += c.k.k_bond * dr * dr;
    double f = -2.0 * c.k.k_bond * dr / r;
    // Dashpot: -c_b (dv . r_hat) r_hat = -c_b (dv . d) d / r^2 (no energy term).
    if (c.k.bond_damping > 0)
      f -= c.k.bond_damping * ((c.vx[b + 1] - c.vx[b]) * dx + (c.vy[b + 1] - c.vy[b]) * dy) / (r * r);
    c.fx[b + 1] += f * dx;
    c.fy[b + 1] += f * dy;
    c.fx[b] -= f * dx;
    c.fy[b] -= f * dy;
  }
  // Hinges: E = k_a (phi - phi0)^2 with phi = alpha_2 - alpha_1 the turning angle
  // between bond 1 = x_j - x_i and bond 2 = x_k - x_j (alpha the bond directions).
  // d alpha / d b = (-b_y, b_x) / |b|^2 =: g, so
  //   d phi / d x_i = g1,   d phi / d x_j = -g1 - g2,   d phi / d x_k = g2,
  // and f = -2 k_a (phi - phi0) d phi / d x.
  for (std::size_t h = 0; h + 2 < n; ++h) {
    const std::size_t i = h, j = h + 1, k = h + 2;
    const double b1x = c.x[j] - c.x[i], b1y = c.y[j] - c.y[i];
    const double b2x = c.x[k] - c.x[j], b2y = c.y[k] - c.y[j];
    const double phi = std::atan2(b1x * b2y - b1y * b2x, b1x * b2x + b1y * b2y);
    double d = phi - c.hinge_rest[h];
    if (d > M_PI) d -= 2 * M_PI;
    if (d < -M_PI) d += 2 * M_PI;
    energy += c.k.k_hinge * d * d;
    const double r1 = b1x * b1x + b1y * b1y, r2 = b2x * b2x + b2y * b2y;
    const double g1x = -b1y / r1, g1y = b1x / r1, g2x = -b2y / r2, g2y = b2x / r2;
    double s = -2.0 * c.k.k_hinge * d;
    // Dashpot: -c_a dphi/dt, dphi/dt = g1 . v_i - (g1 + g2) . v_j + g2 . v_k.
    if (c.k.hinge_damping > 0)
      s -= c.k.hinge_damping * (g1x * c.vx[i] + g1y * c.vy[i] - (g1x + g2x) * c.vx[j] - (g1y + g2y) * c.vy[j] +
                                g2x * c.vx[k] + g2y * c.vy[k]);
    c.fx[i] += s * g1x;
    c.fy[i] += s * g1y;
    c.fx[j] -= s * (g1x + g2x);
    c.fy[j] -= s * (g1y + g2y);
    c.fx[k] += s * g2x;
    c.fy[k] += s * g2y;
  }
  return energy;
}

double compute_forces(MassSpringChain& c, const ExternalForces& external) {
  const double e = internal_forces(c);
  if (external) external(c);
  return e;
}

void kick(MassSpringChain& c, double h) {
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.fixed[i]) continue;
    const double q = h / c.mass[i];
    c.vx[i] += q * c.fx[i];
    c.vy[i] += q * c.fy[i];
  }
}

void drift(MassSpringChain& c, double dt) {
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.fixed[i]) continue;
    c.x[i] += dt * c.vx[i];
    c.y[i] += dt * c.vy[i];
  }
}

double verlet_step(MassSpringChain& c, double dt, const ExternalForces& external) {
  kick(c, 0.5 * dt);
  drift(c, dt);
  const double e = compute_forces(c, external);
  kick(c, 0.5 * dt);
  return e;
}

double kinetic_energy(const MassSpringChain& c) {
  double e = 0;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (!c.fixed[i]) e += 0.5 * c.mass[i] * (c.vx[i] * c.vx[i] + c.vy[i] * c.vy[i]);
  return e;
}

double stable_time_step(const MassSpringChain& c) {
  const std::size_t n = c.size();
  std::vector<double> row(n, 0.0);
  for (std::size_t b = 0; b + 1 < n; ++b) {
    row[b] += 4.0 * c.k.k_bond;
    row[b + 1] += 4.0 * c.k.k_bond;
  }
  for (std::size_t h = 0; h + 2 < n; ++h) {
    const double l = 0.5 * (c.bond_rest[h] + c.bond_rest[h + 1]);
    const double q = 2.0 * c.k.k_hinge / (l * l) * 4.0;  // |coefficients| 1, 2, 1 summed over the row
    row[h] += q;
    row[h + 1] += 2.0 * q;
    row[h + 2] += q;
  }
  double w2 = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!c.fixed[i]) w2 = std::max(w2, row[i] / c.mass[i]);
  if (!(w2 > 0)) throw std::invalid_argument("chain without stiffness");
  return 2.0 / std::sqrt(w2);
}

StaticResult solve_static(MassSpringChain& c, const ExternalForces& external, double force_tolerance,
                          int max_iterations) {
  std::vector<std::size_t> dof_bead;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (!c.fixed[i]) dof_bead.push_back(i);
  const Eigen::Index n = 2 * static_cast<Eigen::Index>(dof_bead.size());
  auto coord = [&](Eigen::Index d) -> double& { return d % 2 ? c.y[dof_bead[d / 2]] : c.x[dof_bead[d / 2]]; };
  auto force = [&](Eigen::VectorXd& f) {
    compute_forces(c, external);
    for (Eigen::Index d = 0; d < n; ++d) f[d] = d % 2 ? c.fy[dof_bead[d / 2]] : c.fx[dof_bead[d / 2]];
  };
  Eigen::VectorXd f(n), fp(n), fm(n);
  Eigen::MatrixXd K(n, n);
  double scale = 0;  // a length for the difference steps: the smallest rest bond
  for (double l : c.bond_rest) scale = scale > 0 ? std::min(scale, l) : l;
  const double h = 1e-6 * scale;
  StaticResult r;
  for (r.iterations = 0;; ++r.iterations) {
    force(f);
    r.residual = 0;
    for (std::size_t b = 0; b < dof_bead.size(); ++b)
      r.residual = std::max(r.residual, std::hypot(f[2 * static_cast<Eigen::Index>(b)],
                                                   f[2 * static_cast<Eigen::Index>(b) + 1]));
    if (r.residual < force_tolerance) {
      r.converged = true;
      break;
    }
    if (r.iterations == max_iterations) break;
    // Stiffness K = -df/dq by central differences, then K dq = f.
    for (Eigen::Index d = 0; d < n; ++d) {
      double& q = coord(d);
      const double q0 = q;
      q = q0 + h;
      force(fp);
      q = q0 - h;
      force(fm);
      q = q0;
      K.col(d) = -(fp - fm) / (2 * h);
    }
    const Eigen::VectorXd dq = K.partialPivLu().solve(f);
    for (Eigen::Index d = 0; d < n; ++d) coord(d) += dq[d];
  }
  compute_forces(c, external);
  return r;
}

}  // namespace dmhs::membrane
