// Density stage of a step (after the drift, before the forces), and the equation
// of state:
//  * continuity:  drho_i/dt = sum_j m_j (w_i - w_j) . grad_i W_ij
//                 + delta h c0 2 sum_{j fluid} V_j (rho_i - rho_j) F_ij
//    (the second term is the delta-SPH density diffusion of Molteni & Colagrossi 2009,
//    D = delta h c0 times the Morris Laplacian of rho; it damps the high-frequency
//    acoustic noise that otherwise breaks up the particle rows at cell Reynolds
//    numbers u dx / nu >> 1), integrated by the
//    integrator as rho^{n+1} = rho^n + dt drho(x^{n+1}, v^{n+1/2}) -- density treated
//    like a position in velocity Verlet, which keeps acoustic modes neutrally stable;
//  * summation:   rho_i = sum_j m_j W_ij  (the particle itself and wall particles included);
//  * Tait EOS:    p_i = p(rho_i) for the fluid; with pressure_gauge = "mean" the mean over
//                 the fluid is subtracted (only differences matter in a closed periodic
//                 domain, and a uniform level p0 would act through the zero-order error of
//                 the symmetric SPH gradient, p0 sum_j m_j (1/rho_i^2 + 1/rho_j^2) grad W_ij,
//                 which is not zero when particle rows slide past each other) and replaced by
//                 numerics.background_pressure (0 by default: a positive level acts through
//                 the same zero-order error as an extra viscosity, see scene/resolve.cpp).
// With gradient normalisation both density terms also measure the fourth moment of the
// kernel gradient and from it the normalisation tensor A_i (sph/moment_tensor.hpp)
// that the continuity and momentum pair terms are weighted with.

#include "core/deterministic_reduce.hpp"
#include "neighbors/pair_visitor.hpp"
#include "neighbors/strip_sweep.hpp"
#include "neighbors/window_sweep.hpp"
#include "neighbors/window_weights.hpp"
#include "sph/moment_tensor.hpp"
#include "sph/rkl_stages.hpp"
#include "sph/tait_eos.hpp"
#include "sph/terms.hpp"
#include "sph/with_kernel.hpp"

