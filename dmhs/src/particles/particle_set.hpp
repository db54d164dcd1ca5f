#pragma once
// Structure-of-arrays particle storage shared by every physics term.
// Fluid and wall particles live in one set (distinguished by `phase`) so that a
// single neighbour list and cell sort serve both.
#include <cstdint>
#include <vector>

namespace dmhs {

enum class Phase : std::uint8_t { fluid = 0, wall = 1 };

struct ParticleSet {
  // Every array holds what its comment says between the integrator's stages. Within a
  // stage some are borrowed as a term's per-particle sums (memory: the largest term's
  // scratch sets a run's peak): in the density stage p, ax, ay and the fluid's norm_xy
  // (continuity, sph/density_terms.cpp), in the force stage drho (momentum,
  // sph/sph_fluid.cpp). A new term reading one of those inside that stage must move
  // the borrower's sums elsewhere first.
  // Kinematics [m], [m/s], [m/s^2]
  std::vector<double> x, y, vx, vy, ax, ay;
  // Velocity seen by the viscous term: fluid -> predicted v(t+dt); wall -> ghost
  // velocity of the generalized wall condition (2 v_wall - extrapolated fluid v).
  std::vector<double> ux, uy;
  // (The velocity a fluid particle has in the continuity equation, w = v + dt/2 b --
  // the velocity it drifts with -- is not stored: the density stage forms it from v
  // and b, which hold v^{n+1/2} and b^n then. A wall's is in the wall table.)
  // Density [kg/m^3], its rate [kg/m^3/s], pressure [Pa], mass per unit depth [kg/m]
  std::vector<double> rho, drho, p, m;
  // (The shear stress tau is not stored: analysis/shear_stress.hpp computes it at
  // output times.)
  // Normalisation tensor A_i of the SPH operators (sph/moment_tensor.hpp): a pair's
  // kernel gradient is weighted by e . (A_i + A_j)/2 . e; I / C0 on the square lattice,
  // I for a complete continuous support [dimensionless].
  std::vector<double> norm_xx, norm_xy, norm_yy;
  // Transport-velocity formulation (Adami, Hu & Adams 2013): background-pressure
  // acceleration b [m/s^2] measured in the force stage; the particle drifts with
  // v + dt/2 b during the next step.
  std::vector<double> bx, by;
  std::vector<Phase> phase;
  std::vector<std::int32_t> id;  // stable identity across re-sorting

  // Wall-only fields live in the wall table, one entry per wall particle, reached
  // through wall_slot (-1 for a fluid particle): fluid particles carry no wall fields,
  // and re-sorting moves only the slot (4 bytes instead of 32 per particle).
  //   nx, ny  unit normal of the wall surface pointing into the fluid
  //   depth   the particle's depth below that surface [m] (set from the geometry)
  //   face    leaflet copies: face code 1 + 4 k + face (see neighbors/leaflet_faces.hpp),
  //           the particle interacts only with fluid nearest to that face of leaflet k;
  //           0 for the other walls
  //   wx, wy  the wall's velocity in the continuity equation [m/s]: its velocity v as
  //           the wall term last saw it (a leaflet copy's from the step before its
  //           place_copies; 0 for a fixed wall)
  struct WallTable {
    std::vector<double> nx, ny, depth, face, wx, wy;
    std::size_t size() const { return nx.size(); }
    /// Visit every array of the table (one list for growth and checkpoints).
    template <class F>
    void for_each_array(F&& f) {
      for (auto* v : {&nx, &ny, &depth, &face, &wx, &wy}) f(*v);
    }
    template <class F>
    void for_each_array(F&& f) const {
      for (const auto* v : {&nx, &ny, &depth, &face, &wx, &wy}) f(*v);
    }
  };
  std::vector<std::int32_t> wall_slot;
  WallTable wall;

  std::size_t size() const { return x.size(); }
  /// The isotropic normalisation A_k = I / C (C = lattice moment C0, or 1 for none).
  void set_isotropic_norm(std::size_t k, double C) {
    norm_xx[k] = norm_yy[k] = 1.0 / C;
    norm_xy[k] = 0.0;
  }
  /// Visit every per-particle real array (one list for resize, permute and checkpoints).
  template <class F>
  void for_each_real_array(F&& f) {
    for (auto* v : {&x, &y, &vx, &vy, &ax, &ay, &ux, &uy, &rho, &drho, &p, &m, &norm_xx, &norm_xy, &norm_yy, &bx, &by})
      f(*v);
  }
  /// Leaflet face code of particle i (0 for fluid and for the walls that are not leaflet copies).
  double face(std::size_t i) const {
    const std::int32_t s = wall_slot[i];
    return s < 0 ? 0.0 : wall.face[static_cast<std::size_t>(s)];
  }
  /// Wall fields of wall particle i (its slot must exist: set_wall_fields).
  double wall_nx(std::size_t i) const { return wall.nx[slot(i)]; }
  double wall_ny(std::size_t i) const { return wall.ny[slot(i)]; }
  double wall_depth(std::size_t i) const { return wall.depth[slot(i)]; }
  /// Give particle i wall fields (a new table entry the first time, else overwritten).
  void set_wall_fields(std::size_t i, double nx, double ny, double depth, double face_code = 0.0);
  /// Set the leaflet face code of wall particle i (a new table entry if it has none).
  void set_face(std::size_t i, double face_code) {
    if (wall_slot[i] < 0) set_wall_fields(i, 0.0, 0.0, 0.0, face_code);
    else wall.face[slot(i)] = face_code;
  }
  void resize(std::size_t n);
  /// Reorder every array: new[i] = old[order[i]], through `buffer` (at least size()
  /// doubles; the caller's scratch, so that the sort needs no memory of its own).
  void permute(const std::uint32_t* order, double* buffer);
  /// The same with a buffer of its own.
  void permute(const std::vector<std::uint32_t>& order);
  std::size_t count(Phase ph) const;

 private:
  std::size_t slot(std::size_t i) const { return static_cast<std::size_t>(wall_slot[i]); }
};

}  // namespace dmhs
