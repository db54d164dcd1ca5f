#pragma once
// The particle system advanced in time with kick-drift-kick (velocity Verlet),
// density treated like a position:
//   v^{n+1/2} = v^n + dt/2 a^n
//   x^{n+1}   = x^n + dt v~^{n+1/2},  v~ = v^{n+1/2} + dt/2 b^n   (b: transport-velocity
//               background acceleration, zero unless that term is on)
//   density stage at (x^{n+1}, v^{n+1/2}):  rho^{n+1} = rho^n + dt drho   (or summation)
//   force stage at (x^{n+1}, rho^{n+1}), viscosity with v* = v^{n+1/2} + dt/2 a^n
//   v^{n+1}   = v^{n+1/2} + dt/2 a^{n+1}
// This ordering keeps acoustic modes neutrally stable (|amplification| = 1 for
// omega dt < 2); evaluating the pressure from a half-kicked or predicted density in
// one fused pass (as LAMMPS' fix sph does) amplifies them and needs physical or
// artificial viscosity to survive. Terms run in order within their stage; the
// neighbour list is rebuilt (after re-sorting particles by cell) when a particle
// has moved half the skin.
//
// Flexible leaflets (membrane/leaflet_coupling.hpp) ride along: the fluid's force
// kicks their beads with the fluid's half kicks, the chain's own forces advance them
// (sub-cycled) during the drift, and their copies are placed on the new shape before
// the neighbour list and the density and force stages see them. Every step the
// fluid particles are checked for leaflet crossings (integrator/leaflet_crossings.hpp).
//
// The step regime (flexible leaflets, numerics.leaflet_gap_step): next_step_size()
// gives the scene's dt while two leaflets' surfaces are within the film gap of each
// other (beads closer than film_gap + t), else the longer dt_apart (scene/resolve.cpp:
// the added-mass limit of two leaflets closing on a fluid film against that of one);
// the transport velocity's p_b follows the regime (p_b dt held). The regime is a
// function of the bead positions alone, so a resumed run takes the same steps.
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "forcing/body_force_schedule.hpp"
#include "integrator/leaflet_crossings.hpp"
#include "membrane/leaflet_coupling.hpp"
#include "geometry/domain_shape.hpp"
#include "neighbors/neighbor_list.hpp"
#include "particles/initial_particles.hpp"
#include "particles/particle_set.hpp"
#include "physics/physics_term.hpp"
#include "scene/resolved_scene.hpp"

namespace dmhs {

class Simulation {
 public:
  /// Builds the particle set of the scene's geometry with the given initial velocity
  /// profile u(y) (channel part only) and evaluates the forces at t = 0.
  Simulation(const ResolvedScene& rs, const std::function<double(double)>& initial_u);

  /// A prepared particle set (tests: a closed box) with the scene's physics terms and
  /// optionally flexible leaflets whose copies are in `ps`; no body force is implied
  /// beyond the scene's forcing.
  Simulation(const ResolvedScene& rs, ParticleSet ps, std::optional<membrane::LeafletCoupling> leaflets);

  void step(double dt);
  /// The step the current state allows (see above; the scene's dt without flexible
  /// leaflets or without the gap step), and the regime for the next step(): call it
  /// before each step.
  double next_step_size();
  /// Steps taken (this object) at the scene's film step while dt_apart was longer.
  long long film_steps() const { return film_steps_; }

  const ResolvedScene& scene() const { return rs_; }
  const ParticleSet& particles() const { return ps_; }
  ParticleSet& particles() { return ps_; }
  const NeighborList& neighbors() const { return nl_; }
  const DomainShape& geometry() const { return shape_; }
  /// Report of the particle set-up (counts, lattice quality next to curved walls).
  const InitialParticleReport& setup_report() const { return setup_; }
  BodyForceSchedule& forcing() { return forcing_; }
  double time() const { return t_; }
  long long steps() const { return step_; }
  double current_gx() const { return gx_; }
  double bulk_velocity() const;  // mass-weighted mean fluid x-velocity [m/s]
  /// Mean velocity of the straight channel section, Q / (2Z) with the flow rate
  /// Q = sum_i m_i u_i / (rho0 Lx) (the same at every section of a periodic domain);
  /// equal to the bulk velocity in the plane channel. The flux controller holds it.
  double flux_velocity() const;
  std::vector<std::string> term_names() const;

