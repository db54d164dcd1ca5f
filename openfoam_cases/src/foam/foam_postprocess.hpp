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
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace dmhs::foam {

/// Adds "shear_stress" to each VTK/*/internal.vtu that has a "grad(U)" array, and
/// "mean_shear_stress" (rho |devReff|Mean / sqrt 2) where fieldAverage wrote one;
/// returns the number of files updated.
int add_shear_stress_to_vtk(const std::filesystem::path& case_dir, double dynamic_viscosity, double density);

/// One column of a probe table: its name and values.
struct ProbeColumn {
  std::string name;
  std::vector<double> v;
};

/// The probes function object's series (postProcessing/probes/<start>/U and p, over a
/// run and its continuations) at the
/// points named info["probe_names"], written to postProcessing/dmhs/probes.csv with
/// the particle run's column names: time_s, then {name}_u_m_per_s, {name}_v_m_per_s,
/// {name}_p_pa (p = rho p_kinematic) per probe. Empty when there are none.
std::vector<ProbeColumn> probe_series(const std::filesystem::path& case_dir, const nlohmann::json& info);

/// The flow statistics of a finished run, as JSON:
///   * matched: the driving pressure drop rho g Lx [Pa] (g of meanVelocityForce from
///     log.pimpleFoam, series in postProcessing/dmhs/driving_force.csv); paper: the
///     inlet-outlet drop rho (<p>_in - <p>_out) of the area-averaged section pressures
///     (postProcessing/dmhs/section_pressure_drop.csv);
///   matched with a prescribed g(t): the flow rate it gives, as the bulk velocity
///     Q / (2 Z) from the volume-mean velocity (postProcessing/dmhs/bulk_velocity.csv,
///     reported for every set-up);
///   * probe means (probes.csv above);
///   each with its mean and batch-means standard error over the averaging window;
///   * the first statistically steady time by the particle side's test
///     (analysis/steadiness.hpp) on the force and the probe velocities, and whether
///     the averaging window began after it ("averaged_after_steady").
nlohmann::json flow_statistics(const std::filesystem::path& case_dir, const nlohmann::json& info);

}  // namespace dmhs::foam
