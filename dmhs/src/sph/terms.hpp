#pragma once
// Factories of the built-in SPH terms (each implemented in its own file).
#include <memory>

#include "physics/physics_term.hpp"
#include "sph/tait_eos.hpp"

namespace dmhs {

/// The transport-velocity shift from its pair sums: b_i = -(p_b / m_i) sum_j (V_i^2 +
/// V_j^2) F_ij r_ij, the sums (held in b) complete; p_b [Pa] for this step.
void scale_transport_sums(ParticleSet& ps, double p_background);

/// The scene's equation of state (rho0, B = rho0 c0^2/gamma, gamma, background pressure).
TaitEos eos_of(const ResolvedScene& rs);

std::unique_ptr<PhysicsTerm> make_continuity(const ResolvedScene& rs);
std::unique_ptr<PhysicsTerm> make_summation_density(const ResolvedScene& rs);
std::unique_ptr<PhysicsTerm> make_tait_eos(const ResolvedScene& rs);
/// Scales the fluid densities so that sum m / rho = M / rho0 (sph/volume_hold.cpp).
std::unique_ptr<PhysicsTerm> make_volume_hold(const ResolvedScene& rs);
std::unique_ptr<PhysicsTerm> make_generalized_wall(const ResolvedScene& rs);
std::unique_ptr<PhysicsTerm> make_sph_fluid(const ResolvedScene& rs);
std::unique_ptr<PhysicsTerm> make_body_force(const ResolvedScene& rs);
std::unique_ptr<PhysicsTerm> make_transport_velocity(const ResolvedScene& rs);
/// sph_fluid and transport_velocity in one neighbour sweep (same pairs, same results).
std::unique_ptr<PhysicsTerm> make_sph_fluid_transport(const ResolvedScene& rs);

}  // namespace dmhs
