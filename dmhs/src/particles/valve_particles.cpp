#include "particles/valve_particles.hpp"

#include <algorithm>
#include <cmath>

#include "neighbors/neighbor_list.hpp"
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

double y_extent(const ValveGeometry& g, double dx, int layers) {
  return g.spec().chamber_radius + (layers + 1) * dx;
}

NeighborList make_list(const ValveGeometry& g, double dx, double support, int layers) {
  const double ymax = y_extent(g, dx, layers);
  return NeighborList(g.spec().length, -ymax, ymax, support, 0.0);
}

int layers_of(const ParticleSet& ps, double dx, const ValveGeometry& g) {
  double deepest = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::wall) deepest = std::max(deepest, std::abs(ps.y[i]) - g.spec().chamber_radius);
  return static_cast<int>(std::ceil(deepest / dx)) + 1;
}

}  // namespace

ParticleSet make_valve_particles(const ValveGeometry& g, double dx, int layers, double rho0, ValveParticleCounts* counts) {
  const auto& s = g.spec();
  const double Z = s.half_width, R = s.chamber_radius, Lx = s.length, xc = g.chamber_x();
  const int columns = static_cast<int>(std::lround(Lx / dx));
  Builder b{{}, dx, rho0};
  ValveParticleCounts c;
  // Fluid lattice, aligned with the channel walls.
  const int rows = static_cast<int>(std::ceil((R - Z) / dx)) + static_cast<int>(std::ceil(2 * Z / dx)) +
                   static_cast<int>(std::ceil((R - Z) / dx));
  const int j0 = -static_cast<int>(std::ceil((R - Z) / dx));
  for (int j = j0; j < j0 + rows + 1; ++j)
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

std::vector<double> summation_density(const ParticleSet& ps_in, double length, double support) {
  ParticleSet ps = ps_in;
  double ymax = 0;
  for (double y : ps.y) ymax = std::max(ymax, std::abs(y));
  NeighborList nl(length, -ymax - support, ymax + support, support, 0.0);
  nl.build(ps);
  const WendlandC2 k(support);
  std::vector<double> rho(ps.size(), 0.0);
  const double L = length;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    double s = ps.m[i] * k.W(0.0);
    for (auto q = nl.begin(i); q < nl.end(i); ++q) {
      const auto j = nl.neighbors()[q];
      double dx = ps.x[i] - ps.x[j];
      dx -= L * std::round(dx / L);
      const double r = std::hypot(dx, ps.y[i] - ps.y[j]);
      if (r < support) s += ps.m[j] * k.W(r);
    }
    rho[i] = s;
  }
  return rho;
}

double relax_fluid_lattice(ParticleSet& ps, const ValveGeometry& g, double dx, double support, int iterations,
                           double beta) {
  const WendlandC2 k(support);
  const double L = g.spec().length, cap = 0.1 * dx;
  NeighborList nl = make_list(g, dx, support, layers_of(ps, dx, g));
  std::vector<double> sx(ps.size()), sy(ps.size());
  for (int it = 0; it < iterations; ++it) {
    nl.build(ps);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      sx[i] = sy[i] = 0;
      if (ps.phase[i] != Phase::fluid) continue;
      double gx = 0, gy = 0;
      for (auto q = nl.begin(i); q < nl.end(i); ++q) {
        const auto j = nl.neighbors()[q];
        double rx = ps.x[i] - ps.x[j];
        rx -= L * std::round(rx / L);
        const double ry = ps.y[i] - ps.y[j], r = std::hypot(rx, ry);
        if (r >= support) continue;
        const double V = ps.m[j] / ps.rho[j], F = k.F(r);
        gx += V * F * rx;
        gy += V * F * ry;
      }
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
