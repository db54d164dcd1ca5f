#include "particles/valve_particles.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "neighbors/cell_grid.hpp"
#include "neighbors/leaflet_faces.hpp"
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
    ps.set_isotropic_norm(k, 1.0);
    ps.phase[k] = ph;
    ps.id[k] = static_cast<std::int32_t>(k);
    if (ph == Phase::wall) ps.set_wall_fields(k, n.x, n.y, depth);
  }
};

/// True if some point of `pts` lies closer than `radius` to (x, y), x periodic with period Lx.
bool clashes(const std::vector<Vec2>& pts, double x, double y, double radius, double Lx) {
  x = std::fmod(std::fmod(x, Lx) + Lx, Lx);
  for (const Vec2& p : pts) {
    double ddx = std::abs(p.x - x);
    ddx = std::min(ddx, Lx - ddx);
    if (ddx < radius && std::hypot(ddx, p.y - y) < radius) return true;
  }
  return false;
}

/// Probe points on a square grid of spacing dx/4 over the chamber's bounding box
/// (grown by `margin`), bucketed in the periodic CellGrid of the neighbour search
/// (cells at least `reach` wide) so that a particle updates only the probes within
/// `reach` of it (minimum image along x).
struct ProbeGrid {
  std::vector<Vec2> at;
  double reach = 0;
  CellGrid grid;
  std::vector<std::vector<std::uint32_t>> cells;

  ProbeGrid(const ValveGeometry& g, double dx, double margin, double reach_m,
            const std::function<bool(double, double)>& keep)
      : reach(reach_m) {
    const double R = g.spec().chamber_radius + margin, xc = g.chamber_x();
    const double step = 0.25 * dx;
    const int n = static_cast<int>(std::ceil(2 * R / step)) + 1;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double x = xc - R + i * step, y = -R + j * step;
        if (keep(x, y)) at.push_back({g.wrap_x(x), y});
      }
    bucket(g, R);
  }
  /// Given probe points (x in [0, Lx), |y| <= R + margin).
  ProbeGrid(const ValveGeometry& g, std::vector<Vec2> points, double margin, double reach_m)
      : at(std::move(points)), reach(reach_m) {
    bucket(g, g.spec().chamber_radius + margin);
  }
  void bucket(const ValveGeometry& g, double half_height) {
    grid = CellGrid(g.spec().length, -half_height, half_height, reach);
    cells.resize(grid.cells());
    for (std::uint32_t p = 0; p < at.size(); ++p) cells[grid.cell(at[p].x, at[p].y)].push_back(p);
  }
  /// f(probe index, distance) for every probe closer than `reach` to (x, y).
  template <class F>
  void near(double x, double y, F&& f) const {
    const int cx = grid.cx(x), cy = static_cast<int>(std::floor((y - grid.y_min) * grid.inv_wy));
    for (int a = cx - 1; a <= cx + 1; ++a)
      for (int c = cy - 1; c <= cy + 1; ++c) {
        if (c < 0 || c >= grid.ncy) continue;
        const int aw = (a + grid.ncx) % grid.ncx;
        for (std::uint32_t p : cells[static_cast<std::size_t>(c * grid.ncx + aw)]) {
          double ddx = std::abs(at[p].x - x);
          ddx = std::min(ddx, grid.length - ddx);
          const double r = std::hypot(ddx, at[p].y - y);
          if (r < reach) f(p, r);
        }
      }
  }
};

/// Probes on the first wall layer's own line, half a spacing behind the walls'
/// surface: the exported wall curves (points dx/8 apart) moved dx/2 along their
/// normal into the wall, kept where that point is wall at that depth (not at the
/// corners, where the move lands elsewhere) and a spacing or more from the leaflets.
std::vector<Vec2> first_layer_line(const ValveGeometry& g, double dx) {
  std::vector<Vec2> line;
  for (const BoundaryCurve& c : g.boundary_curves(0.125 * dx)) {
    if (c.closed) continue;  // the leaflet outlines
    for (std::size_t i = 1; i + 1 < c.points.size(); ++i) {
      const Vec2 a = c.points[i - 1], p = c.points[i], b = c.points[i + 1];
      const double tx = b.x - a.x, ty = b.y - a.y, tl = std::hypot(tx, ty);
      if (!(tl > 0)) continue;
      for (double sgn : {1.0, -1.0}) {  // the side of the curve the wall is on
        const double x = p.x - sgn * 0.5 * dx * ty / tl, y = p.y + sgn * 0.5 * dx * tx / tl;
        const auto q = g.query(x, y);
        if (q.region != Region::wall || std::abs(q.distance + 0.5 * dx) > 0.05 * dx) continue;
        if (g.leaflet_distance(0, x, y) < dx || g.leaflet_distance(1, x, y) < dx) continue;
        line.push_back({g.wrap_x(x), y});
      }
    }
  }
  return line;
}

