#pragma once
// The fluid domain of a resolved scene, whichever geometry it uses: the plane
// channel or the valve. The integrator, the stability guard and the probes ask
// it only what every geometry can answer (periodic length, signed distance to the
// nearest wall or leaflet); the valve's own queries stay on ValveGeometry.
#include <optional>

#include "geometry/channel_geometry.hpp"
#include "geometry/valve_geometry.hpp"
#include "scene/resolved_scene.hpp"

namespace dmhs {

class DomainShape {
 public:
  explicit DomainShape(const ResolvedScene& rs)
      : channel_{rs.scene.channel.half_width, rs.derived.length} {
    if (rs.scene.geometry == GeometryKind::valve) {
      ValveSpec v = rs.scene.valve;
      v.length = rs.derived.length;
      valve_.emplace(v);
      flexible_leaflets_ = rs.scene.membrane.model == MembraneModel::mass_spring;
    }
  }

  double length() const { return channel_.length; }
  double half_width() const { return channel_.half_width; }
  /// Signed distance to the nearest wall or (rigid) leaflet surface: > 0 in the fluid
  /// [m]. Flexible leaflets move away from the geometry's rest shape: only the walls
  /// count then (the leaflets' side is watched by integrator/leaflet_crossings.hpp).
  double signed_distance(double x, double y) const {
    if (!valve_) return channel_.signed_distance(x, y);
    return flexible_leaflets_ ? valve_->wall_distance(x, y) : valve_->query(x, y).distance;
  }
  bool flexible_leaflets() const { return flexible_leaflets_; }
  double wrap_x(double x) const { return channel_.wrap_x(x); }
  /// The valve geometry, or null for the plane channel.
  const ValveGeometry* valve() const { return valve_ ? &*valve_ : nullptr; }

 private:
  ChannelGeometry channel_;
  std::optional<ValveGeometry> valve_;
  bool flexible_leaflets_ = false;
};

}  // namespace dmhs
