#include "integrator/simulation.hpp"

#include "core/deterministic_reduce.hpp"
#include "core/thread_share.hpp"
#include "membrane/leaflet_chain.hpp"
#include "particles/valve_particles.hpp"
#include <algorithm>
#include <cmath>
#include <limits>
#include <ranges>

namespace dmhs {

namespace {
/// Neighbour list whose cell grid spans every particle (walls included) plus a cell.
NeighborList neighbor_list_for(const ResolvedScene& rs, const DomainShape& shape, const ParticleSet& ps) {
  double ymax = rs.scene.channel.half_width;
  for (double y : ps.y) ymax = std::max(ymax, std::abs(y));
  ymax += rs.derived.dx + rs.derived.support;
  return NeighborList(rs.derived.length, -ymax, ymax, rs.derived.support, rs.derived.skin,
                      shape.valve() ? leaflet_frames(*shape.valve()) : std::vector<LeafletFrame>{});
}
/// The flexible leaflets of a valve scene with membrane.model = "mass_spring".
std::optional<membrane::LeafletCoupling> leaflets_for(const ResolvedScene& rs, const DomainShape& shape,
                                                      const ParticleSet& ps) {
  if (!shape.valve() || !shape.flexible_leaflets()) return std::nullopt;
  // The root fillet (geometry/valve_geometry.hpp) is a fixed wall fitted to the
  // leaflet's outer face up to its tangent point; the leaflet is held straight up to
  // half a spacing beyond it (more beads fixed), so the fillet never parts from it.
  const ValveGeometry& g = *shape.valve();
  const std::vector<LeafletFrame> frames = leaflet_frames(g);
  std::vector<membrane::MassSpringChain> chains;
  for (int k = 0; k < 2; ++k) {
    auto c = membrane::clamped_chain(membrane::leaflet_chain_spec(rs, k));
    c.k.bond_damping = rs.derived.membrane.bond_damping;  // the coupled leaflet's dashpots
    c.k.hinge_damping = rs.derived.membrane.hinge_damping;
    if (g.spec().root_fillet_radius > 0) {
      const LeafletFrame& f = frames[static_cast<std::size_t>(k)];
      auto arc = [&](double x, double y) { return (x - f.x0) * f.ex + (y - f.y0) * f.ey; };
      const Vec2 fc = g.fillet_centre(k);
      const double a_fix = arc(fc.x, fc.y) + 0.5 * rs.derived.dx;
      for (std::size_t i = 0; i + 1 < c.size(); ++i)
        if (arc(c.x[i], c.y[i]) <= a_fix) c.fixed[i] = 1;
    }
    chains.push_back(std::move(c));
  }
  const MembraneDerived& m = rs.derived.membrane;
  membrane::LeafletCouplingParams p;
  p.contact_distance = m.contact_distance;
  p.contact_stiffness = m.contact_stiffness;
  p.wall_clearance = m.wall_clearance;
  p.substeps = m.substeps;
  p.chain_dt_limit = m.dt_limit;
  p.period = rs.derived.length;
  p.impedance_rate = m.impedance_rate;
  p.walls = shape.valve();
  return membrane::LeafletCoupling(std::move(chains), frames, ps, p);
}

/// The crossing monitor of a scene: reach one support, the leaflet plate's half
/// thickness, the guard's tolerance of a quarter spacing.
LeafletCrossings crossings_for(const ResolvedScene& rs) {
  return {rs.derived.length, rs.derived.support, 0.5 * rs.scene.valve.leaflet_thickness, 0.25 * rs.derived.dx};
}

}  // namespace

Simulation::Simulation(const ResolvedScene& rs, const std::function<double(double)>& initial_u)
    : rs_(rs),
      shape_(rs),
      ps_(make_initial_particles(rs, shape_, initial_u, &setup_)),
      nl_(neighbor_list_for(rs, shape_, ps_)),
      forcing_(rs),
      leaflets_(leaflets_for(rs, shape_, ps_)),
      crossings_(crossings_for(rs)),
      continuity_(rs.scene.numerics.density == DensityMethod::continuity) {
  start();
}

Simulation::Simulation(const ResolvedScene& rs, ParticleSet ps, std::optional<membrane::LeafletCoupling> leaflets)
    : rs_(rs),
      shape_(rs),
      ps_(std::move(ps)),
      nl_(neighbor_list_for(rs, shape_, ps_)),
      forcing_(rs),
      leaflets_(std::move(leaflets)),
      crossings_(crossings_for(rs)),
      continuity_(rs.scene.numerics.density == DensityMethod::continuity) {
  start();
}

void Simulation::start() {
  const TermRegistry registry = builtin_terms();
  for (const auto& name : terms_for(rs_)) terms_.push_back(registry.create(name, rs_));
  // Half rows unless a term sums whole neighbourhoods (the outputs use half sweeps).
  nl_.set_full_rows(std::any_of(terms_.begin(), terms_.end(), [](const auto& t) { return t->needs_full_rows(); }));
  // Fluid windows where a term sweeps through them; the rows without fluid pairs where
  // no term reads them there (the outputs' sweeps take the windows too).
  auto reads = [&](FluidPairs how) {
    return std::any_of(terms_.begin(), terms_.end(), [how](const auto& t) { return t->fluid_pairs() == how; });
  };
  nl_.set_fluid_windows(rs_.scene.numerics.fluid_windows && reads(FluidPairs::windows), !reads(FluidPairs::rows));
  choose_regime();
  update_neighbors(true);
  density_stage(rs_.derived.dt, false);
  force_stage(rs_.derived.dt);
  watch_crossings();
}

void Simulation::choose_regime() {
  const DerivedParameters& d = rs_.derived;
  regime_dt_ = d.dt;
  if (leaflets_ && d.film_gap > 0 && d.dt_apart > d.dt &&
      !leaflets_->beads_within(d.film_gap + rs_.scene.valve.leaflet_thickness))
    regime_dt_ = d.dt_apart;
  transport_scale_ = regime_dt_ == d.dt ? 1.0 : d.dt / regime_dt_;
}

double Simulation::next_step_size() {
  choose_regime();
  return regime_dt_;
}

void Simulation::watch_crossings() {
  if (!shape_.valve() && !leaflets_) return;
  crossings_.update(ps_, leaflets_ ? leaflets_->frames() : nl_.leaflets(), t_, &nl_);
}

std::array<double, 2> Simulation::momentum() const {
  const std::size_t n = ps_.size();
  std::array<double, 2> p{
      deterministic_sum(n, [&](std::size_t i) { return ps_.phase[i] == Phase::fluid ? ps_.m[i] * ps_.vx[i] : 0.0; }),
      deterministic_sum(n, [&](std::size_t i) { return ps_.phase[i] == Phase::fluid ? ps_.m[i] * ps_.vy[i] : 0.0; })};
  if (leaflets_) {
    const auto q = leaflets_->momentum();
    p[0] += q[0];
    p[1] += q[1];
  }
  return p;
}

std::vector<std::string> Simulation::term_names() const {
  std::vector<std::string> n;
  for (const auto& t : terms_) n.push_back(t->name());
  return n;
}

void Simulation::update_neighbors(bool force) {
  if (!force && !nl_.needs_rebuild(ps_)) return;
  if (leaflets_) nl_.set_leaflets(leaflets_->frames());
  // Re-sort by cell through the step's scratch (idle between steps): n doubles for the
  // copy, then the order.
  const std::size_t n = ps_.size();
  std::uint32_t* order = scratch_.indices_after(n, n);
  nl_.cell_order(ps_, order);
  ps_.permute(order, scratch_.doubles(n));
  nl_.build(ps_);
}

void Simulation::density_stage(double dt, bool integrate) {
  const std::size_t n = ps_.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) ps_.drho[i] = 0.0;
  window_weights_.expire();  // (the particles have moved since they were kept)
  const StepContext ctx = context(dt, forcing_.gx(t_));
  for (auto& term : terms_)
    if (term->stage() == Stage::density) term->apply(ps_, ctx);
  if (integrate) {
    const bool continuity = continuity_;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (continuity && ps_.phase[i] == Phase::fluid) ps_.rho[i] += dt * ps_.drho[i];
      ps_.ax[i] = ps_.ay[i] = 0.0;  // (dead since the kick: the density terms' scratch)
    }
  }
}

