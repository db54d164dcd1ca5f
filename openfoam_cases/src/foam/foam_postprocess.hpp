#pragma once
// After a pimpleFoam run: the quantities the comparison needs, in the particle
// solver's definitions.
//   * shear stress tau = mu sqrt(2 S:S), S = (grad U + grad U^T) / 2, as a cell field
//     "shear_stress" [Pa] added to every VTK time step (from the grad(U) function
//     object's field), and its time average (fieldAverage of |devReff|, see
//     foam_dictionaries.cpp) as "mean_shear_stress";
//   * the driving body force g(t) of meanVelocityForce (its "pressure gradient"),
//     the driving pressure drop rho g Lx [Pa], its mean and batch-means standard error
//     over the averaging window and the first statistically steady time by the
//     particle side's test (analysis/steadiness.hpp).
#include <filesystem>

#include <nlohmann/json.hpp>

namespace dmhs::foam {

/// Adds "shear_stress" to each VTK/*/internal.vtu that has a "grad(U)" array, and
/// "mean_shear_stress" (rho |devReff|Mean / sqrt 2) where fieldAverage wrote one;
/// returns the number of files updated.
int add_shear_stress_to_vtk(const std::filesystem::path& case_dir, double dynamic_viscosity, double density);

/// g(t) from log.pimpleFoam (the last meanVelocityForce line of each time step),
/// written to postProcessing/dmhs/driving_force.csv; statistics as JSON.
nlohmann::json driving_force_statistics(const std::filesystem::path& case_dir, const nlohmann::json& info);

/// Inlet/outlet set-up: the pressure drop rho (<p>_inlet - <p>_outlet) [Pa] from the
/// area-averaged section pressures, written to postProcessing/dmhs/section_pressure_drop.csv;
/// mean and standard error over the averaging window as JSON.
nlohmann::json section_pressure_drop_statistics(const std::filesystem::path& case_dir, const nlohmann::json& info);

}  // namespace dmhs::foam