/// Close the holes the seams leave in the chamber wall (where the chamber arcs, the
/// fillet arcs and the lattice fill meet and the sites closer than 0.75 dx to an arc
/// were dropped) in the first wall layer, the one that stops the fluid: probes on
/// that layer's line (first_layer_line) and in the band 0.4 - 0.6 dx behind the wall
/// surface (dx/4 apart); repeatedly add a wall particle at the probe farthest from
/// every wall particle while that distance is at least 0.75 dx (a hole wider than
/// 1.5 dx). Without this, at 100 across a 1.6 dx gap in the first layer at the seam
/// between a root fillet and the chamber arc let a fluid particle into the wall
/// within 200 steps at 0.9 m/s. The band's probes alone missed the same seam's
/// 1.67 dx hole at 110 and 120 across (the region farther than 0.75 dx from every
/// wall particle there is a sliver about 0.7 x 0.15 dx, which the dx/4 grid can
/// miss), and a fluid particle went into the wall there at 0.2 m/s. Returns the
/// insertions.
long long fill_wall_gaps(Builder& b, const ValveGeometry& g, double dx, int layers,
                         const std::function<bool(double, double)>& add_wall) {
  const double min_gap = 0.75 * dx;
  std::vector<Vec2> points = first_layer_line(g, dx);
  {
    const ProbeGrid band(g, dx, layers * dx, dx, [&](double x, double y) {
      // Behind the fluid boundary (not just behind the walls' own surface, which
      // continues under the leaflet roots), and away from the leaflets.
      const auto q = g.query(x, y);
      return q.region == Region::wall && q.distance <= -0.4 * dx && q.distance >= -0.6 * dx &&
             g.leaflet_distance(0, x, y) > 0.5 * dx && g.leaflet_distance(1, x, y) > 0.5 * dx;
    });
    points.insert(points.end(), band.at.begin(), band.at.end());
  }
  const ProbeGrid probes(g, std::move(points), layers * dx, dx);
  std::vector<double> nearest(probes.at.size(), dx);
  for (std::size_t j = 0; j < b.ps.size(); ++j)
    if (b.ps.phase[j] == Phase::wall)
      probes.near(b.ps.x[j], b.ps.y[j], [&](std::uint32_t p, double r) {
        nearest[p] = std::min(nearest[p], r);
      });
  long long inserted = 0;
  for (;;) {
    const auto it = std::max_element(nearest.begin(), nearest.end());
    if (it == nearest.end() || *it < min_gap) break;
    const Vec2 q = probes.at[static_cast<std::size_t>(it - nearest.begin())];
    if (!add_wall(q.x, q.y)) break;
    probes.near(q.x, q.y, [&](std::uint32_t p, double r) { nearest[p] = std::min(nearest[p], r); });
    ++inserted;
  }
  return inserted;
}