  /// Give fluid particle i the velocity (u[i], v[i]) (arrays over all particles, in
  /// storage order: an initial state mapped from an earlier run) and re-evaluate the
  /// forces; only before the first step.
  void set_fluid_velocity(const std::vector<double>& u, const std::vector<double>& v);

  /// Rebuild the neighbour list and re-evaluate the forces of the current state (what
  /// a restore does): a run does it when it writes a checkpoint, so that the resumed
  /// run (whose list is new) follows the same path to round-off. With moving leaflets
  /// the list's face assignment depends on when it was built.
  void refresh_forces();

  /// Restore a state (from a checkpoint): particles, time, step count, leaflet beads;
  /// the crossing monitor starts afresh from the restored positions.
  void restore(ParticleSet ps, double t, long long step, const std::vector<double>& leaflet_state = {});

  /// The flexible leaflets, or null (rigid leaflets, plane channel).
  const membrane::LeafletCoupling* leaflets() const { return leaflets_ ? &*leaflets_ : nullptr; }
  /// Fluid particles found on the wrong side of a leaflet so far (integrator/leaflet_crossings.hpp).
  const LeafletCrossings& crossings() const { return crossings_; }
  /// Total momentum of the fluid and the free leaflet beads [kg m/s per depth].
  std::array<double, 2> momentum() const;

 private:
  void update_neighbors(bool force);
  /// The density terms at the drifted positions; with `integrate` then rho += dt drho
  /// (continuity) in a pass that also clears the accelerations for the force stage that
  /// follows (force_stage(dt, true)).
  void density_stage(double dt, bool integrate);
  void force_stage(double dt, bool cleared = false);
  /// The fluid's closing half kick v += dt/2 a, fused with the sum of m v_x it returns
  /// (flux_velocity's, accumulated as deterministic_sum accumulates it).
  double closing_kick(double half);
  /// flux_velocity() from the fluid's x-momentum sum_i m_i v_i.
  double flux_from(double momentum_x) const;
  void watch_crossings();
  void start();  // the terms, the first neighbour list and the forces at t = 0
  void choose_regime();  // regime_dt_ and transport_scale_ from the bead positions
  StepContext context(double dt, double gx) {
    return {t_, dt, gx, 0.0, nl_, &scratch_, transport_scale_, &window_weights_};
  }

  ResolvedScene rs_;
  DomainShape shape_;
  InitialParticleReport setup_;
  ParticleSet ps_;
  NeighborList nl_;
  std::vector<std::unique_ptr<PhysicsTerm>> terms_;
  StepScratch scratch_;  // shared by the terms within a step (physics/step_scratch.hpp)
  // Kept by the density stage for the sweeps after it (neighbors/window_weights.hpp):
  // expired before each density stage and after each force stage.
  WindowWeights window_weights_;
  BodyForceSchedule forcing_;
  std::optional<membrane::LeafletCoupling> leaflets_;
  LeafletCrossings crossings_;
  bool continuity_;
  double t_ = 0, gx_ = 0;
  double drift_cx_ = 0, drift_cy_ = 0;  // centre of the last drift's velocity box [m/s] (the skin test's next centre)
  long long step_ = 0;
  double regime_dt_ = 0;          // the step of the current regime [s] (next_step_size)
  double transport_scale_ = 1.0;  // dt / regime_dt_ (StepContext::transport_scale)
  long long film_steps_ = 0;
};

}  // namespace dmhs
