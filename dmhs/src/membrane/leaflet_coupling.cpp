#include "membrane/leaflet_coupling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "neighbors/pair_visitor.hpp"

namespace dmhs::membrane {

namespace {

/// Bead normals N_i (unit, left of the chain direction) and their rates dN_i/dt:
/// with D = X_{i+1} - X_{i-1} (one-sided at the ends) and T = D / |D|,
///   dT/dt = (D' - T (T . D')) / |D|,   N = (-T_y, T_x),   dN/dt = (-dT_y/dt, dT_x/dt).
struct BeadNormals {
  std::vector<double> nx, ny, dnx, dny;
};

BeadNormals bead_normals(const MassSpringChain& c) {
  const std::size_t n = c.size();
  BeadNormals b;
  b.nx.resize(n);
  b.ny.resize(n);
  b.dnx.resize(n);
  b.dny.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i == 0 ? 0 : i - 1, hi = i + 1 == n ? n - 1 : i + 1;
    const double Dx = c.x[hi] - c.x[lo], Dy = c.y[hi] - c.y[lo];
    const double Vx = c.vx[hi] - c.vx[lo], Vy = c.vy[hi] - c.vy[lo];
    const double len = std::hypot(Dx, Dy), tx = Dx / len, ty = Dy / len;
    const double tv = tx * Vx + ty * Vy;
    const double dtx = (Vx - tx * tv) / len, dty = (Vy - ty * tv) / len;
    b.nx[i] = -ty;
    b.ny[i] = tx;
    b.dnx[i] = -dty;
    b.dny[i] = dtx;
  }
  return b;
}

}  // namespace

LeafletCoupling::LeafletCoupling(std::vector<MassSpringChain> chains, const std::vector<LeafletFrame>& rest_frames,
                                 const ParticleSet& ps, LeafletCouplingParams p)
    : chains_(std::move(chains)), rest_(rest_frames), p_(p) {
  if (chains_.size() != rest_.size()) throw std::invalid_argument("one rest frame per leaflet chain");
  if (p_.substeps < 1) throw std::invalid_argument("leaflet coupling needs at least one chain step per fluid step");
  box_.resize(chains_.size());
  // Rest arc positions a_i of the beads along their frames.
  std::vector<std::vector<double>>& bead_a = bead_a_;
  bead_a.resize(chains_.size());
  for (std::size_t k = 0; k < chains_.size(); ++k) {
    const auto& c = chains_[k];
    const auto& f = rest_[k];
    for (std::size_t i = 0; i < c.size(); ++i) bead_a[k].push_back((c.x[i] - f.x0) * f.ex + (c.y[i] - f.y0) * f.ey);
    for (std::size_t i = 1; i < c.size(); ++i)
      if (!(bead_a[k][i] > bead_a[k][i - 1])) throw std::invalid_argument("leaflet chain not ordered along its frame");
    ffx_.emplace_back(c.size(), 0.0);
    ffy_.emplace_back(c.size(), 0.0);
    seen_vx_.emplace_back(c.vx);
    seen_vy_.emplace_back(c.vy);
    for (auto* v : {&owed_x_, &owed_y_, &react_x_, &react_y_}) v->emplace_back(c.size(), 0.0);
    std::vector<double> clr(c.size(), p_.wall_clearance);
    if (p_.walls)
      for (std::size_t i = 0; i < c.size(); ++i)
        clr[i] = std::min(clr[i], 0.9 * std::max(0.0, p_.walls->wall_distance(c.x[i], c.y[i])));
    clearance_.push_back(std::move(clr));
    wall_seen_.emplace_back(c.size(), std::array<double, 3>{0.0, 0.0, -std::numeric_limits<double>::infinity()});
  }
  // Anchor every copy: its rest (a, s) and the bead pair that brackets a.
  int max_id = -1;
  for (auto id : ps.id) max_id = std::max(max_id, static_cast<int>(id));
  anchor_.assign(static_cast<std::size_t>(max_id + 1), Anchor{});
  for (std::size_t q = 0; q < ps.size(); ++q) {
    if (ps.phase[q] != Phase::wall || ps.face(q) == 0.0) continue;
    const int k = (static_cast<int>(ps.face(q)) - 1) / 4;
    if (k < 0 || k >= static_cast<int>(chains_.size())) continue;
    const auto& f = rest_[static_cast<std::size_t>(k)];
    const auto& a_b = bead_a[static_cast<std::size_t>(k)];
    const double dx = periodic_dx(ps.x[q], f.x0, p_.period), dy = ps.y[q] - f.y0;
    const double a = dx * f.ex + dy * f.ey, s = -dx * f.ey + dy * f.ex;
    const auto it = std::upper_bound(a_b.begin(), a_b.end(), a);
    const std::size_t i = static_cast<std::size_t>(
        std::clamp<std::ptrdiff_t>(it - a_b.begin() - 1, 0, static_cast<std::ptrdiff_t>(a_b.size()) - 2));
    const double w = (a - a_b[i]) / (a_b[i + 1] - a_b[i]);
    anchor_[static_cast<std::size_t>(ps.id[q])] = {k, static_cast<int>(i), w, s, std::clamp(w, 0.0, 1.0)};
  }
  chain_forces();
}