/// Fill the gaps the seams leave in the chamber fluid (where the body-fitted arcs meet
/// the square lattice, and in the pockets under the leaflets): probes over the chamber
/// disc, each with the summation density
///   rho_c = sum_j m_j W(|x_c - x_j|)        (leaflet copies through their faces only)
/// of the particles around it. Repeatedly insert a fluid particle at the emptiest
/// probe while at least half a particle is missing there,
///   rho_c + m W(0) / 2 <= rho_lattice,
/// and no particle lies within 0.6 dx of it (a real gap, not a point between close
/// neighbours), i.e. the gap is rounded to the nearest whole particle, so the count
/// converges on the area / dx^2 the relaxation then spreads evenly. Returns the insertions.
long long fill_chamber_gaps(Builder& b, const ValveGeometry& g, double dx, double support,
                            const std::function<bool(double, double)>& fluid_site) {
  const double R = g.spec().chamber_radius, xc = g.chamber_x(), Lx = g.spec().length;
  const WendlandC2 k(support);
  const double m = b.rho0 * dx * dx, lattice = lattice_summation_density(b.rho0, dx, support);
  const auto frames = leaflet_frames(g);
  const ProbeGrid probes(g, dx, 0.0, support,
                         [&](double x, double y) { return std::hypot(x - xc, y) < R && fluid_site(x, y); });
  std::vector<double> rho(probes.at.size(), 0.0);
  std::vector<double> nearest(probes.at.size(), support);  // distance to the nearest particle of any kind
  auto deposit = [&](double x, double y, double mass, double code) {
    probes.near(x, y, [&](std::uint32_t p, double r) {
      nearest[p] = std::min(nearest[p], r);
      if (code > 0 && !sees_leaflet_copy(frames, code, probes.at[p].x, probes.at[p].y, Lx)) return;
      rho[p] += mass * k.W(r);
    });
  };
  for (std::size_t j = 0; j < b.ps.size(); ++j) deposit(b.ps.x[j], b.ps.y[j], b.ps.m[j], b.ps.face(j));
  const double min_gap = 0.6 * dx;
  long long inserted = 0;
  for (;;) {
    std::size_t best = probes.at.size();
    for (std::size_t p = 0; p < probes.at.size(); ++p)
      if (nearest[p] >= min_gap && (best == probes.at.size() || rho[p] < rho[best])) best = p;
    if (best == probes.at.size() || rho[best] + 0.5 * m * k.W(0.0) > lattice) break;
    const Vec2 p = probes.at[best];
    b.add(p.x, p.y, Phase::fluid, 0.0, {});
    deposit(p.x, p.y, m, 0.0);
    ++inserted;
  }
  return inserted;
}

}  // namespace

