#pragma once
// Particle snapshots as VTK XML PolyData (.vtp, through VTK's writer) and the
// ParaView .pvd collection that lists them with their times.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "particles/particle_set.hpp"

namespace dmhs {

/// A named per-point field: 1 component (scalar) or 3 (vector, z = 0 in 2D).
struct PointField {
  std::string name;
  int components = 1;
  std::vector<double> values;  // size = points * components
};

/// Write all particles (fluid and walls) with velocity, density, pressure, mass, phase
/// and id as point data, plus the `extra` per-particle fields (a run's snapshots add
/// "shear_stress" and "wall_viscous_force"); atomic.
void write_particles_vtp(const std::filesystem::path& path, const ParticleSet& ps, double time,
                         const std::vector<PointField>& extra = {});

/// Copy into `kept` only the arrays write_particles_vtp writes (positions, velocity,
/// density, pressure, mass, phase, id; the others are left empty), reusing kept's
/// storage: a state to write later, at 57 of the set's ~150 bytes per particle.
void keep_snapshot_fields(const ParticleSet& ps, ParticleSet& kept);

/// Write points (x, y, 0) with the given point fields as VTK XML PolyData; atomic.
void write_points_vtp(const std::filesystem::path& path, const std::vector<double>& x, const std::vector<double>& y,
                      const std::vector<PointField>& fields, double time);

/// Write polylines (one cell each, closed ones repeat their first point) with a
/// per-cell integer "curve" index; atomic.
void write_polylines_vtp(const std::filesystem::path& path,
                         const std::vector<std::vector<std::pair<double, double>>>& lines,
                         const std::vector<bool>& closed);

/// Read a .vtp particle snapshot back (positions, velocity, density, pressure, phase,
/// id, and mass when present).
ParticleSet read_particles_vtp(const std::filesystem::path& path);

class PvdSeries {
 public:
  explicit PvdSeries(std::filesystem::path pvd_path) : path_(std::move(pvd_path)) {}
  /// Record a snapshot file (relative to the .pvd) and rewrite the .pvd atomically.
  void add(double time, const std::string& relative_file);
  const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }
  void set_entries(std::vector<std::pair<double, std::string>> e) { entries_ = std::move(e); }
  void write() const;

 private:
  std::filesystem::path path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace dmhs
