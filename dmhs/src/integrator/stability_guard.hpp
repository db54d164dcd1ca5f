#pragma once
// Stability guard: every few steps, look for a flexible leaflet that blew up (a
// leaflet particle non-finite or faster than sound), NaN, density deviation above
// the limit, and fluid particles that left the fluid domain through a wall (more
// than dx/4 behind the wall surface). On a violation it returns a diagnosis: what,
// where, when and the likely cause. The leaflet comes first: once it blows up, the
// fluid it throws about fails every other test, and those diagnoses would blame the
// sound speed.
#include <optional>
#include <string>
#include <vector>

#include "geometry/domain_shape.hpp"
#include "particles/particle_set.hpp"
#include "scene/resolved_scene.hpp"

namespace dmhs {

struct Diagnosis {
  std::string what;   // e.g. "density deviation 4.1 % above the 3 % limit"
  std::string where;  // particle id and position
  std::string when;   // step and simulated time
  std::string cause;  // likely cause and remedy
  // Short labels for stability maps: the failure mode ("leaflet blow-up", "NaN",
  // "wall penetration", "density blow-up", "fluid crossing a leaflet") and the kind
  // of likely cause ("added mass", "Mach", "time step", "tensile instability or
  // resolution", "leaflet too thin or too fast").
  std::string mode;
  std::string cause_tag;
  std::string message() const;
};

class StabilityGuard {
 public:
  StabilityGuard(const ResolvedScene& rs, DomainShape g);
  std::optional<Diagnosis> check(const ParticleSet& ps, double t, long long step) const;

 private:
  struct Cause {
    std::string tag, text;
  };
  Cause likely_cause(const ParticleSet& ps, const std::string& kind) const;
  std::optional<Diagnosis> check_leaflets(const ParticleSet& ps, const std::string& when) const;
  std::string leaflet_cause() const;
  double rho0_, limit_, c0_, mach_design_, u_max_;
  bool flexible_leaflets_;
  double coupling_dt_omega_;   // dt c0 sqrt(2 rho_f / (dx rho_s d)): the explicit leaflet coupling's step (added mass)
  double apart_dt_omega_;      // dt_apart c0 sqrt(rho_f / (dx rho_s d)): the same while the leaflets are apart (0: no such step)
  bool impedance_;              // the impedance step is on
  double penetration_tolerance_;  // [m] behind the wall surface (dx/4)
  double dt_over_limit_;          // dt / its stability limit (> 1 only with numerics.beyond_limits)
  std::string dt_limited_by_;     // the criterion that sets that limit
  DomainShape geom_;
  // The wall test's prefilter (valve geometry only; check): per particle id, where its
  // signed wall distance was last evaluated and that distance (x, y, d) [m], d = -inf
  // before the first evaluation. Not state: a guard that starts without it finds the
  // same particles behind a wall.
  struct SeenDistance {
    double x, y, d;
  };
  mutable std::vector<SeenDistance> seen_;
};

}  // namespace dmhs