namespace dmhs {

namespace {

/// Stores the fluid particles' new normalisation tensors (walls keep theirs).
void commit_norm(ParticleSet& ps, const std::vector<NormTensor>& next) {
  const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (ps.phase[i] == Phase::fluid) {
      ps.norm_xx[i] = next[i].xx;
      ps.norm_xy[i] = next[i].xy;
      ps.norm_yy[i] = next[i].yy;
    }
}

// Normalize / Diffuse are the scene's gradient normalisation and density diffusion
// (delta > 0), fixed at set-up: without them the pair loop is the plain continuity
// equation. The normalisation tensor is measured only where the operators use it.
//
// One half sweep (neighbors/strip_sweep.hpp): each fluid-fluid pair once, written to
// both particles. Its terms are symmetric under i <-> j up to the factors the other
// particle brings: with F the pair's (normalised) F_ij, w_ij = w_i - w_j,
//   drho_i += m_j F w_ij . r_ij,              drho_j += m_i F w_ij . r_ij
//   drho_i += 2 D V_j (rho_i - rho_j) F,      drho_j -= 2 D V_i (rho_i - rho_j) F
//   T_i    += V_j F0 r r r r / r^2,           T_j    += V_i F0 r r r r / r^2
// (r_ji = -r_ij appears squared or with w_ji = -w_ij). Wall neighbours are summed
// from the fluid side only. A_i is solved once every pair is in.
//
// The velocity w a fluid particle has in the continuity equation is the one it drifts
// with, w = v^{n+1/2} + dt/2 b^n (Drift: the transport-velocity shift b is on; else
// w = v), formed from v and b, which hold exactly those values in the density stage:
// once per particle at the start of apply, into b itself (the same expression as the
// integrator's drift, so the same value), which is dead from there until the force
// stage's transport-velocity term sets it again (b is read only by the drift, before
// this stage; walls keep theirs). A wall's w is in the wall table
// (ParticleSet::WallTable).
template <class Kernel, bool Normalize, bool Diffuse, bool Drift>
class Continuity final : public PhysicsTerm {
 public:
  Continuity(Kernel k, double diffusivity, int stages) : k_(k), diffusivity_(diffusivity), stages_(stages) {}
  std::string name() const override { return "continuity"; }
  Stage stage() const override { return Stage::density; }
  FluidPairs fluid_pairs() const override { return FluidPairs::windows; }
  void apply(ParticleSet& ps, const StepContext& ctx) override {
    const std::size_t n = ps.size();
    const NeighborList& nl = ctx.neighbors;
    const double* m = ps.m.data();
    const double* rho = ps.rho.data();
    // V_j = m_j / rho_j, once per particle; only the moments and the diffusion use it.
    // Where it lives: four arrays of the set are dead during the density stage (or,
    // norm_xy, not read by it) and hold this term's per-particle sums, so that the stage
    // needs 4 n doubles of scratch fewer (the largest term's scratch sets the run's
    // memory):
    //   p        pressure: set again by the equation of state (fluid) and the wall
    //            term (walls) in the force stage before anything reads it -> holds V;
    //   ax, ay   accelerations: last read by the kick and drift before this stage,
    //            zeroed by the force stage -> hold T_xxxx and T_xxxy of the fluid;
    //   norm_xy  the fluid's A_xy: not read by this sweep (only A_xx + A_yy is), and
    //            overwritten from the finished moments at its end -> holds T_xxyy.
    // The other two moment columns are shared scratch (2 n). With the diffusion in
    // Runge-Kutta-Legendre stages (split) three more: L rho from the sweep, then the
    // stage values Y; and behind them the pair weight F of every handled fluid-fluid
    // entry of the list (0 in the skin), which the stages' sweeps of the same pairs read
    // instead of recomputing distance, kernel and normalisation (a 1/16 margin over the
    // entries, so that the buffer seldom grows as the list does).
    const bool split = Diffuse && stages_ > 1;
    const bool windows = nl.has_windows();
    const std::size_t columns = Normalize ? 2 : 0;
    const std::size_t per_particle = columns + (split ? 3 : 0);
    const std::size_t entries = split && !windows ? nl.pairs() : 0;
    double* scratch = nullptr;
    if (per_particle > 0) scratch = ctx.scratch_doubles(own_scratch_, per_particle * n + entries + entries / 16);
    double* Lrho = split ? scratch + columns * n : nullptr;
    double* pair_F_of_entry = split && !windows ? scratch + per_particle * n : nullptr;
    double* V = nullptr;
    if constexpr (Normalize || Diffuse) V = ps.p.data();  // (see above)
    FourthMomentColumns T{};
    if constexpr (Normalize) T = {ps.ax.data(), ps.ay.data(), ps.norm_xy.data(), scratch, scratch + n};
    const Phase* phase = ps.phase.data();
    // Every particle's start in two passes: L rho = 0 (split) and V = m / rho (no branch:
    // vectorised), then the fluid's moments T = 0 (walls keep their A, norm_xy included)
    // and, with Drift, w = v + dt/2 b into b (see above).
    if (split || Normalize || Diffuse) {
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        if (split) Lrho[i] = 0.0;
        if constexpr (Normalize || Diffuse) V[i] = m[i] / rho[i];
      }
    }
    if (Normalize || Drift) {
      const double half = 0.5 * ctx.dt;
      double* bx = ps.bx.data();
      double* by = ps.by.data();
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        if (phase[i] != Phase::fluid) continue;
        if constexpr (Normalize) T.zero(i);
        if constexpr (Drift) {
          bx[i] = ps.vx[i] + half * bx[i];
          by[i] = ps.vy[i] + half * by[i];
        }
      }
    }
    // The windows' weights kept for the stages (and the momentum sweep after them):
    // the step's, else this term's own.
    WindowWeights* kept = split && windows ? (ctx.window_weights ? ctx.window_weights : &own_weights_) : nullptr;
    if (windows) {
      if (split) {
        kept->lay_out(ps, nl);
        window_sweep<true>(ps, nl, ctx.dt, V, T, Lrho, kept);
        kept->written();
      } else {
        window_sweep<false>(ps, nl, ctx.dt, V, T, nullptr, nullptr);
      }
    } else {
      if (!nl.fluid_pairs_in_rows()) fluid_rows_misuse("continuity");
      sweep_strips(nl, [&](std::uint32_t i) {
        if (phase[i] != Phase::fluid) return;
        double drho_i = 0, Lrho_i = 0;
        FourthMoment T_i;
        add_row_pairs(ps, nl, i, nl.ahead_end(i), ctx.dt, V, T, Lrho, pair_F_of_entry, drho_i, Lrho_i, T_i);
        add_wall_pairs(ps, nl, i, ctx.dt, V, drho_i, T_i);
        ps.drho[i] += drho_i;
        if (split) Lrho[i] += Lrho_i;
        if constexpr (Normalize) T.add(i, T_i);
      });
    }
    const double* Y = nullptr;  // the diffused density Y_s (split)
    if constexpr (Diffuse)
      if (split) Y = diffusion_stages(ps, nl, ctx.dt, V, pair_F_of_entry, kept, Lrho, Lrho + n, Lrho + 2 * n);
    // One pass ends the stage for every fluid particle: (Y_s - rho) / tau into drho (see
    // diffusion_stages), and A_i from its finished moments.
    if (Y || Normalize) {
      const double tau = ctx.dt;
      double* drho = ps.drho.data();
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        if (phase[i] != Phase::fluid) continue;
        if (Y) drho[i] += (Y[i] - rho[i]) / tau;
        if constexpr (Normalize) {
          const NormTensor A = normalisation_tensor(T.at(i));
          ps.norm_xx[i] = A.xx;
          ps.norm_xy[i] = A.xy;
          ps.norm_yy[i] = A.yy;
        }
      }
    }
  }

 private:
  // The w of fluid particle j (see above) from its v and b: with Drift b holds w.
  // (The third argument, dt/2, is no longer used; dropping it and the dt parameters it
  // comes through made the benchmark channel's Default/1 2 % slower, 5 alternated pairs:
  // GCC 12 inlines the sweeps differently. Left as it is.)
  template <class T>
  static T drift_velocity(T v, T b, double) {
    if constexpr (Drift) return b;
    return v;
  }

  // The same out of line, for the window sweeps: their particles next to a cutting
  // leaflet (a thin band) would otherwise pay for it in the octet loop's code (15 % of
  // the benchmark channel's step, whose rows hold no such pairs).
  [[gnu::noinline]] void add_row_pairs_apart(ParticleSet& ps, const NeighborList& nl, std::uint32_t i,
                                             std::uint32_t last, double dt, const double* V, const FourthMomentColumns& T,
                                             double* Lrho, double* pair_F_of_entry, double& drho_i, double& Lrho_i,
                                             FourthMoment& T_i) const {
    add_row_pairs(ps, nl, i, last, dt, V, T, Lrho, pair_F_of_entry, drho_i, Lrho_i, T_i);
  }
  // The fluid pairs of i's row [begin(i), last), each from both sides (the half sweep
  // above): i's sums into drho_i, Lrho_i (the diffusion, when split) and T_i, j's straight
  // into its arrays. pair_F_of_entry (the rows' split diffusion) receives every entry's
  // pair weight F, 0 for an entry in the skin; null: not kept.
  void add_row_pairs(ParticleSet& ps, const NeighborList& nl, std::uint32_t i, std::uint32_t last, double dt,
                     const double* V, const FourthMomentColumns& T, double* Lrho, double* pair_F_of_entry,
                     double& drho_i, double& Lrho_i, FourthMoment& T_i) const {
    const double rc2 = k_.rc * k_.rc, half = 0.5 * dt;
    const double* Axx = ps.norm_xx.data();
    const double* Ayy = ps.norm_yy.data();
    const double* m = ps.m.data();
    const double* rho = ps.rho.data();
    const double* vx = ps.vx.data();
    const double* vy = ps.vy.data();
    const double* bx = ps.bx.data();
    const double* by = ps.by.data();
    double* drho = ps.drho.data();
    // Fluid w = v + dt/2 b (see above).
    auto wx = [&](std::uint32_t j) { return drift_velocity(vx[j], bx[j], half); };
    auto wy = [&](std::uint32_t j) { return drift_velocity(vy[j], by[j], half); };
    const bool split = Lrho != nullptr;
    const double two_D = 2.0 * diffusivity_;
    const double wxi = wx(i), wyi = wy(i), rhoi = rho[i], Axxi = Axx[i], Ayyi = Ayy[i], mi = m[i];
    const double Vi = (Normalize || Diffuse) ? V[i] : 0.0;
    for_each_entry_in_segment(
        ps, nl, i, nl.begin(i), last, rc2,
        [&](std::uint32_t k, std::uint32_t j, double dx, double dy, double r2) {
          const double F0 = k_.F(std::sqrt(r2));
          double F = F0;
          if constexpr (Normalize) F = F0 * pair_scalar_normalisation(Axxi + Axx[j], Ayyi + Ayy[j]);
          if (pair_F_of_entry) pair_F_of_entry[k] = F;
          const double wr = F * ((wxi - wx(j)) * dx + (wyi - wy(j)) * dy);
          drho_i += m[j] * wr;
          drho[j] += mi * wr;
          if constexpr (Diffuse) {  // density diffusion, D = delta h c0
            const double dr = two_D * (rhoi - rho[j]) * F;
            if (split) {
              Lrho_i += V[j] * dr;
              Lrho[j] -= Vi * dr;
            } else {
              drho_i += V[j] * dr;
              drho[j] -= Vi * dr;
            }
          }
          if constexpr (Normalize) {
            const double F_r2 = -F0 / r2;
            const Monomials<double> p(dx, dy);
            T_i.add_monomials(V[j] * F_r2, p);
            T.add_monomials(j, Vi * F_r2, p);
          }
        },
        [&](std::uint32_t k) {
          if (pair_F_of_entry) pair_F_of_entry[k] = 0.0;
        });
  }

  // The fluid pairs through the fluid windows (neighbors/window_sweep.hpp), eight
  // candidates at a time: the same pair terms as the rows' sweep (continuity, the
  // density diffusion, the fourth moment), the lanes' sums for particle i, the j sides
  // written back lane by lane; the pairs a particle next to a cutting leaflet keeps in
  // its row and the walls from the rows, as there.
  // With Split the diffusion goes into Lrho (its Runge-Kutta-Legendre stages follow).
  // With Split it also keeps every octet's weight F0 and lane mask in `kept` (neighbors/
  // window_weights.hpp, laid out for this list), where the stages' sweeps and the force
  // stage's momentum read them again.
  template <bool Split>
  void window_sweep(ParticleSet& ps, const NeighborList& nl, double dt, const double* V,
                    const FourthMomentColumns& T, double* Lrho, WindowWeights* kept) const {
    using simd::D8;
    using simd::Mask8;
    const double rc2 = k_.rc * k_.rc, half = 0.5 * dt;
    sweep_strips(nl, [&](std::uint32_t i) {
      if (ps.phase[i] != Phase::fluid) return;
      // Local copies of everything the octet loop reads (see sph_fluid.cpp).
      const Kernel k = k_;
      const double* const mp = ps.m.data();
      const double* const vxp = ps.vx.data();
      const double* const vyp = ps.vy.data();
      const double* const bxp = ps.bx.data();
      const double* const byp = ps.by.data();
      const double* const rhop = ps.rho.data();
      const double* const Vp = V;
      const double* const Axxp = ps.norm_xx.data();
      const double* const Ayyp = ps.norm_yy.data();
      double* const drhop = ps.drho.data();
      double* const Lrhop = Lrho;
      const FourthMomentColumns Tc = T;
      const D8 two_Dc(2.0 * diffusivity_);
      const D8 wx_i(drift_velocity(vxp[i], bxp[i], half)), wy_i(drift_velocity(vyp[i], byp[i], half));
      const D8 m_i(mp[i]), rho_i(rhop[i]), Axx_i(Axxp[i]), Ayy_i(Ayyp[i]);
      const D8 V_i((Normalize || Diffuse) ? V[i] : 0.0);
      D8 drho8, Lrho8;
      FourthMomentOf<D8> T8;
      const WindowOctets win(ps, nl, i, rc2);
      std::uint32_t o = Split ? kept->first_octet(i) : 0;  // (the octet's place in `kept`)
      for (int w = 0; w < 2; ++w)
        for (std::uint32_t j = win.first(w); j < win.last(w); j += 8, ++o) {
          Mask8 in;
          D8 dx, dy, r2;
          if (!win.octet(j, win.last(w), in, dx, dy, r2)) {
            if constexpr (Split) kept->mask(o) = 0;
            continue;
          }
          const D8 F0 = simd::keep(in, k.F_of(simd::sqrt(r2)));
          if constexpr (Split) {
            kept->mask(o) = in;
            simd::store(kept->weights(o), F0);
          }
          D8 F = F0;
          if constexpr (Normalize)
            F = F0 * pair_scalar_normalisation(Axx_i + simd::load(in, Axxp + j), Ayy_i + simd::load(in, Ayyp + j));
          // (w: with Drift in b, else v)
          const D8 wx_j = simd::load(in, (Drift ? bxp : vxp) + j), wy_j = simd::load(in, (Drift ? byp : vyp) + j);
          const D8 wr = F * ((wx_i - wx_j) * dx + (wy_i - wy_j) * dy);
          drho8 = drho8 + simd::load(in, mp + j) * wr;
          // (Without Split the diffusion's j side goes to drho_j too: both terms in one
          // write below, in the same order as the rows' sweep.)
          if constexpr (!Diffuse || Split) simd::add_to(in, drhop + j, m_i * wr);
          if constexpr (Normalize || Diffuse) {
            const D8 V_j = simd::load(in, Vp + j);
            if constexpr (Diffuse) {  // density diffusion, D = delta h c0
              const D8 dr = two_Dc * (rho_i - simd::load(in, rhop + j)) * F;
              if constexpr (Split) {
                Lrho8 = Lrho8 + V_j * dr;
                simd::sub_from(in, Lrhop + j, V_i * dr);
              } else {
                drho8 = drho8 + V_j * dr;
                simd::add_sub_to(in, drhop + j, m_i * wr, V_i * dr);
              }
            }
            if constexpr (Normalize) {
              // (r2 of the lanes outside the pairs can be anything, zero included)
              const D8 F_r2 = -F0 / simd::select(in, r2, D8(1.0));
              const Monomials<D8> p(dx, dy);
              T8.add_monomials(V_j * F_r2, p);
              const D8 q = V_i * F_r2;  // FourthMomentColumns::add_monomials
              simd::add_to(in, Tc.xxxx + j, q * p.xxxx);
              simd::add_to(in, Tc.xxxy + j, q * p.xxxy);
              simd::add_to(in, Tc.xxyy + j, q * p.xxyy);
              simd::add_to(in, Tc.xyyy + j, q * p.xyyy);
              simd::add_to(in, Tc.yyyy + j, q * p.yyyy);
            }
          }
        }
      double drho_i = simd::sum(drho8), Lrho_i = Split ? simd::sum(Lrho8) : 0.0;
      FourthMoment T_i;
      if constexpr (Normalize)
        T_i = {simd::sum(T8.xxxx), simd::sum(T8.xxxy), simd::sum(T8.xxyy), simd::sum(T8.xyyy), simd::sum(T8.yyyy)};
      if (nl.window_row_end(i) != nl.begin(i))  // (a leaflet cuts i's pairs: they are in its row)
        add_row_pairs_apart(ps, nl, i, nl.window_row_end(i), dt, V, T, Lrho, nullptr, drho_i, Lrho_i, T_i);
      if (nl.wall_end(i) != nl.ahead_end(i)) add_wall_pairs(ps, nl, i, dt, V, drho_i, T_i);  // (most have none)
      drhop[i] += drho_i;
      if constexpr (Split) Lrhop[i] += Lrho_i;
      if constexpr (Normalize) T.add(i, T_i);
    });
  }

  // The wall neighbours of fluid particle i (its row's wall segment), from the fluid
  // side only: the continuity term with the wall's w (the wall table) into drho_i and
  // the pair's fourth moment into T_i.
  void add_wall_pairs(const ParticleSet& ps, const NeighborList& nl, std::uint32_t i, double dt, const double* V,
                      double& drho_i, FourthMoment& T_i) const {
    const double rc2 = k_.rc * k_.rc, half = 0.5 * dt;
    const double* Axx = ps.norm_xx.data();
    const double* Ayy = ps.norm_yy.data();
    const double* m = ps.m.data();
    const std::int32_t* slot = ps.wall_slot.data();
    const double* wall_wx = ps.wall.wx.data();
    const double* wall_wy = ps.wall.wy.data();
    const double wxi = drift_velocity(ps.vx[i], ps.bx[i], half), wyi = drift_velocity(ps.vy[i], ps.by[i], half);
    for_each_in_segment(ps, nl, i, nl.ahead_end(i), nl.wall_end(i), rc2, [&](std::uint32_t j, double dx, double dy, double r2) {
      const double F0 = k_.F(std::sqrt(r2));
      double F = F0;
      if constexpr (Normalize) F = F0 * pair_scalar_normalisation(Axx[i] + Axx[j], Ayy[i] + Ayy[j]);
      drho_i += m[j] * F * ((wxi - wall_wx[slot[j]]) * dx + (wyi - wall_wy[slot[j]]) * dy);
      if constexpr (Normalize) T_i.add(V[j] * F0, dx, dy, r2);
    });
  }

  // The pairs of (L Y)_i = 2 D sum_j V_j (Y_i - Y_j) F_ij that fluid particle i handles,
  // through its windows (and its row, next to a cutting leaflet), eight candidates at a
  // time; the j sides written back into L. The octets' weights F0 and lane masks are the
  // sweep's, kept (neighbors/window_weights.hpp: same positions, so the same values bit
  // for bit; an octet without a pair is skipped before anything is loaded), normalised
  // here as the sweep normalised them. Returns i's sum.
  double window_stage_pairs(const ParticleSet& ps, const NeighborList& nl, std::uint32_t i, const double* Y,
                            const double* V, double* L, const WindowWeights& kept) const {
    using simd::D8;
    using simd::Mask8;
    const double* const Axxp = ps.norm_xx.data();
    const double* const Ayyp = ps.norm_yy.data();
    const double* const Vp = V;
    const double* const Yp = Y;
    double* const Lp = L;
    const D8 two_Dc(2.0 * diffusivity_), Y_i(Y[i]), V_i(V[i]), Axx_i(Axxp[i]), Ayy_i(Ayyp[i]);
    D8 L8;
    const std::uint32_t first[2] = {i + 1, nl.window_next_begin(i)}, last[2] = {nl.window_same_end(i), nl.window_next_end(i)};
    std::uint32_t o = kept.first_octet(i);
    for (int w = 0; w < 2; ++w)
      for (std::uint32_t j = first[w]; j < last[w]; j += 8, ++o) {
        const Mask8 in = kept.mask(o);
        if (!in) continue;
        D8 F = simd::load(kept.weights(o));
        if constexpr (Normalize)
          F = F * pair_scalar_normalisation(Axx_i + simd::load(in, Axxp + j), Ayy_i + simd::load(in, Ayyp + j));
        const D8 dr = two_Dc * (Y_i - simd::load(in, Yp + j)) * F;
        L8 = L8 + simd::load(in, Vp + j) * dr;
        simd::sub_from(in, Lp + j, V_i * dr);
      }
    double L_i = simd::sum(L8);
    const double rc2 = k_.rc * k_.rc, two_D = 2.0 * diffusivity_;
    for_each_in_segment(ps, nl, i, nl.begin(i), nl.window_row_end(i), rc2, [&](std::uint32_t j, double, double, double r2) {
      double F = k_.F(std::sqrt(r2));
      if constexpr (Normalize) F = F * pair_scalar_normalisation(Axxp[i] + Axxp[j], Ayyp[i] + Ayyp[j]);
      const double dr = two_D * (Y[i] - Y[j]) * F;
      L_i += V[j] * dr;
      L[j] -= V[i] * dr;
    });
    return L_i;
  }

  // The density diffusion over the step tau in s = stages_ Runge-Kutta-Legendre stages
  // (sph/rkl_stages.hpp), L the same operator as in the sweep (positions, volumes V and
  // normalisation of this step's sweep: its pair weights F, per list entry on the rows
  // (pair_F_of_entry), its octets' weights on the windows (kept; pair_F_of_entry null)), from
  // Y_0 = rho and L Y_0 = Lrho (the sweep's); returns Y_s (in A or B), of which the
  // caller adds (Y_s - rho) / tau to drho, so that the integrator's rho + tau drho
  // carries the continuity term and the diffused density. A, B: stage values.
  const double* diffusion_stages(ParticleSet& ps, const NeighborList& nl, double tau, const double* V,
                        const double* pair_F_of_entry, const WindowWeights* kept, double* L, double* A,
                        double* B) const {
    const std::size_t n = ps.size();
    const double two_D = 2.0 * diffusivity_;
    const Phase* phase = ps.phase.data();
    const double* rho = ps.rho.data();
    const Rkl1 rkl{stages_};
    // L Y over the fluid-fluid pairs, each once (L is zero on walls):
    //   (L Y)_i = 2 D sum_j V_j (Y_i - Y_j) F_ij.
    // An entry in the skin has F = 0 and adds nothing (x + 0 = x exactly).
    auto apply_L = [&](const double* Y) {
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) L[i] = 0.0;
      sweep_strips(nl, [&](std::uint32_t i) {
        if (phase[i] != Phase::fluid) return;
        if (!pair_F_of_entry) {  // the windows
          L[i] += window_stage_pairs(ps, nl, i, Y, V, L, *kept);
          return;
        }
        const double Yi = Y[i], Vi = V[i];
        double L_i = 0;
        nl.for_each_entry(i, nl.begin(i), nl.ahead_end(i), [&](std::uint32_t k, std::uint32_t j) {
          const double dr = two_D * (Yi - Y[j]) * pair_F_of_entry[k];
          L_i += V[j] * dr;
          L[j] -= Vi * dr;
        });
        L[i] += L_i;
      });
    };
    // Y_1 = Y_0 + mu~_1 tau L Y_0
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) A[i] = rho[i] + rkl.mu_tilde(1) * tau * L[i];
    const double* older = rho;  // Y_{j-2}
    double* last = A;           // Y_{j-1}
    for (int j = 2; j <= stages_; ++j) {
      apply_L(last);
      // Y_j = mu_j Y_{j-1} + nu_j Y_{j-2} + mu~_j tau L Y_{j-1}, into Y_{j-2}'s buffer
      // (B for j = 2: Y_0 is rho itself).
      double* next = j == 2 ? B : const_cast<double*>(older);
      const double mu = Rkl1::mu(j), nu = Rkl1::nu(j), mt = rkl.mu_tilde(j) * tau;
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i) next[i] = mu * last[i] + nu * older[i] + mt * L[i];
      older = last;
      last = next;
    }
    return last;
  }

  Kernel k_;
  double diffusivity_;                 // delta h c0 [m^2/s]
  int stages_;                         // Runge-Kutta-Legendre stages of the diffusion (1: in the sweep, forward Euler)
  // Used when the step has no shared scratch: two columns of the moments T_i, summed
  // by the sweep (A_i follows once it is complete), then the RKL stage values.
  StepScratch own_scratch_;
  WindowWeights own_weights_;  // the windows' weights when the step keeps none
};

