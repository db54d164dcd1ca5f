#pragma once
// Wall shear stress on the walls and the leaflets, from both sides, on the mesh's
// boundary faces (patches "walls" and "leaflets" of the OpenFOAM case):
//   mesh       |wallShearStress| of each face times the density, averaged over the
//              mesh samples;
//   particles  the particle shear stress tau = mu sqrt(2 S:S) (equal to |tau_w| at a
//              no-slip wall) extrapolated to the face centre by first-order MLS from the
//              fluid on the face's own side only (one-sided support: a face of a thin
//              leaflet must not see the fluid behind it), averaged over the particle
//              samples; faces the particles do not cover are flagged.
// Per patch: the length-weighted relative L2 error along the boundary and, on each
// side of the axis, the peak of each method, where it is, the relative difference of
// the peaks and the distance between their locations -- raw, and of the field
// averaged over `filter_width` along the boundary (the raw peaks sit on corners where
// the wall shear stress is singular and resolution-dependent).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "compare/interpolation.hpp"
#include "compare/samples.hpp"

namespace dmhs::compare {

nlohmann::json wall_shear_comparison(const std::vector<std::filesystem::path>& mesh_vtus, double density,
                                     const Samples& cells, const std::vector<Samples>& particle_samples,
                                     const InterpolationOptions& base, double filter_width);

}  // namespace dmhs::compare