ParticleSet make_valve_particles(const ValveGeometry& g, double dx, int layers, double support, double rho0,
                                 ValveParticleCounts* counts) {
  const auto& s = g.spec();
  const double Z = s.half_width, R = s.chamber_radius, Lx = s.length, xc = g.chamber_x();
  const int columns = static_cast<int>(std::lround(Lx / dx));
  Builder b{{}, dx, rho0};
  ValveParticleCounts c;
  const double eps = 1e-9;
  auto fluid_site = [&](double x, double y) {
    const auto q = g.query(x, y);
    return q.region == Region::fluid && q.distance >= 0.5 * dx * (1 - eps);
  };
  // Fluid next to the chamber wall: body-fitted arcs at radius R - (l + 1/2) dx, as
  // many layers as the kernel support is wide plus one, spacing ~dx along each, in
  // the caps of the chamber beyond the channel strip (|y| > Z). They continue the
  // concentric wall arcs, so the fluid meets the curved wall exactly as it meets the
  // flat one.
  std::vector<Vec2> arc_fluid;
  const int fitted_layers = 2 * layers;
  for (int l = 0; l < fitted_layers; ++l) {
    const double r = R - (l + 0.5) * dx;
    if (r <= 0) break;
    const int n = static_cast<int>(std::lround(2 * std::numbers::pi * r / dx));
    for (int k = 0; k < n; ++k) {
      const double phi = 2 * std::numbers::pi * (k + 0.5) / n;
      const double x = xc + r * std::cos(phi), y = r * std::sin(phi);
      if (std::abs(y) <= Z || !fluid_site(x, y)) continue;
      arc_fluid.push_back({g.wrap_x(x), y});
    }
  }
  auto near_arc_fluid = [&](double x, double y) { return clashes(arc_fluid, x, y, 0.75 * dx, Lx); };
  // Elsewhere the square lattice aligned with the channel walls, rows
  // y = -Z + (j + 1/2) dx spanning the chamber, -R < y < R, without the sites that
  // clash (closer than 0.75 dx) with the body-fitted arcs.
  const int j_lo = static_cast<int>(std::floor((Z - R) / dx)), j_hi = static_cast<int>(std::ceil((Z + R) / dx));
  for (int j = j_lo; j <= j_hi; ++j)
    for (int i = 0; i < columns; ++i) {
      const double x = (i + 0.5) * dx, y = -Z + (j + 0.5) * dx;
      if (!fluid_site(x, y)) continue;
      if (std::abs(y) > Z - dx && std::hypot(x - xc, y) > R - (fitted_layers + 1) * dx && near_arc_fluid(x, y))
        continue;
      b.add(x, y, Phase::fluid, 0.0, {});
      ++c.fluid;
    }
  for (const Vec2& p : arc_fluid) {
    b.add(p.x, p.y, Phase::fluid, 0.0, {});
    ++c.fluid;
  }
  auto add_wall = [&](double x, double y) {
    const double d = g.wall_distance(x, y);
    if (d >= 0) return false;
    const auto q = g.query(x, y);
    b.add(x, y, Phase::wall, -d, q.leaflet ? Vec2{} : q.normal);
    ++c.wall;
    return true;
  };
  // Chamber wall: concentric arcs at R + (l + 1/2) dx, spacing ~dx along each,
  // beyond the channel strip (|y| > Z).
  std::vector<Vec2> arc_wall;
  for (int l = 0; l < layers; ++l) {
    const double r = R + (l + 0.5) * dx;
    const int n = static_cast<int>(std::lround(2 * std::numbers::pi * r / dx));
    for (int k = 0; k < n; ++k) {
      const double phi = 2 * std::numbers::pi * (k + 0.5) / n;
      const double x = xc + r * std::cos(phi), y = r * std::sin(phi);
      // Only where the arc is the nearest wall, at the layer's own depth (not past the
      // junctions or the fillets, where another piece is nearer).
      if (std::abs(y) > Z && g.nearest_wall_piece(x, y) == WallPiece::chamber &&
          std::abs(g.wall_distance(x, y) + (l + 0.5) * dx) < 0.25 * dx)
        arc_wall.push_back({g.wrap_x(x), y});
    }
  }
  // Root fillets: arcs about each fillet centre at r_f + (l + 1/2) dx, where the
  // fillet is the nearest wall at the layer's depth. Where the fillet meets the
  // leaflet's outer face tangentially, the first arc dips just under that face (less
  // than dx/4, closer to the face than the leaflet's first row at dx/2): that point
  // is kept, as a copy of the leaflet's pocket-side face (seen only through that
  // face, with its normal and its depth below it; fillet_seam). Without it the solid
  // behind the seam was 16 % short of particles (kernel-weighted, half a spacing
  // behind the surface) and the pocket fluid next to it 2.6 % short of the lattice
  // summation density at 50 across.
  struct SeamPoint {
    Vec2 at, normal;  // normal of the leaflet face, into the fluid
    double depth, face;
  };
  std::vector<SeamPoint> fillet_seam;
  const auto frames = leaflet_frames(g);
  if (s.root_fillet_radius > 0)
    for (int k = 0; k < 2; ++k) {
      const Vec2 c0 = g.fillet_centre(k);
      for (int l = 0; l < layers; ++l) {
        const double r = s.root_fillet_radius + (l + 0.5) * dx;
        const int n = static_cast<int>(std::lround(2 * std::numbers::pi * r / dx));
        for (int m = 0; m < n; ++m) {
          const double phi = 2 * std::numbers::pi * (m + 0.5) / n;
          const double x = c0.x + r * std::cos(phi), y = c0.y + r * std::sin(phi);
          const auto q = g.query(x, y);
          if (g.nearest_wall_piece(x, y) != WallPiece::fillet) continue;
          if (l == 0 && q.region == Region::leaflet) {
            for (int kl = 0; kl < 2; ++kl)
              if (g.leaflet_distance(kl, x, y) < 0 && g.leaflet_distance(kl, x, y) > -0.25 * dx)
                fillet_seam.push_back({{g.wrap_x(x), y}, q.normal, -g.leaflet_distance(kl, x, y),
                                       leaflet_face_code(kl, nearest_leaflet_face(frames[kl], c0.x, c0.y, Lx))});
            continue;
          }
          if (q.region != Region::wall || q.leaflet) continue;
          if (std::abs(g.wall_distance(x, y) + (l + 0.5) * dx) >= 0.25 * dx) continue;
          if (!clashes(arc_wall, x, y, 0.75 * dx, Lx)) arc_wall.push_back({g.wrap_x(x), y});
        }
      }
    }
  for (const Vec2& p : arc_wall) add_wall(p.x, p.y);
  for (const SeamPoint& p : fillet_seam) {
    b.add(p.at.x, p.at.y, Phase::wall, p.depth, p.normal);
    b.ps.set_face(b.ps.size() - 1, p.face);
    ++c.wall;
  }
  // Elsewhere the lattice continued into the walls, `layers` spacings deep: the
  // channel walls' rows and the fill of the junction corners, without the sites that
  // clash (closer than 0.75 dx) with the arcs.
  auto near_arc_wall = [&](double x, double y) { return clashes(arc_wall, x, y, 0.75 * dx, Lx); };
  for (int j = j_lo - layers - 1; j <= j_hi + layers + 1; ++j)
    for (int i = 0; i < columns; ++i) {
      const double x = (i + 0.5) * dx, y = -Z + (j + 0.5) * dx;
      const double d = g.wall_distance(x, y);
      if (d >= 0 || d < -layers * dx) continue;
      // Flat-wall rows stay whole; elsewhere (chamber, fillets, corners) the lattice
      // only fills what the arcs leave open.
      if (g.nearest_wall_piece(x, y) != WallPiece::flat && near_arc_wall(x, y)) continue;
      add_wall(x, y);
    }
  fill_wall_gaps(b, g, dx, layers, add_wall);
  // Leaflets: in the leaflet frame (a along the centre segment, t across), a lattice
  // of columns a = (i + 1/2) ds and rows t = -h + (j + 1/2) dt over the plate 0 < a < L,
  // and body-fitted half arcs over the round tip, radii h - (l + 1/2) dt about the
  // tip centre (continuing the plate's rows), points ~ds apart. (The lattice
  // continued into the cap left the front of the tip a spacing deep without solid at
  // odd row counts: the fluid there was 3.7 % short of the lattice summation density
  // at 75 across.) Every site carries one copy per face it is within reach of
  // (neighbors/leaflet_faces.hpp): upper and lower always, the tip and the root face
  // within `layers` spacings of them. The face copies carry the face normal and the
  // depth below it (quadratic ghost velocity); the tip and root copies use the
  // Shepard ghost (depth -1).
  const double h = 0.5 * s.leaflet_thickness, reach = layers * dx;
  struct Site {
    double a, t, area;
  };
  for (int k = 0; k < 2; ++k) {
    const Vec2 r0 = g.leaflet_root(k), r1 = g.leaflet_tip(k);
    const double L = std::hypot(r1.x - r0.x, r1.y - r0.y), buried = g.root_extension();
    const Vec2 e{(r1.x - r0.x) / L, (r1.y - r0.y) / L}, n{-e.y, e.x};
    const int ns = std::max(1, static_cast<int>(std::lround(L / dx)));
    const int nt = std::max(1, static_cast<int>(std::lround(s.leaflet_thickness / dx)));
    const double ds = L / ns, dt = s.leaflet_thickness / nt;
    std::vector<Site> sites;
    // Columns from the root to the tip, then behind the root over the buried wedge
    // (-b < a < 0; the part inside the wall is skipped below).
    for (int i = -static_cast<int>(std::ceil(buried / ds)); i < ns; ++i)
      if ((i + 0.5) * ds > -buried)
        for (int j = 0; j < nt; ++j) sites.push_back({(i + 0.5) * ds, -h + (j + 0.5) * dt, ds * dt});
    for (int l = 0;; ++l) {
      const double r = h - (l + 0.5) * dt;
      if (r < 0.25 * dt) break;  // odd row count: the centre row ends at the plate's last column
      const int na = std::max(1, static_cast<int>(std::lround(std::numbers::pi * r / ds)));
      for (int m = 0; m < na; ++m) {
        const double phi = std::numbers::pi * ((m + 0.5) / na - 0.5);
        sites.push_back({L + r * std::cos(phi), r * std::sin(phi), dt * std::numbers::pi * r / na});
      }
    }
    for (const Site& st : sites) {
      const double a = st.a, t = st.t;
      const double x = r0.x + a * e.x + t * n.x, y = r0.y + a * e.y + t * n.y;
      if (g.wall_distance(x, y) <= 0) continue;  // the root inside the wall is wall already
      auto add_copy = [&](LeafletFace f, Vec2 nrm, double depth) {
        b.add(g.wrap_x(x), y, Phase::wall, depth, nrm, st.area);  // mass of the area it stands for
        b.ps.set_face(b.ps.size() - 1, leaflet_face_code(k, f));
        ++c.leaflet;
        ++c.wall;
      };
      add_copy(LeafletFace::upper, n, h - t);
      add_copy(LeafletFace::lower, {-n.x, -n.y}, h + t);
      if (a > L - reach) add_copy(LeafletFace::tip, {}, -1.0);
      if (a < reach - buried) add_copy(LeafletFace::root, {}, -1.0);
    }
  }
  c.fluid += fill_chamber_gaps(b, g, dx, support, fluid_site);
  if (counts) *counts = c;
  return std::move(b.ps);
}