template <class Kernel>
class SummationDensity final : public PhysicsTerm {
 public:
  SummationDensity(Kernel k, bool normalize) : k_(k), normalize_(normalize) {}
  std::string name() const override { return "summation_density"; }
  Stage stage() const override { return Stage::density; }
  bool needs_full_rows() const override { return true; }  // rho_i = sum_j m_j W_ij over i's row
  void apply(ParticleSet& ps, const StepContext& ctx) override {
    const double rc2 = k_.rc * k_.rc, w0 = k_.W(0.0);
    const std::size_t n = ps.size();
    next_rho_.resize(n);
    next_norm_.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (ps.phase[i] != Phase::fluid) continue;
      double s = ps.m[i] * w0;
      FourthMoment moment;
      for_each_in_support(ps, ctx.neighbors, i, rc2, [&](std::uint32_t j, double dx, double dy, double r2) {
        const double r = std::sqrt(r2);
        s += ps.m[j] * k_.W(r);
        moment.add(ps.m[j] / ps.rho[j] * k_.F(r), dx, dy, r2);
      });
      next_rho_[i] = s;
      next_norm_[i] = normalisation_tensor(moment);
    }
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (ps.phase[i] == Phase::fluid) ps.rho[i] = next_rho_[i];
    if (normalize_) commit_norm(ps, next_norm_);
  }

 private:
  Kernel k_;
  bool normalize_;
  std::vector<double> next_rho_;
  std::vector<NormTensor> next_norm_;
};

