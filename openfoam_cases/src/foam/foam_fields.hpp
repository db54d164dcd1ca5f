#pragma once
// Reading and writing OpenFOAM ASCII fields: enough for cell-centre lists (written by
// `postProcess -func writeCellCentres`) and for the nonuniform initial velocity.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace dmhs::foam {

using Vec3 = std::array<double, 3>;

/// The whole text of a file; throws std::runtime_error naming it when it cannot be read.
std::string read_text(const std::filesystem::path& file);

/// The internalField of an ASCII volVectorField file (uniform fields give an empty list).
std::vector<Vec3> read_internal_vectors(const std::filesystem::path& file);

/// The `value` list of one patch in the boundaryField of an ASCII volVectorField file.
std::vector<Vec3> read_patch_vectors(const std::filesystem::path& file, const std::string& patch);

/// "nonuniform List<vector> N ( (x y z) ... )" for a field entry.
std::string nonuniform_vectors(const std::vector<Vec3>& v);

/// The FoamFile header of a dictionary or field file.
std::string foam_header(const std::string& cls, const std::string& object, const std::string& location = "");

}  // namespace dmhs::foam
