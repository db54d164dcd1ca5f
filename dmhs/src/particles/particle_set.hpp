#pragma once
// Structure-of-arrays particle storage shared by every physics term.
// Fluid and wall particles live in one set (distinguished by `phase`) so that a
// single neighbour list and cell sort serve both.
#include <cstdint>
#include <vector>

namespace dmhs {

enum class Phase : std::uint8_t { fluid = 0, wall = 1 };

struct ParticleSet {
  // Kinematics [m], [m/s], [m/s^2]
  std::vector<double> x, y, vx, vy, ax, ay;
  // Velocity seen by the viscous term: fluid -> predicted v(t+dt); wall -> ghost
  // velocity of the generalized wall condition (2 v_wall - extrapolated fluid v).
  std::vector<double> ux, uy;
  // Velocity seen by the continuity equation: fluid -> predicted v; wall -> its own velocity.
  std::vector<double> wx, wy;
  // Density [kg/m^3], its rate [kg/m^3/s], pressure [Pa], mass per unit depth [kg/m]
  std::vector<double> rho, drho, p, m;
  // Shear stress magnitude tau = mu sqrt(2 S:S) [Pa] (filled at output times)
  std::vector<double> tau;
  // Normalisation tensor A_i of the SPH operators (sph/moment_tensor.hpp): a pair's
  // kernel gradient is weighted by e . (A_i + A_j)/2 . e; I / C0 on the square lattice,
  // I for a complete continuous support [dimensionless].
  std::vector<double> norm_xx, norm_xy, norm_yy;
  // Transport-velocity formulation (Adami, Hu & Adams 2013): background-pressure
  // acceleration b [m/s^2] measured in the force stage; the particle drifts with
  // v + dt/2 b during the next step.
  std::vector<double> bx, by;
  // Wall particles: unit normal of the wall surface pointing into the fluid, and the
  // particle's depth below that surface [m] (set from the geometry when generated).
  std::vector<double> wall_nx, wall_ny, wall_depth;
  // Leaflet copies: face code 1 + 4 k + face (see neighbors/leaflet_faces.hpp): the
  // particle interacts only with fluid nearest to that face of leaflet k; 0 otherwise.
  std::vector<double> face;
  std::vector<Phase> phase;
  std::vector<std::int32_t> id;  // stable identity across re-sorting

  std::size_t size() const { return x.size(); }
  /// The isotropic normalisation A_k = I / C (C = lattice moment C0, or 1 for none).
  void set_isotropic_norm(std::size_t k, double C) {
    norm_xx[k] = norm_yy[k] = 1.0 / C;
    norm_xy[k] = 0.0;
  }
  /// Visit every per-particle real array (one list for resize, permute and checkpoints).
  template <class F>
  void for_each_real_array(F&& f) {
    for (auto* v : {&x, &y, &vx, &vy, &ax, &ay, &ux, &uy, &wx, &wy, &rho, &drho, &p, &m, &tau, &norm_xx, &norm_xy, &norm_yy, &bx, &by,
                    &wall_nx, &wall_ny, &wall_depth, &face})
      f(*v);
  }
  void resize(std::size_t n);
  /// Reorder every array: new[i] = old[order[i]].
  void permute(const std::vector<std::uint32_t>& order);
  std::size_t count(Phase ph) const;
};

}  // namespace dmhs
