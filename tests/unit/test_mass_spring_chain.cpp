// The leaflet's mass-spring chain in vacuum against its exact discrete solution,
// Euler-Bernoulli beam theory and the elastica (membrane/mass_spring_chain.hpp,
// exact/beam_theory.hpp). A leaflet of the paper's size: L = 16 mm, d = 1 mm,
// E = 1 MPa, rho_s = 1056 kg/m^3.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "exact/beam_theory.hpp"
#include "membrane/chain_stiffness.hpp"
#include "membrane/mass_spring_chain.hpp"

using namespace dmhs;
using namespace dmhs::membrane;

namespace {
constexpr double kLength = 0.016, kThickness = 1e-3, kModulus = 1e6, kSolidDensity = 1056.0;

ClampedChainSpec leaflet(int free_beads) {
  ClampedChainSpec s;
  s.free_beads = free_beads;
  s.spacing = kLength / (free_beads + 0.5);
  s.mass_per_length = kSolidDensity * kThickness;
  s.k = stiffness_of(plate_section(kModulus, kThickness), s.spacing);
  return s;
}

double flexural_rigidity() { return plate_section(kModulus, kThickness).EI; }

// A dead load P along +y on the tip bead.
ExternalForces tip_load(double P) {
  return [P](MassSpringChain& c) { c.fy.back() += P; };
}
// The chain bent into the continuum cantilever's first mode shape, tip deflection
// tip_deflection [m] (beads beyond the clamp).
void bend_into_first_mode(MassSpringChain& c, double L, double tip_deflection) {
  const double bL = exact::cantilever_beta1_L, b = bL / L;
  const double sigma = (std::cosh(bL) + std::cos(bL)) / (std::sinh(bL) + std::sin(bL));
  auto mode = [&](double x) {
    return std::cosh(b * x) - std::cos(b * x) - sigma * (std::sinh(b * x) - std::sin(b * x));
  };
  for (std::size_t j = 2; j < c.size(); ++j) c.y[j] = tip_deflection * mode(c.x[j]) / mode(L);
}
}  // namespace

TEST(ChainStiffness, MapsToTheBeamSectionAndBack) {
  const double l = 4e-4;
  const ChainStiffness k = stiffness_of(plate_section(kModulus, kThickness), l);
  const BeamSection s = section_of(k, l);
  EXPECT_NEAR(s.EA, kModulus * kThickness, 1e-12 * s.EA);  // EA = 2 k_b l
  EXPECT_NEAR(s.EI, kModulus * std::pow(kThickness, 3) / 12.0, 1e-12 * s.EI);  // EI = 2 k_a l
  const PlateEquivalent p = plate_of(k, l);  // d = sqrt(12 k_a / k_b)
  EXPECT_NEAR(p.thickness, kThickness, 1e-12 * kThickness);
  EXPECT_NEAR(p.youngs_modulus, kModulus, 1e-9 * kModulus);
}

TEST(MassSpringChain, ForcesAreMinusTheEnergyGradientAndSumToZero) {
  ClampedChainSpec s = leaflet(6);
  s.rest_turn = 0.05;
  MassSpringChain c = clamped_chain(s);
  // Perturb every bead, then compare each force with a central difference of the energy.
  for (std::size_t i = 0; i < c.size(); ++i) {
    c.x[i] += 1e-5 * std::sin(3.0 * static_cast<double>(i));
    c.y[i] += 1e-5 * std::cos(5.0 * static_cast<double>(i));
  }
  internal_forces(c);
  const auto fx = c.fx, fy = c.fy;
  double sx = 0, sy = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    sx += fx[i];
    sy += fy[i];
    for (int axis = 0; axis < 2; ++axis) {
      const double h = 1e-9;
      double& q = axis == 0 ? c.x[i] : c.y[i];
      const double q0 = q;
      q = q0 + h;
      const double ep = internal_forces(c);
      q = q0 - h;
      const double em = internal_forces(c);
      q = q0;
      const double f = axis == 0 ? fx[i] : fy[i];
      EXPECT_NEAR(f, -(ep - em) / (2 * h), 1e-5 * (std::abs(f) + 1.0)) << "bead " << i << " axis " << axis;
    }
  }
  // Internal forces are pairwise equal and opposite: no net force.
  EXPECT_NEAR(sx, 0.0, 1e-9);
  EXPECT_NEAR(sy, 0.0, 1e-9);
}

