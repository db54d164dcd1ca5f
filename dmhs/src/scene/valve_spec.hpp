#pragma once
// The parameters of the paper's 2D bicuspid valve (scene section [valve] plus the
// channel's half-width and periodic length), shared by the scene, the analytic
// geometry (geometry/valve_geometry.hpp) and the mesh generator.
namespace dmhs {

struct ValveSpec {
  double half_width = 0.0125;       // Z [m]
  double chamber_radius = 0.0215;   // R [m]
  double leaflet_length = 0.016;    // L [m]
  double leaflet_thickness = 0.001; // t [m]
  double opening_angle = 0.0;       // theta [rad], tilt of the leaflets towards the axis
  double root_fillet_radius = 0.001; // r_f [m]: fillet between a leaflet's outer face and the chamber wall (0: none)
  double length = 0.086;            // periodic length Lx [m] (default 4 R)
};

/// Throws std::invalid_argument naming the [valve] / [geometry] key and its allowed
/// range for a shape that cannot be built (chamber not wider than the channel,
/// periodic length too short, leaflet tips outside the chamber, leaflets touching).
void check_valve_spec(const ValveSpec& s);

}  // namespace dmhs
