#pragma once
// The gmsh input (.geo) for a one-cell-thick 2D case: the fluid outline (the shared
// boundary loop of geometry/boundary_loop.hpp, exact lines and circular arcs) as one
// plane surface, meshed with Frontal-Delaunay triangles recombined into quads
// (Mesh.Algorithm 6 + RecombineAll; algorithm 8 and Periodic Curve crash gmsh
// 4.8.4 here), cell sizes from distance fields:
//   size(d) = h_wall + (h_core - h_wall) min(1, d / d_wall)   near walls and leaflets,
//   size(d) = h_tip  + (h_core - h_tip)  min(1, d / d_tip)    near the leaflet tips,
// the smaller of the two; the inlet and outlet sections carry the same node
// distribution so that the periodic pair couples face to face. A rectangle (the
// plain channel) is meshed structured (transfinite), graded towards the walls. Extruded one layer in
// z; physical surfaces name the patches (walls, leaflets, inlet, outlet, frontAndBack).
#include <string>
#include <vector>

#include "geometry/boundary_loop.hpp"

namespace dmhs::foam {

struct MeshSizes {
  double core = 0;       // h_core [m]
  double wall = 0;       // h_wall [m] on walls and leaflets
  double wall_band = 0;  // d_wall [m]: distance over which the size grows to h_core
  double tip = 0;        // h_tip [m] at the leaflet tips (0: no tip refinement)
  double tip_band = 0;   // d_tip [m]
  int section_nodes = 0; // nodes on the inlet and outlet sections
  double thickness = 0;  // extrusion depth in z [m]
};

/// The .geo text. Arcs are split into pieces of at most 90 degrees (gmsh's Circle
/// takes the shorter arc between its end points). `tip_centres`: the centres of the
/// round leaflet tips (for the tip refinement).
std::string gmsh_geo(const std::vector<BoundarySegment>& loop, const MeshSizes& sizes,
                     const std::vector<Vec2>& tip_centres);

}  // namespace dmhs::foam
