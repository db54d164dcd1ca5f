#pragma once
// Two-way coupling of flexible leaflets (bead chains, membrane/mass_spring_chain.hpp)
// with the SPH fluid.
//
// What the fluid sees. A leaflet's copies (wall particles with a face code,
// particles/valve_particles.hpp) ride on its chain. A copy at (a, s) in the rest
// frame (a along the centre line from the root, s across, left of root-to-tip
// positive) sits at
//     r = (1 - w) (X_i + s N_i) + w (X_{i+1} + s N_{i+1}),
// where beads i and i+1 bracket the arc position a at rest (w the fraction between
// them; before the first and beyond the last bead the end pair is extrapolated), X
// the bead positions and N the bead normals: the unit normal of X_{i+1} - X_{i-1}
// (one-sided at the ends). Its velocity is the same combination of V_i + s dN_i/dt:
// the copy is a moving wall particle whose ghost pressure and ghost velocity follow
// (sph/generalized_wall.cpp). Beyond the end beads (the tip cap, a half disc of
// radius t/2 that reaches two bead spacings past the tip bead at 100 across) the
// position is the end pair's extrapolation -- a cap fixed to the end segment -- but
// velocity and force use the weights clamped to [0, 1]: the cap copy moves with the
// tip bead (V_N + s dN_N/dt) and passes its force to the tip bead alone. The
// extrapolated weights (w up to 2.5 on the tip bead, 1 - w down to -1.5 on its
// neighbour) were a lever: the fluid saw the cap move at up to 2.5 x the tip bead's
// velocity relative to its neighbour and the half-mass tip bead took 2.5 x the cap's
// force, a loop of gain up to w^2 ~ 6 on the lightest bead of the chain (measured,
// intermediate valve at 100 across at its first closure: tip beads at 0.2-0.5 m/s
// towards the axis with the leaflet at 0.13, the fluid between the tips squeezed to
// +3.1 % at the two-stage step; session 29). The cap's position rate then differs
// from its velocity by the end segment's rotation times the lever (w - 1) l.
// A copy's acceleration is left out of the ghost pressure
// (Adami's (g - a_w) term): a leaflet much lighter than the fluid it displaces (a
// bead of 1.3e-4 of a fluid particle's mass at d = 0.16 mm) then grew its fluid
// force x10 to x200 per step from the first step (the explicit added-mass
// instability); without it the coupling acts through the fluid's compressibility.
//
// What the leaflet feels. The fluid's pressure and viscous force on a copy is the
// exact opposite of the copy's force on each of its fluid neighbours (sph_fluid.cpp
// evaluates the same pair term from the copy's side). It goes to beads i and i+1
// with the weights 1 - w and w (clamped to [0, 1], see above), which sum to one:
// the total momentum of fluid and beads is conserved to round-off (fixed beads, the
// clamp, pass theirs to the wall).
//
// Time stepping (integrator/simulation.cpp): the fluid force kicks the beads by dt/2
// before and after the fluid's step, as the fluid's own kicks; between the kicks the
// chain's internal and contact forces advance it by `substeps` velocity-Verlet steps
// of dt / substeps (sub-cycling where the chain's own stability limit is below dt).
//
// The impedance step (impedance_rate > 0, numerics.leaflet_impedance). The fluid
// force F_i reaches a bead once per fluid step, measured with the copies moving at the
// bead's velocity V_i^seen of that moment. Explicitly coupled, a leaflet light
// against the fluid it moves is unstable: its velocity change sends a pressure wave
// into the fluid on both faces, whose force -Z (V - V^seen) (the acoustic impedance
// Z_i = 2 rho_f c0 l_i of the bead's two faces of length l_i) the bead feels only a
// step later; for a bead of mass M_i the lag is stable only for dt Z_i / M_i < 2, the
// forward-Euler bound of a damper (measured: tests/integration/scenes/
// valve_mass_spring.toml with rho_s = 150 failed between 3.5e-5 and 4.0e-5 s,
// dt Z / M = 1.6-1.8, where this bound says 2). With the impedance step the chain's
// sub-steps carry the fluid force with that response in it,
//     M_i dV_i/dt = f_i + F_i - Z_i (V_i - V_i^seen),
// the last term implicit in every half kick (zeta = Z_i / M_i = 2 rho_f c0 / m_s is the
// same for every bead, m_s = rho_s d per area):
//     V' = (V + h (f + F) / M + h zeta V^seen) / (1 + h zeta).
// A bead moving as the fluid saw it feels F alone (a leaflet at rest under a steady
// load holds it exactly); the term is O(dt) otherwise, the fluid's own response to
// the bead's acceleration within the step, measured again at the next fluid step. Its
// impulse is given back to the fluid (return_reaction: the fluid particles within the
// support of the bead's copies, shared equally), so momentum stays conserved to
// round-off. The fluid's half kicks of F are recorded (kick: owed) and applied during
// the next advance as the constant force owed / dt, so the chain sees the fluid force
// continuously (the half kicks would otherwise jump V away from V^seen and the damper
// would eat a steady load). What it does not remove is the film of fluid trapped
// between two closing leaflets (a spring, not a radiating wave): the step limit stays
// the film's (scene/resolve.cpp), and the step is off by default (session 33).
//
// Contact. Beads of different leaflets closer than the contact distance r_c repel,
//     E = k_c (r_c - r)^2   for r < r_c,
// with no attraction (leaflets that touch do not stick) and no friction (they can
// slide over each other); a bead closer to the channel-and-chamber wall than its
// clearance (the smaller of wall_clearance and 0.9 times its rest distance) is
// pushed off the wall by the same law.
#include <array>
#include <vector>

