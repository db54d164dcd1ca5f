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
// When the particle snapshots carry the walls' viscous force on each fluid particle
// ("wall_viscous_force"), also the traction route ("traction" beside "raw" and
// "filtered", and "traction_errors"): minus those forces, summed onto the nearest
// faces and along the boundary over `filter_width`, divided by the length -- the
// momentum the fluid gives the wall, with no kernel smoothing of the stress, compared
// with the mesh's field averaged over the same width.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "compare/interpolation.hpp"
#include "compare/samples.hpp"

namespace dmhs::compare {

/// The particle side of the traction route. Minus each fluid particle's wall force
/// ("wall_viscous_force") is the traction on the wall; it is laid on the boundary about
/// the face nearest to the particle (over all patches, so the fluid beside a leaflet
/// root is not counted twice), spread over the faces within `spread` of that face with
/// the weights (1 - d/spread) x length, normalised (binning into the nearest face alone
/// aliases the particle spacing against the faces': +-10 % along a straight wall), and
/// projected on each receiving face's tangent t = (n_y, -n_x) (n = field "normal",
/// into the fluid: one orientation along the whole boundary). Per face of `faces`: the
/// tangential force it received averaged over the samples [N/m], and from how many
/// particle forces. Empty if a sample has no wall force field.
struct FaceTraction {
  std::vector<double> force;
  std::vector<int> hits;
};
FaceTraction traction_on_faces(const Samples& faces, const std::vector<Samples>& particle_samples, double spread);

/// The traction's wall shear stress over `width` about each face: |sum of the
/// tangential forces of the faces within width/2 (same side of the axis, y of the
/// same sign)| / (sum of their lengths) [Pa] -- the force-weighted counterpart of a
/// length-weighted average of |tau| (the two agree where the stress keeps its
/// direction over the window). NaN where no particle force reached the window.
std::vector<double> windowed_traction(const std::vector<double>& force, const std::vector<int>& hits,
                                      const Samples& faces, double width);

/// `spread` [m]: half-width over which each particle's wall force is laid along the
/// boundary (the particle spacing). `boundary`, if given, gets every face of both patches (centre, length as weight)
/// with fields "patch" (0 walls, 1 leaflets), "normal" (2, into the fluid), and the
/// wall shear stress [Pa] "mesh", "mesh_filtered", "particle_mls",
/// "particle_mls_filtered" and, with wall forces, "particle_traction".
nlohmann::json wall_shear_comparison(const std::vector<std::filesystem::path>& mesh_vtus, double density,
                                     const Samples& cells, const std::vector<Samples>& particle_samples,
                                     const InterpolationOptions& base, double filter_width, double spread,
                                     Samples* boundary = nullptr);

}  // namespace dmhs::compare