// Small tip load (tip deflection 3e-4 L: the geometric nonlinearity, about
// 0.85 (w/L)^2 by the elastica, is below 1e-7): the equilibrium chain matches the
// exact linear discrete-chain deflection to 1e-6.
TEST(MassSpringChain, StaticTipDeflectionMatchesTheExactDiscreteChain) {
  const ClampedChainSpec s = leaflet(40);
  const double L = clamped_length(s), EI = flexural_rigidity();
  const double P = 3e-4 * L * 3.0 * EI / (L * L * L);
  MassSpringChain c = clamped_chain(s);
  const double y0 = c.y.back();
  // The force round-off floor is the hinge angle's: 2 k_a eps (L / l) / l, ~6e-12 N/m
  // here, 2e-8 P; Newton stops at 1e-7 P.
  const StaticResult r = solve_static(c, tip_load(P), 1e-7 * P);
  ASSERT_TRUE(r.converged) << "residual " << r.residual << " after " << r.iterations << " iterations";
  const double w = c.y.back() - y0;
  const double exact = exact::chain_tip_load_deflection(P, s.free_beads, s.spacing, s.k.k_hinge);
  EXPECT_NEAR(w / exact, 1.0, 1e-6);
  std::printf("static tip deflection: chain / exact discrete - 1 = %.3g\n", w / exact - 1.0);
  // The general discrete formula gives the same for the tip load alone.
  std::vector<double> x(c.size()), F(c.size(), 0.0);
  for (std::size_t j = 0; j < c.size(); ++j) x[j] = (static_cast<double>(j) - 0.5) * s.spacing;
  F.back() = P;
  EXPECT_NEAR(exact::chain_linear_deflection(x, F, s.k.k_hinge).back() / exact, 1.0, 1e-12);
}

// Refined chains converge to Euler-Bernoulli at second order (the clamp half a
// spacing behind the root bead makes the hinge sum a midpoint rule: 1 / (4 N^2)).
TEST(MassSpringChain, RefinedChainsConvergeToEulerBernoulliAtSecondOrder) {
  std::vector<double> err;
  for (int n : {10, 20, 40}) {
    const ClampedChainSpec s = leaflet(n);
    const double L = clamped_length(s), EI = flexural_rigidity();
    const double P = 3e-4 * 3.0 * EI / (L * L);
    MassSpringChain c = clamped_chain(s);
    const double y0 = c.y.back();
    ASSERT_TRUE(solve_static(c, tip_load(P), 1e-7 * P).converged);
    err.push_back(std::abs((c.y.back() - y0) / exact::cantilever_tip_load_deflection(P, L, EI) - 1.0));
  }
  const double order1 = std::log2(err[0] / err[1]), order2 = std::log2(err[1] / err[2]);
  EXPECT_GT(order1, 1.8);
  EXPECT_LT(order1, 2.2);
  EXPECT_GT(order2, 1.8);
  EXPECT_LT(order2, 2.2);
  EXPECT_LT(err[2], 1.2 / (4.0 * 40 * 40));
  std::printf("chain vs Euler-Bernoulli at N = 10/20/40: %.3g %.3g %.3g\n", err[0], err[1], err[2]);
}

// Free vibration from the continuum's first mode shape: the period of the tip
// motion gives the first natural frequency, within 2 % of the beam formula at 40
// beads (the requirement).
TEST(MassSpringChain, FirstNaturalFrequencyMatchesTheBeamAtFortyBeads) {
  const ClampedChainSpec s = leaflet(40);
  const double L = clamped_length(s), EI = flexural_rigidity();
  MassSpringChain c = clamped_chain(s);
  bend_into_first_mode(c, L, 1e-4 * L);
  const double dt = 0.25 * stable_time_step(c);
  compute_forces(c);
  const double f1 = exact::cantilever_first_frequency(EI, s.mass_per_length, L);
  std::vector<double> crossings;  // downward zero crossings of the tip, interpolated
  double prev = c.y.back(), t = 0;
  while (crossings.size() < 6 && t < 10.0 / f1) {
    verlet_step(c, dt);
    t += dt;
    const double now = c.y.back();
    if (prev > 0 && now <= 0) crossings.push_back(t - dt * now / (now - prev));
    prev = now;
  }
  ASSERT_EQ(crossings.size(), 6u);
  const double period = (crossings.back() - crossings.front()) / 5.0;
  EXPECT_NEAR(1.0 / period / f1, 1.0, 0.02);
  std::printf("first frequency: chain %.5g Hz, beam %.5g Hz (ratio - 1 = %.3g)\n", 1.0 / period, f1,
              1.0 / period / f1 - 1.0);
}