void LeafletCoupling::chain_forces() {
  for (auto& c : chains_) internal_forces(c);
  contacts_ = 0;
  const double rc = p_.contact_distance, kc = p_.contact_stiffness;
  if (!(rc > 0 && kc > 0)) return;
  // Leaflet-leaflet: f_a = 2 k_c (r_c - r) (X_a - X_b) / r, f_b = -f_a.
  // Two prefilters skip what cannot touch, without changing any force: chains whose
  // bounding boxes lie r_c or more apart (an open valve: every pair), and pairs with
  // dx^2 + dy^2 >= r_c^2 (1 + 1e-12) (the margin covers the rounding of the squares
  // against hypot, so that every pair with hypot < r_c is still evaluated as before).
  const double rc2 = rc * rc * (1.0 + 1e-12);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < chains_.size(); ++k) {
    const auto& c = chains_[k];
    auto& b = box_[k];  // x_min, x_max, y_min, y_max
    if (c.size() == 0) {
      b = {kInf, -kInf, kInf, -kInf};  // apart from everything
      continue;
    }
    b = {c.x[0], c.x[0], c.y[0], c.y[0]};
    for (std::size_t i = 1; i < c.size(); ++i) {
      b[0] = std::min(b[0], c.x[i]);
      b[1] = std::max(b[1], c.x[i]);
      b[2] = std::min(b[2], c.y[i]);
      b[3] = std::max(b[3], c.y[i]);
    }
  }
  for (std::size_t k = 0; k < chains_.size(); ++k)
    for (std::size_t m = k + 1; m < chains_.size(); ++m) {
      auto& A = chains_[k];
      auto& B = chains_[m];
      const auto& a = box_[k];
      const auto& b = box_[m];
      const double gap_x = std::max({0.0, a[0] - b[1], b[0] - a[1]}), gap_y = std::max({0.0, a[2] - b[3], b[2] - a[3]});
      if (gap_x * gap_x + gap_y * gap_y >= rc2) continue;
      for (std::size_t i = 0; i < A.size(); ++i)
        for (std::size_t j = 0; j < B.size(); ++j) {
          if (A.fixed[i] && B.fixed[j]) continue;
          const double dx = A.x[i] - B.x[j], dy = A.y[i] - B.y[j];
          if (dx * dx + dy * dy >= rc2) continue;
          const double r = std::hypot(dx, dy);
          if (r >= rc || r == 0) continue;
          const double f = 2.0 * kc * (rc - r) / r;
          A.fx[i] += f * dx;
          A.fy[i] += f * dy;
          B.fx[j] -= f * dx;
          B.fy[j] -= f * dy;
          ++contacts_;
        }
    }
  // Leaflet-wall: the same law against the wall distance d, along its gradient.
  // The distance to the walls is 1-Lipschitz, d(X) >= d(X_seen) - |X - X_seen|: a bead
  // whose last evaluated distance, less the way it has moved since, still clears its
  // range by a margin cannot touch, and is skipped without evaluating d (a bead of an
  // open leaflet moves ~1e-5 of the range per chain step; d costs two nearest-point
  // searches, serial, 5 chain steps per fluid step). Every bead that the full
  // evaluation would find in range is still evaluated as before.
  if (!p_.walls) return;
  const double e = 1e-3 * rc;
  for (std::size_t k = 0; k < chains_.size(); ++k) {
    auto& c = chains_[k];
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (c.fixed[i]) continue;
      const double clr = clearance_[k][i];
      auto& seen = wall_seen_[k][i];
      const double room = seen[2] - clr - 1e-9 * (1.0 + std::abs(seen[2]));  // [m] (margin: the rounding of d)
      const double mx = c.x[i] - seen[0], my = c.y[i] - seen[1];
      if (room > 0 && mx * mx + my * my < room * room) continue;
      const double d = p_.walls->wall_distance(c.x[i], c.y[i]);
      seen = {c.x[i], c.y[i], d};
      if (d >= clr) continue;
      const double gx = (p_.walls->wall_distance(c.x[i] + e, c.y[i]) - p_.walls->wall_distance(c.x[i] - e, c.y[i])) / (2 * e);
      const double gy = (p_.walls->wall_distance(c.x[i], c.y[i] + e) - p_.walls->wall_distance(c.x[i], c.y[i] - e)) / (2 * e);
      const double g = std::hypot(gx, gy);
      if (g == 0) continue;
      const double f = 2.0 * kc * (clr - d) / g;
      c.fx[i] += f * gx;
      c.fy[i] += f * gy;
      ++contacts_;
    }
  }
}

