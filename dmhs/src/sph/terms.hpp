#pragma once
// Factories of the built-in SPH terms (each implemented in its own file).
#include <memory>

#include "physics/physics_term.hpp"

namespace dmhs {

std::unique_ptr<PhysicsTerm> make_continuity(const ResolvedScene& rs);
std::unique_ptr<PhysicsTerm> make_summation_density(const ResolvedScene& rs);
std::unique_ptr<PhysicsTerm> make_tait_eos(const ResolvedScene& rs);
std::unique_ptr<PhysicsTerm> make_generalized_wall(const ResolvedScene& rs);
std::unique_ptr<PhysicsTerm> make_sph_fluid(const ResolvedScene& rs);
std::unique_ptr<PhysicsTerm> make_body_force(const ResolvedScene& rs);

}  // namespace dmhs