TEST(Elastica, SmallLoadIsTheCantileverFormulaAndUnitLoadIsBisshoppDrucker) {
  const double L = 0.02, EI = 1e-4;
  const double P_small = 1e-4 * EI / (L * L);
  EXPECT_NEAR(exact::elastica_tip_load(P_small, L, EI).deflection /
                  exact::cantilever_tip_load_deflection(P_small, L, EI),
              1.0, 1e-6);
  // P L^2 / EI = 1: tip deflection 0.3017 L, shortening 0.0564 L (Bisshopp & Drucker 1945).
  const auto tip = exact::elastica_tip_load(EI / (L * L), L, EI);
  EXPECT_NEAR(tip.deflection / L, 0.3017, 5e-4);
  EXPECT_NEAR(tip.shortening / L, 0.0564, 5e-4);
}

// A large tip dead load (P L^2 / EI = 3, tip turned by about 60 degrees): the chain
// reproduces the elastica within 1 % in tip deflection (the requirement).
TEST(MassSpringChain, LargeTipLoadReproducesTheElastica) {
  const ClampedChainSpec s = leaflet(80);
  const double L = clamped_length(s), EI = flexural_rigidity();
  const double P = 3.0 * EI / (L * L);
  MassSpringChain c = clamped_chain(s);
  const double x0 = c.x.back(), y0 = c.y.back();
  for (int k = 1; k <= 6; ++k)  // the load in six steps, Newton from the last state
    ASSERT_TRUE(solve_static(c, tip_load(P * k / 6.0), 1e-9 * P).converged) << "load step " << k;
  const auto e = exact::elastica_tip_load(P, L, EI);
  EXPECT_GT(e.tip_angle, 0.8);
  EXPECT_NEAR((c.y.back() - y0) / e.deflection, 1.0, 0.01);
  std::printf("elastica P L^2/EI = 3: tip deflection chain / shooting - 1 = %.3g, shortening %.3g\n",
              (c.y.back() - y0) / e.deflection - 1.0, (x0 - c.x.back()) / e.shortening - 1.0);
  EXPECT_NEAR((x0 - c.x.back()) / e.shortening, 1.0, 0.02);
}