std::vector<LeafletFrame> leaflet_frames(const ValveGeometry& g) {
  std::vector<LeafletFrame> f;
  for (int k = 0; k < 2; ++k) {
    // The frame covers the whole solid: from its buried start (root - b e) to the tip.
    const Vec2 r0 = g.leaflet_solid_start(k), r1 = g.leaflet_tip(k);
    const double L = std::hypot(r1.x - r0.x, r1.y - r0.y);
    // Fluid on the two faces never interacts through the leaflet (cut_through; the
    // resolver keeps a leaflet at least a support minus a spacing thick, so with that
    // this only matters for a flexible leaflet bent against itself).
    f.push_back(straight_leaflet_frame(r0.x, r0.y, (r1.x - r0.x) / L, (r1.y - r0.y) / L, L));
  }
  return f;
}

NeighborList valve_neighbor_list(const ParticleSet& ps, const ValveGeometry& g, double support) {
  double ymax = 0;
  for (double y : ps.y) ymax = std::max(ymax, std::abs(y));
  return NeighborList(g.spec().length, -ymax - support, ymax + support, support, 0.0, leaflet_frames(g));
}

std::vector<double> summation_density(const ParticleSet& ps, const ValveGeometry& g, double support) {
  NeighborList nl = valve_neighbor_list(ps, g, support);
  nl.build(ps);
  return summation_density(ps, nl, support);
}