#include "geometry/valve_geometry.hpp"
#include "membrane/mass_spring_chain.hpp"
#include "neighbors/leaflet_faces.hpp"
#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"

namespace dmhs::membrane {

struct LeafletCouplingParams {
  double contact_distance = 0;   // r_c [m]
  double contact_stiffness = 0;  // k_c [N/m^2 per depth: J/m per m^2]
  double wall_clearance = 0;     // bead-wall contact range [m] (capped at 0.9 x the rest distance)
  int substeps = 1;              // chain steps per fluid step (at the scene's step dt)
  double chain_dt_limit = 0;     // the chain's own step limit [s]: a longer fluid step takes more chain steps (0: substeps always)
  double period = 0;             // periodic length along x [m]
  double impedance_rate = 0;     // zeta = Z / M of every free bead [1/s] (impedance step, above; 0: explicit half kicks)
  const ValveGeometry* walls = nullptr;  // wall contact against these walls (null: none)
};

class LeafletCoupling {
 public:
  /// `chains[k]` must lie straight along `rest_frames[k]` (its rest shape); the copies
  /// of leaflet k in `ps` (face codes) are anchored to it from their rest positions.
  LeafletCoupling(std::vector<MassSpringChain> chains, const std::vector<LeafletFrame>& rest_frames,
                  const ParticleSet& ps, LeafletCouplingParams p);

  /// The fluid's half kick of the free beads (h = dt / 2): V += h F_fluid / M, or with
  /// the impedance step the impulse h F_fluid recorded for the next advance.
  void kick(double h);
  /// Internal and contact forces over dt in velocity-Verlet steps: `substeps`, or
  /// ceil(dt / chain_dt_limit) where that is more (a step longer than the scene's dt);
  /// with the impedance step also the recorded fluid impulse and the impedance term.
  void advance(double dt);
  /// The impedance term's impulse on the beads since the last call, given to the fluid
  /// with the opposite sign: each fluid particle within rc of a bead's copies gets its
  /// equal share of that copy's part as a velocity change (serial, deterministic). A
  /// bead whose copies have no fluid within reach keeps its impulse for the next call.
  void return_reaction(ParticleSet& ps, const NeighborList& nl, double rc);
  /// Positions and velocities (vx, vy: the beads' velocities after advance(), before
  /// the closing half kick) of every copy from its beads (bx, by, the wall
  /// acceleration, zero); the density stage that follows sees the copies move with vx, vy.
  /// `walls`, here and below: the set's wall particles in index order (the copies are
  /// among them: NeighborList::wall_particles of a list built for ps as it is now), so
  /// that only they are visited; null: every particle is looked at.
  void place_copies(ParticleSet& ps, const std::vector<std::uint32_t>* walls = nullptr) const;
  /// Sum the fluid's force on the copies (ax, ay times the copy's mass) onto the beads.
  void gather_fluid_forces(const ParticleSet& ps, const std::vector<std::uint32_t>* walls = nullptr);