// Dashpots (ChainStiffness::bond_damping, hinge_damping; used by the coupled
// leaflet): forces along the bonds and along the hinge-angle gradients only, so they
// sum to zero (momentum) and their power is exactly -c_b sum ((v_{b+1} - v_b) . r_hat)^2
// - c_a sum (dphi/dt)^2 <= 0. As stiffness-proportional damping, c_b = 2 k_b beta,
// c_a = 2 k_a beta, a mode of frequency omega loses energy at the rate beta omega^2:
// checked on the chain's two zig-zag modes (stretching, omega^2 = 8 k_b / M; bending,
// omega^2 = 32 k_a / (M l^2), the infinite chain's values, so within a factor 2 for
// the clamped chain's nearest modes), while the first bending mode keeps its
// frequency (within the 2 % of the undamped test) and loses < 1 % of its amplitude
// over 5 periods, as its damping ratio beta omega_1 / 2 = 2e-4 says.
TEST(MassSpringChain, DashpotsDampTheFastModesAndLeaveTheFirstBendingMode) {
  ClampedChainSpec s = leaflet(40);
  const double M = s.mass_per_length * s.spacing, l = s.spacing;
  const double omega_max = 2.0 / stable_time_step(clamped_chain(s)), beta = 2.0 * 0.5 / omega_max;
  s.k.bond_damping = 2.0 * s.k.k_bond * beta;
  s.k.hinge_damping = 2.0 * s.k.k_hinge * beta;
  // Momentum and power with arbitrary velocities, elastic forces off.
  {
    ClampedChainSpec s0 = s;
    s0.k.k_bond = 0;
    s0.k.k_hinge = 0;
    MassSpringChain c = clamped_chain(s0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      c.vx[i] = std::sin(1.3 * static_cast<double>(i));
      c.vy[i] = std::cos(0.7 * static_cast<double>(i));
      c.y[i] += 1e-4 * std::sin(0.9 * static_cast<double>(i));
    }
    internal_forces(c);
    double sx = 0, sy = 0, power = 0, scale = 0, expected_power = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      sx += c.fx[i];
      sy += c.fy[i];
      power += c.fx[i] * c.vx[i] + c.fy[i] * c.vy[i];
      scale += std::abs(c.fx[i]) + std::abs(c.fy[i]);
    }
    for (std::size_t b = 0; b + 1 < c.size(); ++b) {
      const double dx = c.x[b + 1] - c.x[b], dy = c.y[b + 1] - c.y[b], r = std::hypot(dx, dy);
      const double w = ((c.vx[b + 1] - c.vx[b]) * dx + (c.vy[b + 1] - c.vy[b]) * dy) / r;
      expected_power -= s0.k.bond_damping * w * w;
    }
    for (std::size_t h = 0; h + 2 < c.size(); ++h) {  // dphi/dt from the two bond directions' rates
      auto rate = [&](std::size_t a, std::size_t b) {
        const double dx = c.x[b] - c.x[a], dy = c.y[b] - c.y[a];
        return (dx * (c.vy[b] - c.vy[a]) - dy * (c.vx[b] - c.vx[a])) / (dx * dx + dy * dy);
      };
      const double w = rate(h + 1, h + 2) - rate(h, h + 1);
      expected_power -= s0.k.hinge_damping * w * w;
    }
    EXPECT_LT(std::abs(sx) + std::abs(sy), 1e-12 * scale);
    EXPECT_NEAR(power, expected_power, 1e-12 * std::abs(expected_power));
    EXPECT_LT(power, 0.0);
  }
  // The two zig-zag modes: energy decay rate against beta omega^2.
  for (const bool bending : {false, true}) {
    MassSpringChain c = clamped_chain(s);
    for (std::size_t j = 2; j < c.size(); ++j) (bending ? c.vy : c.vx)[j] = (j % 2 ? 1.0 : -1.0) * 1e-3;
    const double omega2 = bending ? 32.0 * s.k.k_hinge / (M * l * l) : 8.0 * s.k.k_bond / M;
    const double dt = 0.5 * stable_time_step(c), e0 = kinetic_energy(c);
    compute_forces(c);
    double t = 0, e = e0;
    while (t < 3.0 / std::sqrt(omega2)) {
      e = verlet_step(c, dt) + kinetic_energy(c);
      t += dt;
    }
    const double rate = -std::log(e / e0) / t, theory = beta * omega2;
    EXPECT_GT(rate, 0.5 * theory) << (bending ? "bending" : "stretching");
    EXPECT_LT(rate, 2.0 * theory) << (bending ? "bending" : "stretching");
    std::printf("zig-zag %s mode: energy decay rate %.4g 1/s, beta omega^2 = %.4g 1/s\n",
                bending ? "bending" : "stretching", rate, theory);
  }
  // The first bending mode.
  {
    const double L = clamped_length(s), EI = flexural_rigidity();
    MassSpringChain c = clamped_chain(s);
    const double amplitude = 1e-4 * L;
    bend_into_first_mode(c, L, amplitude);
    const double dt = 0.25 * stable_time_step(c), f1 = exact::cantilever_first_frequency(EI, s.mass_per_length, L);
    compute_forces(c);
    std::vector<double> crossings, peaks;
    double prev = c.y.back(), t = 0, peak = 0;
    while (crossings.size() < 6 && t < 10.0 / f1) {
      verlet_step(c, dt);
      t += dt;
      const double now = c.y.back();
      peak = std::max(peak, now);
      if (prev > 0 && now <= 0) {
        crossings.push_back(t - dt * now / (now - prev));
        peaks.push_back(peak);
        peak = 0;
      }
      prev = now;
    }
    ASSERT_EQ(crossings.size(), 6u);
    const double period = (crossings.back() - crossings.front()) / 5.0;
    EXPECT_NEAR(1.0 / period / f1, 1.0, 0.02);
    // Amplitude after 5 periods: exp(-zeta_1 omega_1 5 T) = exp(-5 pi beta omega_1),
    // within the peak's sampling (1e-4 without dashpots).
    const double omega1 = 2.0 * std::numbers::pi / period, expected = std::exp(-5.0 * std::numbers::pi * beta * omega1);
    EXPECT_NEAR(peaks.back() / amplitude, expected, 1e-3);
    EXPECT_GT(peaks.back() / amplitude, 0.99);
    std::printf("first bending mode with dashpots: %.5g Hz (beam %.5g), amplitude after 5 periods %.6f of the start "
                "(exp(-5 pi beta omega_1) = %.6f)\n",
                1.0 / period, f1, peaks.back() / amplitude, expected);
  }
}