class TaitEosTerm final : public PhysicsTerm {
 public:
  TaitEosTerm(TaitEos eos, bool mean_gauge) : eos_(eos), mean_gauge_(mean_gauge) {}
  std::string name() const override { return "tait_eos"; }
  FluidPairs fluid_pairs() const override { return FluidPairs::none; }
  void apply(ParticleSet& ps, const StepContext&) override {
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (ps.phase[i] == Phase::fluid) ps.p[i] = eos_.pressure(ps.rho[i]);
    if (mean_gauge_) {
      const double sp = deterministic_sum(n, [&](std::size_t i) { return ps.phase[i] == Phase::fluid ? ps.p[i] : 0.0; });
      const double nf = deterministic_sum(n, [&](std::size_t i) { return ps.phase[i] == Phase::fluid ? 1.0 : 0.0; });
      // The mean is set to the background pressure (0 unless the scene adds one).
      const double shift = sp / nf - eos_.p_background;
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        if (ps.phase[i] == Phase::fluid) ps.p[i] -= shift;
    }
  }

 private:
  TaitEos eos_;
  bool mean_gauge_;
};

class BodyForce final : public PhysicsTerm {
 public:
  std::string name() const override { return "body_force"; }
  FluidPairs fluid_pairs() const override { return FluidPairs::none; }
  void apply(ParticleSet& ps, const StepContext& ctx) override {
    const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
      if (ps.phase[i] == Phase::fluid) {
        ps.ax[i] += ctx.gx;
        ps.ay[i] += ctx.gy;
      }
  }
};

}  // namespace