  /// Curved frames following the chains (cut_through set), for the neighbour search.
  std::vector<LeafletFrame> frames() const;
  const std::vector<MassSpringChain>& chains() const { return chains_; }
  /// Fluid force on the free beads of leaflet k, summed [N/m].
  std::array<double, 2> fluid_force(std::size_t k) const;
  /// Momentum of the free beads [kg m/s per depth], with the impedance step's impulses
  /// in transit (the fluid's recorded half kicks, and minus the impedance term's
  /// impulse not yet returned), so that fluid and leaflets together conserve it.
  std::array<double, 2> momentum() const;
  /// Smallest distance between beads of different leaflets [m] (the opening).
  double minimum_gap() const;
  /// True when two beads of different leaflets lie closer than r [m] (bounding boxes
  /// first: the open valve costs four comparisons).
  bool beads_within(double r) const;
  int substeps() const { return p_.substeps; }
  /// Contact forces acted in the last step.
  long long contact_events() const { return contacts_; }

  /// Bead state for checkpoints (positions, velocities, fluid forces), and back.
  std::vector<double> state() const;
  void set_state(const std::vector<double>& s);

 private:
  // The arrays of chain k a checkpoint holds, in their order (state / set_state).
  template <class Self>
  static auto state_arrays(Self& self, std::size_t k) {
    auto& c = self.chains_[k];
    return std::array{&c.x, &c.y, &c.vx, &c.vy, &self.ffx_[k], &self.ffy_[k], &self.seen_vx_[k], &self.seen_vy_[k],
                      &self.owed_x_[k], &self.owed_y_[k], &self.react_x_[k], &self.react_y_[k]};
  }
  struct Anchor {
    int leaflet = -1;  // -1: not a copy
    int bead = 0;      // first bead of the bracketing pair
    double w = 0, s = 0;  // position weight of bead + 1 (extrapolated beyond the ends), offset [m]
    double wv = 0;        // velocity and force weight of bead + 1: w clamped to [0, 1]
  };
  void chain_forces();  // internal + contact into fx, fy

  std::vector<MassSpringChain> chains_;
  std::vector<LeafletFrame> rest_;
  std::vector<Anchor> anchor_;  // by particle id
  std::vector<std::vector<double>> bead_a_;     // rest arc position of each bead [m]
  std::vector<std::vector<double>> ffx_, ffy_;  // fluid force on each bead [N/m]
  // The impedance step's memory, per bead: its velocity when ffx, ffy were measured
  // [m/s]; the fluid's recorded half kicks [kg m/s per depth]; the impedance term's
  // impulse not yet returned to the fluid [kg m/s per depth].
  std::vector<std::vector<double>> seen_vx_, seen_vy_, owed_x_, owed_y_, react_x_, react_y_;
  void impedance_kick(double h, double inv_dt);  // the half kick of the impedance step (above)
  // return_reaction's scratch (kept, so that a step allocates nothing once warm).
  std::vector<std::vector<double>> reaction_weight_;
  std::vector<std::uint32_t> wet_copies_;
  std::vector<int> wet_counts_;
  std::vector<std::vector<double>> clearance_;  // wall-contact range of each bead [m]
  LeafletCouplingParams p_;
  long long contacts_ = 0;
  std::vector<std::array<double, 4>> box_;  // each chain's bounding box (contact prefilter; chain_forces)
  // Wall-contact prefilter, per bead: where its wall distance was last evaluated and
  // that distance (x, y, d) [m]; d = -inf before the first evaluation. Not state: a
  // resumed run that starts without it takes the same forces (chain_forces).
  std::vector<std::vector<std::array<double, 3>>> wall_seen_;
};

}  // namespace dmhs::membrane