void LeafletCoupling::kick(double h) {
  const bool impedance = p_.impedance_rate > 0;
  for (std::size_t k = 0; k < chains_.size(); ++k) {
    auto& c = chains_[k];
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (c.fixed[i]) continue;
      if (impedance) {  // recorded; advance() applies it
        owed_x_[k][i] += h * ffx_[k][i];
        owed_y_[k][i] += h * ffy_[k][i];
        continue;
      }
      c.vx[i] += h * ffx_[k][i] / c.mass[i];
      c.vy[i] += h * ffy_[k][i] / c.mass[i];
    }
  }
}

void LeafletCoupling::impedance_kick(double h, double inv_dt) {
  // V' = (V + h (f + G) / M + a V_seen) / (1 + a), a = h zeta, G = owed / dt the
  // recorded fluid impulse as a force; the impedance term's impulse -a M (V' - V_seen)
  // is kept for the fluid (return_reaction).
  const double a = h * p_.impedance_rate;
  for (std::size_t k = 0; k < chains_.size(); ++k) {
    auto& c = chains_[k];
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (c.fixed[i]) continue;
      const double M = c.mass[i], q = h / M;
      const double vx = (c.vx[i] + q * (c.fx[i] + inv_dt * owed_x_[k][i]) + a * seen_vx_[k][i]) / (1.0 + a);
      const double vy = (c.vy[i] + q * (c.fy[i] + inv_dt * owed_y_[k][i]) + a * seen_vy_[k][i]) / (1.0 + a);
      react_x_[k][i] -= a * M * (vx - seen_vx_[k][i]);
      react_y_[k][i] -= a * M * (vy - seen_vy_[k][i]);
      c.vx[i] = vx;
      c.vy[i] = vy;
    }
  }
}

void LeafletCoupling::advance(double dt) {
  int substeps = p_.substeps;
  if (p_.chain_dt_limit > 0)
    substeps = std::max(substeps, static_cast<int>(std::ceil(dt / p_.chain_dt_limit - 1e-9)));
  const double h = dt / substeps;
  if (p_.impedance_rate > 0) {
    // The same velocity-Verlet steps with the fluid's recorded impulse as a constant
    // force and the impedance term in every half kick; the record is used up.
    const double inv_dt = 1.0 / dt;
    for (int s = 0; s < substeps; ++s) {
      impedance_kick(0.5 * h, inv_dt);
      for (auto& c : chains_) drift(c, h);
      chain_forces();
      impedance_kick(0.5 * h, inv_dt);
    }
    for (std::size_t k = 0; k < chains_.size(); ++k) {
      std::fill(owed_x_[k].begin(), owed_x_[k].end(), 0.0);
      std::fill(owed_y_[k].begin(), owed_y_[k].end(), 0.0);
    }
    return;
  }
  // Velocity Verlet over all chains at once (contact couples them).
  for (int s = 0; s < substeps; ++s) {
    for (auto& c : chains_) {
      membrane::kick(c, 0.5 * h);
      drift(c, h);
    }
    chain_forces();
    for (auto& c : chains_) membrane::kick(c, 0.5 * h);
  }
}