void Simulation::force_stage(double dt, bool cleared) {
  const std::size_t n = ps_.size();
  if (!cleared) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) ps_.ax[i] = ps_.ay[i] = 0.0;
  }
  gx_ = forcing_.gx(t_);
  const StepContext ctx = context(dt, gx_);
  for (auto& term : terms_)
    if (term->stage() == Stage::force) term->apply(ps_, ctx);
  window_weights_.expire();
  if (leaflets_) leaflets_->gather_fluid_forces(ps_, &nl_.wall_particles());
}

void Simulation::step(double dt) {
  const std::size_t n = ps_.size();
  const double half = 0.5 * dt;
  const double L = shape_.length();
  // The drift's velocities for the skin test (NeighborList::add_fluid_drift): their
  // largest distance from the centre of the last drift's velocity box, and this
  // drift's box (the next centre). The loop runs cell by cell over the build's cells
  // (the set is sorted by cell at each build), so that each cell's velocity box is
  // reported too (NeighborList::add_cell_drift: centre and half diagonal); the whole
  // set's bound alone would be the fluid's full velocity spread for every pair.
  constexpr double inf = std::numeric_limits<double>::infinity();
  double tx_min = inf, tx_max = -inf, ty_min = inf, ty_max = -inf, r2 = 0;
  const double cx = drift_cx_, cy = drift_cy_;
  const bool by_cells = nl_.sorted_for(ps_);
  constexpr std::size_t kChunk = 1024;  // (a set not sorted by cell: chunks of particles)
  const std::size_t groups = by_cells ? nl_.cells() : (n + kChunk - 1) / kChunk;
  // Each thread drifts the cells whose first particle lies in its equal share of the
  // particles (the cells' counts differ -- the valve's chamber and leaflets -- and
  // halves of the cells gave one thread 15 % more).
  auto first_group_from = [&](std::size_t particle) -> std::size_t {
    if (!by_cells) return (particle + kChunk - 1) / kChunk;
    std::size_t lo = 0, hi = groups;  // the first cell c with cell_begin(c) >= particle
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (nl_.cell_begin(static_cast<std::uint32_t>(mid)) < particle) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  };
#pragma omp parallel reduction(min : tx_min, ty_min) reduction(max : tx_max, ty_max, r2)
  for (const ThreadShare share = thread_share(n);
       std::size_t g : std::views::iota(first_group_from(share.begin), share.end == n ? groups : first_group_from(share.end))) {
    const std::uint32_t c = static_cast<std::uint32_t>(g);
    const std::size_t first = by_cells ? nl_.cell_begin(c) : g * kChunk;
    const std::size_t last = by_cells ? nl_.cell_end(c) : std::min(n, first + kChunk);
    double bx_min = inf, bx_max = -inf, by_min = inf, by_max = -inf;  // this cell's box
    for (std::size_t i = first; i < last; ++i) {
      if (ps_.phase[i] != Phase::fluid) continue;
      ps_.vx[i] += half * ps_.ax[i];
      ps_.vy[i] += half * ps_.ay[i];
      // Transport velocity v~ = v^{n+1/2} + dt/2 b^n (b = 0 without the transport-velocity term).
      const double tx = ps_.vx[i] + half * ps_.bx[i], ty = ps_.vy[i] + half * ps_.by[i];
      bx_min = std::min(bx_min, tx);
      bx_max = std::max(bx_max, tx);
      by_min = std::min(by_min, ty);
      by_max = std::max(by_max, ty);
      r2 = std::max(r2, (tx - cx) * (tx - cx) + (ty - cy) * (ty - cy));
      double x = ps_.x[i] + dt * tx;
      if (x >= L) x -= L;
      else if (x < 0.0) x += L;
      ps_.x[i] = x;
      ps_.y[i] += dt * ty;
      // Continuity sees the velocity the particles move with (formed again from v and b
      // in the density stage); viscosity the predicted end-of-step velocity.
      ps_.ux[i] = ps_.vx[i] + half * ps_.ax[i];
      ps_.uy[i] = ps_.vy[i] + half * ps_.ay[i];
    }
    if (bx_min > bx_max) continue;  // no fluid here
    tx_min = std::min(tx_min, bx_min);
    tx_max = std::max(tx_max, bx_max);
    ty_min = std::min(ty_min, by_min);
    ty_max = std::max(ty_max, by_max);
    if (by_cells) {
      // |t - centre| <= half the box's diagonal; the margin covers the rounding of both.
      const double size = std::max({std::abs(bx_min), std::abs(bx_max), std::abs(by_min), std::abs(by_max)});
      const double ex = bx_max - bx_min, ey = by_max - by_min;
      const double radius = 0.5 * std::sqrt(ex * ex + ey * ey) * (1.0 + 1e-12) + 1e-15 * size;
      nl_.add_cell_drift(c, dt, 0.5 * (bx_min + bx_max), 0.5 * (by_min + by_max), radius);
    }
  }
  nl_.add_fluid_drift(dt, cx, cy, std::sqrt(r2));
  if (by_cells) nl_.end_cell_drifts();
  if (tx_min <= tx_max) {
    drift_cx_ = 0.5 * (tx_min + tx_max);
    drift_cy_ = 0.5 * (ty_min + ty_max);
  }
  if (leaflets_) {
    leaflets_->kick(half);
    leaflets_->advance(dt);
    leaflets_->place_copies(ps_, &nl_.wall_particles());  // (the set is as the last build sorted it)
  }
  t_ += dt;
  ++step_;
  if (regime_dt_ == rs_.derived.dt && rs_.derived.dt_apart > rs_.derived.dt) ++film_steps_;
  update_neighbors(false);
  density_stage(dt, true);
  force_stage(dt, true);
  // The impedance term's impulse on the beads during this step's advance, back to the
  // fluid next to them before the fluid's closing kick (membrane/leaflet_coupling.hpp).
  if (leaflets_) leaflets_->return_reaction(ps_, nl_, rs_.derived.support);
  const double momentum_x = closing_kick(half);
  if (leaflets_) leaflets_->kick(half);
  forcing_.observe(dt, flux_from(momentum_x));
  watch_crossings();
}

