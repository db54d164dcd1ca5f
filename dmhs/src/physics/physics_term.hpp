#pragma once
// A physics term acts on the whole particle set once per step (LAMMPS "style"):
// dispatch is once per term per step; the pair loops inside are concrete, inlined
// code with no virtual calls.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "neighbors/neighbor_list.hpp"
#include "neighbors/window_weights.hpp"
#include "particles/particle_set.hpp"
#include "physics/step_scratch.hpp"
#include "scene/resolved_scene.hpp"

namespace dmhs {

struct StepContext {
  double time;        // time at which forces are evaluated [s]
  double dt;          // current step [s]
  double gx, gy;      // body acceleration at `time` [m/s^2]
  const NeighborList& neighbors;
  // Shared scratch of the terms (physics/step_scratch.hpp); null: a term uses its own.
  StepScratch* scratch = nullptr;
  // The transport velocity's background pressure is derived for the scene's step dt
  // (p_b dt held, scene/resolve.cpp); a step regime of another length dt' (flexible
  // leaflets apart, integrator/simulation.hpp) scales it by dt / dt'.
  double transport_scale = 1.0;
  // The window octets' kernel weights (neighbors/window_weights.hpp), for a term that
  // keeps them for the sweeps after it or reads what an earlier sweep kept over the
  // same positions; null: every sweep forms its own.
  WindowWeights* window_weights = nullptr;
  /// `count` doubles of scratch: the shared buffer, else the term's own `fallback`.
  double* scratch_doubles(StepScratch& fallback, std::size_t count) const {
    return (scratch ? *scratch : fallback).doubles(count);
  }
};

/// How a term reads the fluid-fluid pairs of the neighbour list: not at all, through
/// the fluid rows, or through the fluid windows when the list has them (neighbors/
/// window_sweep.hpp; else through the rows). The list makes windows when a term asks
/// for them, and leaves the fluid pairs out of the rows when no term reads the rows.
enum class FluidPairs { none, rows, windows };

/// When a term runs inside a step: the density stage (continuity or summation)
/// follows the drift, the force stage follows the density update.
enum class Stage { density, force };

class PhysicsTerm {
 public:
  virtual ~PhysicsTerm() = default;
  virtual std::string name() const = 0;
  virtual Stage stage() const { return Stage::force; }
  /// True if the term visits fluid particles' whole neighbourhoods from their own side
  /// (the neighbour list then keeps full rows; neighbors/neighbor_list.hpp).
  virtual bool needs_full_rows() const { return false; }
  /// How the term reads the fluid-fluid pairs (the safe answer, the rows, unless a term
  /// says otherwise).
  virtual FluidPairs fluid_pairs() const { return FluidPairs::rows; }
  /// Accumulate into ax, ay, drho (zeroed by the integrator before the first term)
  /// or set auxiliary fields (pressure, wall state) that later terms read.
  virtual void apply(ParticleSet& ps, const StepContext& ctx) = 0;
};

/// Terms registered by name; a scene switches terms on by name.
class TermRegistry {
 public:
  using Factory = std::function<std::unique_ptr<PhysicsTerm>(const ResolvedScene&)>;
  void add(const std::string& name, Factory f) { factories_[name] = std::move(f); }
  std::unique_ptr<PhysicsTerm> create(const std::string& name, const ResolvedScene& rs) const;
  std::vector<std::string> names() const;

 private:
  std::map<std::string, Factory> factories_;
};

/// Registry holding every built-in term.
TermRegistry builtin_terms();

/// Term names a scene needs, in execution order.
std::vector<std::string> terms_for(const ResolvedScene& rs);

}  // namespace dmhs