void LeafletCoupling::place_copies(ParticleSet& ps, const std::vector<std::uint32_t>* walls) const {
  std::vector<BeadNormals> normals;
  for (const auto& c : chains_) normals.push_back(bead_normals(c));
  const std::size_t n = walls ? walls->size() : ps.size();
  const double L = p_.period;
#pragma omp parallel for schedule(static, 256)
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t q = walls ? (*walls)[r] : r;
    if (ps.phase[q] != Phase::wall || ps.face(q) == 0.0) continue;
    const Anchor& an = anchor_[static_cast<std::size_t>(ps.id[q])];
    if (an.leaflet < 0) continue;
    const std::size_t k = static_cast<std::size_t>(an.leaflet);
    const auto& c = chains_[k];
    const auto& N = normals[k];
    const std::size_t i = static_cast<std::size_t>(an.bead), j = i + 1;
    const double w0 = 1.0 - an.w, w1 = an.w, s = an.s;
    double x = w0 * (c.x[i] + s * N.nx[i]) + w1 * (c.x[j] + s * N.nx[j]);
    x = std::fmod(x, L);
    if (x < 0) x += L;
    ps.x[q] = x;
    ps.y[q] = w0 * (c.y[i] + s * N.ny[i]) + w1 * (c.y[j] + s * N.ny[j]);
    // The bead's velocity as the chain steps left it, without the fluid's half kick
    // still to come; fixed beads do not move. Predicting that kick (V + dt/2 F / M,
    // until session 27) fed the fluid's force on a bead back into the wall velocity
    // the fluid sees within the same step, a loop whose gain grows as dt / M: at 100
    // across it drove the hard valve's half-mass tip beads (fluid speed next to a tip
    // 2 ms from rest 0.52 m/s at dt = 6.04e-6 s, 0.08 at 2.0e-6 s; with the bead
    // velocity alone 0.10 at 6.04e-6 s; scene/resolve.cpp). The wall acceleration
    // (bx, by) stays zero for the same reason: the bead's acceleration in the ghost
    // pressure made a leaflet lighter than the fluid it displaces unstable (the
    // explicit added-mass instability, see the header).
    auto vel = [&](std::size_t b, bool ycomp) {
      if (c.fixed[b]) return 0.0;
      return ycomp ? c.vy[b] : c.vx[b];
    };
    // Velocity with the clamped weights: a tip-cap copy moves with the tip bead (header).
    const double v0 = 1.0 - an.wv, v1 = an.wv;
    ps.vx[q] = v0 * (vel(i, false) + s * N.dnx[i]) + v1 * (vel(j, false) + s * N.dnx[j]);
    ps.vy[q] = v0 * (vel(i, true) + s * N.dny[i]) + v1 * (vel(j, true) + s * N.dny[j]);
    ps.bx[q] = ps.by[q] = 0.0;
  }
}

void LeafletCoupling::gather_fluid_forces(const ParticleSet& ps, const std::vector<std::uint32_t>* walls) {
  for (std::size_t k = 0; k < chains_.size(); ++k) {
    std::fill(ffx_[k].begin(), ffx_[k].end(), 0.0);
    std::fill(ffy_[k].begin(), ffy_[k].end(), 0.0);
    seen_vx_[k] = chains_[k].vx;  // the copies moved with these (place_copies)
    seen_vy_[k] = chains_[k].vy;
  }
  const std::size_t n = walls ? walls->size() : ps.size();
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t q = walls ? (*walls)[r] : r;
    if (ps.phase[q] != Phase::wall || ps.face(q) == 0.0) continue;
    const Anchor& an = anchor_[static_cast<std::size_t>(ps.id[q])];
    if (an.leaflet < 0) continue;
    const std::size_t k = static_cast<std::size_t>(an.leaflet), i = static_cast<std::size_t>(an.bead);
    const double Fx = ps.m[q] * ps.ax[q], Fy = ps.m[q] * ps.ay[q];
    ffx_[k][i] += (1.0 - an.wv) * Fx;  // the velocity's weights: no lever at the caps
    ffy_[k][i] += (1.0 - an.wv) * Fy;
    ffx_[k][i + 1] += an.wv * Fx;
    ffy_[k][i + 1] += an.wv * Fy;
  }
}