double Simulation::closing_kick(double half) {
  return deterministic_sum(ps_.size(), [&](std::size_t i) {
    if (ps_.phase[i] != Phase::fluid) return 0.0;
    ps_.vx[i] += half * ps_.ax[i];
    ps_.vy[i] += half * ps_.ay[i];
    return ps_.m[i] * ps_.vx[i];
  });
}

namespace {
double fluid_momentum_x(const ParticleSet& ps) {
  return deterministic_sum(ps.size(), [&](std::size_t i) { return ps.phase[i] == Phase::fluid ? ps.m[i] * ps.vx[i] : 0.0; });
}
}  // namespace

double Simulation::bulk_velocity() const {
  const double m = deterministic_sum(ps_.size(), [&](std::size_t i) { return ps_.phase[i] == Phase::fluid ? ps_.m[i] : 0.0; });
  return fluid_momentum_x(ps_) / m;
}

double Simulation::flux_from(double momentum_x) const {
  if (!shape_.valve()) {
    const double m = deterministic_sum(ps_.size(), [&](std::size_t i) { return ps_.phase[i] == Phase::fluid ? ps_.m[i] : 0.0; });
    return momentum_x / m;
  }
  return momentum_x / (rs_.scene.fluid.density * rs_.derived.channel_area);
}