std::vector<double> summation_density(const ParticleSet& ps, const NeighborList& nl, double support) {
  const WendlandC2 k(support);
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(ps.size());
  std::vector<double> rho(ps.size(), 0.0);
  // (each particle's own sum: the same for any thread count)
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    double s = ps.m[i] * k.W(0.0);
    for_each_in_support(ps, nl, i, support * support,
                        [&](std::uint32_t j, double, double, double r2) { s += ps.m[j] * k.W(std::sqrt(r2)); });
    rho[i] = s;
  }
  return rho;
}

double lattice_summation_density(double rho0, double dx, double support) {
  const WendlandC2 k(support);
  const int n = static_cast<int>(std::ceil(support / dx)) + 1;
  double s = 0;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const double r = dx * std::hypot(i, j);
      if (r < support) s += rho0 * dx * dx * k.W(r);
    }
  return s;
}

double relax_fluid_lattice(ParticleSet& ps, const ValveGeometry& g, double dx, double support, int iterations,
                           double beta) {
  const WendlandC2 k(support);
  const double cap = 0.1 * dx;
  NeighborList nl = valve_neighbor_list(ps, g, support);
  std::vector<double> sx(ps.size()), sy(ps.size());
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(ps.size());
  for (int it = 0; it < iterations; ++it) {
    nl.build(ps);
    // (each particle's shift from its own sum: the same for any thread count)
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      sx[i] = sy[i] = 0;
      if (ps.phase[i] != Phase::fluid) continue;
      double gx = 0, gy = 0;
      for_each_in_support(ps, nl, i, support * support, [&](std::uint32_t j, double rx, double ry, double r2) {
        const double V = ps.m[j] / ps.rho[j], F = k.F(std::sqrt(r2));
        gx += V * F * rx;
        gy += V * F * ry;
      });
      store_capped_shift(sx, sy, i, -beta * support * support * gx, -beta * support * support * gy, cap);
    }
    apply_fluid_shifts(ps, g, dx, sx, sy);
  }
  return worst_density_near_boundaries(ps, g, dx, support);
}

void apply_fluid_shifts(ParticleSet& ps, const ValveGeometry& g, double dx, const std::vector<double>& sx,
                        const std::vector<double>& sy) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(ps.size());
  // (each particle moves on its own: the geometry's queries only read)
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    if (ps.phase[i] != Phase::fluid) continue;
    const double x = g.wrap_x(ps.x[i] + sx[i]), y = ps.y[i] + sy[i];
    const auto q = g.query(x, y);
    if (q.region == Region::fluid && q.distance >= 0.4 * dx) {
      ps.x[i] = x;
      ps.y[i] = y;
    }
  }
}

double worst_density_near_boundaries(const ParticleSet& ps, const ValveGeometry& g, double dx, double support) {
  const auto rho = summation_density(ps, g, support);
  const double lattice = lattice_summation_density(ps.rho.empty() ? 1.0 : ps.rho[0], dx, support);
  double worst = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.phase[i] == Phase::fluid && g.query(ps.x[i], ps.y[i]).distance < support)
      worst = std::max(worst, std::abs(rho[i] / lattice - 1.0));
  return worst;
}

}  // namespace dmhs