void LeafletCoupling::return_reaction(ParticleSet& ps, const NeighborList& nl, double rc) {
  if (!(p_.impedance_rate > 0)) return;
  const double rc2 = rc * rc;
  // Pass 1: the fluid neighbours of every copy, and each bead's total weight over its
  // copies that have some (the weights the fluid force is gathered with).
  auto& weight = reaction_weight_;
  weight.resize(chains_.size());
  for (std::size_t k = 0; k < chains_.size(); ++k) weight[k].assign(chains_[k].size(), 0.0);
  auto& wet = wet_copies_;  // copies with fluid within rc, and their counts
  auto& count = wet_counts_;
  wet.clear();
  count.clear();
  // (The list's wall particles in index order: the copies are among them.)
  const std::vector<std::uint32_t>& walls = nl.wall_particles();
  for (const std::uint32_t q : walls) {
    if (ps.phase[q] != Phase::wall || ps.face(q) == 0.0) continue;
    const Anchor& an = anchor_[static_cast<std::size_t>(ps.id[q])];
    if (an.leaflet < 0) continue;
    int n = 0;
    for_each_in_support(ps, nl, q, rc2, [&](std::uint32_t j, double, double, double) { n += ps.phase[j] == Phase::fluid; });
    if (n == 0) continue;
    wet.push_back(static_cast<std::uint32_t>(q));
    count.push_back(n);
    const std::size_t k = static_cast<std::size_t>(an.leaflet), i = static_cast<std::size_t>(an.bead);
    weight[k][i] += 1.0 - an.wv;
    weight[k][i + 1] += an.wv;
  }
  // Pass 2: copy q carries sum_b w_qb R_b / W_b of its beads' impulses R; the fluid
  // within its reach gets minus that, in equal shares.
  for (std::size_t m = 0; m < wet.size(); ++m) {
    const std::size_t q = wet[m];
    const Anchor& an = anchor_[static_cast<std::size_t>(ps.id[q])];
    const std::size_t k = static_cast<std::size_t>(an.leaflet), i = static_cast<std::size_t>(an.bead);
    double cx = 0, cy = 0;
    for (const auto& [b, w] : {std::pair{i, 1.0 - an.wv}, std::pair{i + 1, an.wv}})
      if (w > 0 && weight[k][b] > 0) {
        cx += w * react_x_[k][b] / weight[k][b];
        cy += w * react_y_[k][b] / weight[k][b];
      }
    const double share_x = cx / count[m], share_y = cy / count[m];
    for_each_in_support(ps, nl, q, rc2, [&](std::uint32_t j, double, double, double) {
      if (ps.phase[j] != Phase::fluid) return;
      ps.vx[j] -= share_x / ps.m[j];
      ps.vy[j] -= share_y / ps.m[j];
    });
  }
  for (std::size_t k = 0; k < chains_.size(); ++k)
    for (std::size_t b = 0; b < chains_[k].size(); ++b)
      if (weight[k][b] > 0) react_x_[k][b] = react_y_[k][b] = 0.0;
}

std::vector<LeafletFrame> LeafletCoupling::frames() const {
  std::vector<LeafletFrame> out = rest_;
  for (std::size_t k = 0; k < chains_.size(); ++k) {
    const auto& c = chains_[k];
    const auto& a = bead_a_[k];
    // The root of the centre line (a = 0) on the bead pair that brackets it, then the
    // beads beyond it up to the tip.
    const auto it = std::upper_bound(a.begin(), a.end(), 0.0);
    const std::size_t i = static_cast<std::size_t>(
        std::clamp<std::ptrdiff_t>(it - a.begin() - 1, 0, static_cast<std::ptrdiff_t>(a.size()) - 2));
    const double w = (0.0 - a[i]) / (a[i + 1] - a[i]);
    std::vector<double> px{(1 - w) * c.x[i] + w * c.x[i + 1]}, py{(1 - w) * c.y[i] + w * c.y[i + 1]};
    for (std::size_t b = 0; b < c.size(); ++b)
      if (a[b] > 0) {
        px.push_back(c.x[b]);
        py.push_back(c.y[b]);
      }
    out[k].set_centre_line(std::move(px), std::move(py));
    out[k].cut_through = true;
  }
  return out;
}