double Simulation::flux_velocity() const { return flux_from(fluid_momentum_x(ps_)); }

void Simulation::set_fluid_velocity(const std::vector<double>& u, const std::vector<double>& v) {
  for (std::size_t i = 0; i < ps_.size(); ++i) {
    if (ps_.phase[i] != Phase::fluid) continue;
    ps_.vx[i] = ps_.ux[i] = u[i];
    ps_.vy[i] = ps_.uy[i] = v[i];
  }
  density_stage(rs_.derived.dt, false);
  force_stage(rs_.derived.dt);
}

void Simulation::restore(ParticleSet ps, double t, long long step, const std::vector<double>& leaflet_state) {
  ps_ = std::move(ps);
  t_ = t;
  step_ = step;
  if (leaflets_) leaflets_->set_state(leaflet_state);
  refresh_forces();
  // The crossing monitor's memory of which face each particle was on belongs to the
  // state it watched before (at a resume: the scene's start), not to the restored
  // one: start it afresh from the restored positions, or a particle that has moved
  // round a tip since t = 0 would count as having gone through.
  crossings_ = crossings_for(rs_);
  watch_crossings();
}

void Simulation::refresh_forces() {
  // The skin test's drift centre is not in a checkpoint: start it afresh here, where a
  // run writing a checkpoint and the run resumed from it both pass, so that both
  // rebuild their lists at the same steps.
  drift_cx_ = drift_cy_ = 0.0;
  choose_regime();
  update_neighbors(true);
  density_stage(rs_.derived.dt, false);
  force_stage(rs_.derived.dt);
}

}  // namespace dmhs
