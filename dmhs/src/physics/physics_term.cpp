#include "physics/physics_term.hpp"

#include <fmt/format.h>

#include "scene/scene_error.hpp"
#include "sph/terms.hpp"

namespace dmhs {

std::unique_ptr<PhysicsTerm> TermRegistry::create(const std::string& name, const ResolvedScene& rs) const {
  auto it = factories_.find(name);
  if (it == factories_.end())
    throw SceneError(fmt::format("physics term '{}' is not registered; known terms: {}", name, fmt::join(names(), ", ")));
  return it->second(rs);
}

std::vector<std::string> TermRegistry::names() const {
  std::vector<std::string> n;
  for (const auto& [k, v] : factories_) n.push_back(k);
  return n;
}

TermRegistry builtin_terms() {
  TermRegistry r;
  r.add("continuity", make_continuity);
  r.add("summation_density", make_summation_density);
  r.add("tait_eos", make_tait_eos);
  r.add("volume_hold", make_volume_hold);
  r.add("generalized_wall", make_generalized_wall);
  r.add("sph_fluid", make_sph_fluid);
  r.add("body_force", make_body_force);
  r.add("transport_velocity", make_transport_velocity);
  r.add("sph_fluid_transport", make_sph_fluid_transport);
  return r;
}

std::vector<std::string> terms_for(const ResolvedScene& rs) {
  std::vector<std::string> t;
  t.push_back(rs.scene.numerics.density == DensityMethod::summation ? "summation_density" : "continuity");
  if (rs.derived.hold_volume) t.push_back("volume_hold");  // before the EOS reads the densities
  // With the transport velocity on, its pair sum runs in the momentum sweep.
  t.insert(t.end(), {"tait_eos", "generalized_wall", rs.derived.transport_factor > 0 ? "sph_fluid_transport" : "sph_fluid",
                     "body_force"});
  return t;
}

}  // namespace dmhs