std::array<double, 2> LeafletCoupling::fluid_force(std::size_t k) const {
  std::array<double, 2> f{0, 0};
  for (std::size_t i = 0; i < chains_[k].size(); ++i)
    if (!chains_[k].fixed[i]) {
      f[0] += ffx_[k][i];
      f[1] += ffy_[k][i];
    }
  return f;
}

std::array<double, 2> LeafletCoupling::momentum() const {
  std::array<double, 2> p{0, 0};
  for (const auto& c : chains_)
    for (std::size_t i = 0; i < c.size(); ++i)
      if (!c.fixed[i]) {
        p[0] += c.mass[i] * c.vx[i];
        p[1] += c.mass[i] * c.vy[i];
      }
  for (std::size_t k = 0; k < chains_.size(); ++k)
    for (std::size_t i = 0; i < chains_[k].size(); ++i) {
      p[0] += owed_x_[k][i] - react_x_[k][i];
      p[1] += owed_y_[k][i] - react_y_[k][i];
    }
  return p;
}

double LeafletCoupling::minimum_gap() const {
  double g = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < chains_.size(); ++k)
    for (std::size_t m = k + 1; m < chains_.size(); ++m)
      for (std::size_t i = 0; i < chains_[k].size(); ++i)
        for (std::size_t j = 0; j < chains_[m].size(); ++j)
          g = std::min(g, std::hypot(chains_[k].x[i] - chains_[m].x[j], chains_[k].y[i] - chains_[m].y[j]));
  return g;
}

bool LeafletCoupling::beads_within(double r) const {
  const double r2 = r * r;
  for (std::size_t k = 0; k < chains_.size(); ++k)
    for (std::size_t m = k + 1; m < chains_.size(); ++m) {
      const auto &a = chains_[k], &b = chains_[m];
      if (a.size() == 0 || b.size() == 0) continue;
      const auto [ax0, ax1] = std::minmax_element(a.x.begin(), a.x.end());
      const auto [ay0, ay1] = std::minmax_element(a.y.begin(), a.y.end());
      const auto [bx0, bx1] = std::minmax_element(b.x.begin(), b.x.end());
      const auto [by0, by1] = std::minmax_element(b.y.begin(), b.y.end());
      if (*bx0 - *ax1 >= r || *ax0 - *bx1 >= r || *by0 - *ay1 >= r || *ay0 - *by1 >= r) continue;
      for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = 0; j < b.size(); ++j) {
          const double dx = a.x[i] - b.x[j], dy = a.y[i] - b.y[j];
          if (dx * dx + dy * dy < r2) return true;
        }
    }
  return false;
}

std::vector<double> LeafletCoupling::state() const {
  std::vector<double> s;
  for (std::size_t k = 0; k < chains_.size(); ++k)
    for (const auto* v : state_arrays(*this, k)) s.insert(s.end(), v->begin(), v->end());
  return s;
}

void LeafletCoupling::set_state(const std::vector<double>& s) {
  std::size_t need = 0;
  for (std::size_t k = 0; k < chains_.size(); ++k) need += state_arrays(*this, k).size() * chains_[k].size();
  if (s.size() != need) throw std::runtime_error("checkpoint: leaflet state does not match the scene's chains");
  std::size_t o = 0;
  for (std::size_t k = 0; k < chains_.size(); ++k)
    for (auto* v : state_arrays(*this, k)) {
      std::copy(s.begin() + static_cast<std::ptrdiff_t>(o), s.begin() + static_cast<std::ptrdiff_t>(o + v->size()),
                v->begin());
      o += v->size();
    }
  chain_forces();
}

}  // namespace dmhs::membrane
