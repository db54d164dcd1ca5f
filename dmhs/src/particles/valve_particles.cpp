#include "particles/valve_particles.hpp"

#include <algorithm>
#include <cmath>

#include "neighbors/pair_visitor.hpp"
#include "sph/kernels.hpp"

namespace dmhs {

namespace {

struct Builder {
  ParticleSet ps;
  double dx, rho0;
  void add(double x, double y, Phase ph, double depth, Vec2 n, double area = 0) {
    const std::size_t k = ps.size();
    ps.resize(k + 1);
    ps.x[k] = x;
    ps.y[k] = y;
    ps.rho[k] = rho0;
    ps.m[k] = rho0 * (area > 0 ? area : dx * dx);
    ps.moment[k] = 1.0;
    ps.phase[k] = ph;
    ps.id[k] = static_cast<std::int32_t>(k);
    ps.wall_depth[k] = depth;
    ps.wall_nx[k] = n.x;
    ps.wall_ny[k] = n.y;
  }
};

/// A neighbour list (no skin) whose cell grid covers every particle of the set.
NeighborList list_covering(const ParticleSet& ps, double length, double support) {
  double ymax = 0;
  for (double y : ps.y) ymax = std::max(ymax, std::abs(y));
  return NeighborList(length, -ymax - support, ymax + support, support, 0.0);
}

}  // namespace

ParticleSet make_valve_particles(const ValveGeometry& g, double dx, int layers, double rho0, ValveParticleCounts* counts) {
  const auto& s = g.spec();
  const double Z = s.half_width, R = s.chamber_radius, Lx = s.length, xc = g.chamber_x();
  const int columns = static_cast<int>(std::lround(Lx / dx));
  Builder b{{}, dx, rho0};
  ValveParticleCounts c;
  // Fluid lattice, aligned with the channel walls.
  // Rows y = -Z + (j + 1/2) dx spanning the chamber, -R < y < R.
  const int j_lo = static_cast<int>(std::floor((Z - R) / dx)), j_hi = static_cast<int>(std::ceil((Z + R) / dx));
  for (int j = j_lo; j <= j_hi; ++j)
    for (int i = 0; i < columns; ++i) {
      const double x = (i + 0.5) * dx, y = -Z + (j + 0.5) * dx;
      const auto q = g.query(x, y);
      if (q.region == Region::fluid && q.distance >= 0.5 * dx * (1 - 1e-9)) {
        b.add(x, y, Phase::fluid, 0.0, {});
        ++c.fluid;
      }
    }
  auto add_wall = [&](double x, double y) {
    const double d = g.wall_distance(x, y);
    if (d >= 0) return false;
    const auto q = g.query(x, y);
    b.add(x, y, Phase::wall, -d, q.leaflet ? Vec2{} : q.normal);
    ++c.wall;
    return true;
  };
  // Channel walls: lattice rows beyond y = +-Z.
  const std::size_t first_wall = b.ps.size();
  for (int l = 0; l < layers; ++l)
    for (int side : {-1, 1})
      for (int i = 0; i < columns; ++i) add_wall((i + 0.5) * dx, side * (Z + (l + 0.5) * dx));
  const std::size_t channel_walls_end = b.ps.size();
  // Chamber wall: concentric arcs, spacing dx along each.
  for (int l = 0; l < layers; ++l) {
    const double r = R + (l + 0.5) * dx;
    const int n = static_cast<int>(std::lround(2 * std::numbers::pi * r / dx));
    for (int k = 0; k < n; ++k) {
      const double phi = 2 * std::numbers::pi * (k + 0.5) / n;
      const double x = xc + r * std::cos(phi), y = r * std::sin(phi);
      if (g.wall_distance(x, y) >= 0) continue;
      bool clash = false;
      for (std::size_t w = first_wall; w < channel_walls_end && !clash; ++w)
        clash = std::hypot(b.ps.x[w] - x, b.ps.y[w] - y) < 0.75 * dx;
      if (!clash) add_wall(x, y);
    }
  }
  // Leaflets: lattice in the leaflet frame.
  for (int k = 0; k < 2; ++k) {
    const Vec2 r0 = g.leaflet_root(k), r1 = g.leaflet_tip(k);
    const double L = std::hypot(r1.x - r0.x, r1.y - r0.y);
    const Vec2 e{(r1.x - r0.x) / L, (r1.y - r0.y) / L}, n{-e.y, e.x};
    const int ns = std::max(1, static_cast<int>(std::lround(L / dx)));
    const int nt = std::max(1, static_cast<int>(std::lround(s.leaflet_thickness / dx)));
    const double ds = L / ns, dt = s.leaflet_thickness / nt;
    for (int i = 0; i < ns; ++i)
      for (int j = 0; j < nt; ++j) {
        const double a = (i + 0.5) * ds, t = -0.5 * s.leaflet_thickness + (j + 0.5) * dt;
        const double x = r0.x + a * e.x + t * n.x, y = r0.y + a * e.y + t * n.y;
        if (g.wall_distance(x, y) <= 0) continue;  // the root inside the wall is wall already
        b.add(g.wrap_x(x), y, Phase::wall, -1.0, {}, ds * dt);  // mass of the area it stands for
        ++c.leaflet;
      }
  }
  if (counts) *counts = c;
  return std::move(b.ps);
}

std::vector<double> summation_density(const ParticleSet& ps, double length, double support) {
  NeighborList nl = list_covering(ps, length, support);
  nl.build(ps);
  const WendlandC2 k(support);
  std::vector<double> rho(ps.size(), 0.0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    double s = ps.m[i] * k.W(0.0);
    for_each_in_support(ps, nl, i, support * support,
                        [&](std::uint32_t j, double, double, double r2) { s += ps.m[j] * k.W(std::sqrt(r2)); });
    rho[i] = s;
  }
  return rho;
}

double relax_fluid_lattice(ParticleSet& ps, const ValveGeometry& g, double dx, double support, int iterations,
                           double beta) {
  const WendlandC2 k(support);
  const double L = g.spec().length, cap = 0.1 * dx;
  NeighborList nl = list_covering(ps, L, support);
  std::vector<double> sx(ps.size()), sy(ps.size());
  for (int it = 0; it < iterations; ++it) {
    nl.build(ps);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      sx[i] = sy[i] = 0;
      if (ps.phase[i] != Phase::fluid) continue;
      double gx = 0, gy = 0;
      for_each_in_support(ps, nl, i, support * support, [&](std::uint32_t j, double rx, double ry, double r2) {
        const double V = ps.m[j] / ps.rho[j], F = k.F(std::sqrt(r2));
        gx += V * F * rx;
        gy += V * F * ry;
      });
      double dxs = -beta * support * support * gx, dys = -beta * support * support * gy;
      const double len = std::hypot(dxs, dys);
      if (len > cap) dxs *= cap / len, dys *= cap / len;
      sx[i] = dxs;
      sy[i] = dys;
    }
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.phase[i] != Phase::fluid) continue;
      const double x = g.wrap_x(ps.x[i] + sx[i]), y = ps.y[i] + sy[i];
      const auto q = g.query(x, y);
      if (q.region == Region::fluid && q.distance >= 0.25 * dx) {
        ps.x[i] = x;
        ps.y[i] = y;
      }
    }
  }
  const auto rho = summation_density(ps, L, support);
  double worst = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid && g.query(ps.x[i], ps.y[i]).distance < support)
      worst = std::max(worst, std::abs(rho[i] / ps.rho[i] - 1.0));
  return worst;
}

}  // namespace dmhs
