#pragma once
// A scene's dimensionless groups (dimensionless_groups.hpp) with every input
// named and its source stated: the fluid, the channel, the forcing frequency,
// the reference velocity U (given, the scene's expected channel maximum, or
// measured in a run), and the leaflet's E, F, d with the chain's k_b, k_a
// they map to (membrane/chain_stiffness.hpp).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "scene/resolved_scene.hpp"
#include "similarity/dimensionless_groups.hpp"

namespace dmhs::similarity {

struct LeafletProperties {
  double flexural_rigidity = 0;  // F = E' d^3 / 12 per depth [N m] (EI of a 1 m deep strip [N m^2])
  double thickness = 0;          // d [m]: the plate the chain stands for, sqrt(12 k_a / k_b)
  double modulus_plane_strain = 0;        // E' = E / (1 - nu^2) [Pa]
  std::optional<double> youngs_modulus;   // E [Pa], where the scene gives E and nu
  double k_bond = 0, k_hinge = 0;         // k_b [N/m^2], k_a [N] at the bead spacing
  double spacing = 0;                     // bead spacing l [m] at the scene's resolution
  std::string stiffness_source;
};

struct SceneGroups {
  std::string scene;
  GroupInputs inputs;
  std::string velocity_source;
  std::optional<LeafletProperties> leaflet;  // only for a mass-spring membrane
  Groups groups;
};

/// The channel's maximum velocity a scene expects: forcing.peak_velocity where given,
/// else the exact plane-channel maximum of its forcing (Poiseuille g Z^2 / (2 nu),
/// 1.5 U_mean for a flux target, the periodic Womersley centreline amplitude).
double expected_channel_velocity(const ResolvedScene& rs, std::string& source);

/// U measured in a run directory: the largest |u| of its probes.csv column
/// channel_max_velocity_m_per_s (valve runs: the maximum across the channel section
/// the flow comes from), else of centreline_velocity_m_per_s (channel runs).
struct MeasuredVelocity {
  double value = 0;  // [m/s]
  double time = 0;   // when it occurred [s]
  std::string column;
};
MeasuredVelocity max_channel_velocity(const std::filesystem::path& run_dir);

/// velocity: U to use; unset = expected_channel_velocity.
SceneGroups scene_groups(const ResolvedScene& rs, std::optional<double> velocity = {},
                         const std::string& velocity_source = "");

std::string describe(const SceneGroups& g);
nlohmann::json to_json(const SceneGroups& g);

}  // namespace dmhs::similarity