std::unique_ptr<PhysicsTerm> make_continuity(const ResolvedScene& rs) {
  return with_kernel(rs.scene.numerics.kernel, rs.derived.support, [&](auto k) -> std::unique_ptr<PhysicsTerm> {
    const double D = rs.derived.density_diffusion * rs.derived.h * rs.derived.sound_speed;
    return with_flag(rs.scene.numerics.gradient_normalization, [&](auto normalize) {
      return with_flag(D > 0, [&](auto diffuse) {
        return with_flag(rs.derived.transport_factor > 0, [&](auto drift) -> std::unique_ptr<PhysicsTerm> {
          return std::make_unique<
              Continuity<decltype(k), decltype(normalize)::value, decltype(diffuse)::value, decltype(drift)::value>>(
              k, D, rs.derived.diffusion_stages);
        });
      });
    });
  });
}
std::unique_ptr<PhysicsTerm> make_summation_density(const ResolvedScene& rs) {
  return with_kernel(rs.scene.numerics.kernel, rs.derived.support, [&](auto k) -> std::unique_ptr<PhysicsTerm> {
    return std::make_unique<SummationDensity<decltype(k)>>(k, rs.scene.numerics.gradient_normalization);
  });
}
std::unique_ptr<PhysicsTerm> make_tait_eos(const ResolvedScene& rs) { 
  return std::make_unique<TaitEosTerm>(eos_of(rs), rs.scene.numerics.pressure_gauge == PressureGauge::mean);
}
std::unique_ptr<PhysicsTerm> make_body_force(const ResolvedScene&) { return std::make_unique<BodyForce>(); }

}  // namespace dmhs
