#include "membrane/leaflet_chain.hpp"

#include <cmath>

#include "geometry/valve_geometry.hpp"
#include "scene/scene_error.hpp"

namespace dmhs::membrane {

ClampedChainSpec leaflet_chain_spec(const ResolvedScene& rs, int k) {
  const Scene& s = rs.scene;
  if (s.geometry != GeometryKind::valve || s.membrane.model != MembraneModel::mass_spring)
    throw SceneError("membrane.model: a leaflet chain needs geometry.type = \"valve\" and membrane.model = "
                     "\"mass_spring\"");
  const ValveGeometry g(s.valve);
  const Vec2 root = g.leaflet_root(k), tip = g.leaflet_tip(k);
  const MembraneDerived& m = rs.derived.membrane;
  ClampedChainSpec c;
  c.clamp_x = root.x;
  c.clamp_y = root.y;
  c.angle = std::atan2(tip.y - root.y, tip.x - root.x);
  c.free_beads = m.free_beads;
  c.spacing = m.spacing;
  c.mass_per_length = m.mass_per_length;
  c.k = {m.k_bond, m.k_hinge};
  return c;
}

}  // namespace dmhs::membrane
