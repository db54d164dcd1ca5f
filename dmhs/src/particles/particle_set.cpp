#include "particles/particle_set.hpp"

#include <algorithm>
#include <new>

namespace dmhs {

namespace {
/// v[i] = v[order[i]] through buffer (at least v.size() elements of T's size).
template <class T>
void apply_order(std::vector<T>& v, const std::uint32_t* order, T* buffer) {
  const std::size_t n = v.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) buffer[i] = v[order[i]];
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) v[i] = buffer[i];
}
}  // namespace

void ParticleSet::resize(std::size_t n) {
  for_each_real_array([n](std::vector<double>& v) { v.resize(n, 0.0); });
  phase.resize(n, Phase::fluid);
  id.resize(n, 0);
  wall_slot.resize(n, -1);
}

void ParticleSet::set_wall_fields(std::size_t i, double nx, double ny, double depth, double face_code) {
  if (wall_slot[i] < 0) {
    wall_slot[i] = static_cast<std::int32_t>(wall.size());
    wall.for_each_array([](std::vector<double>& v) { v.push_back(0.0); });
  }
  const std::size_t s = slot(i);
  wall.nx[s] = nx;
  wall.ny[s] = ny;
  wall.depth[s] = depth;
  wall.face[s] = face_code;
}

void ParticleSet::permute(const std::uint32_t* order, double* buffer) {
  for_each_real_array([&](std::vector<double>& v) { apply_order(v, order, buffer); });
  // The narrower arrays through the same buffer (8 bytes per particle hold any of them).
  static_assert(sizeof(Phase) <= sizeof(double) && sizeof(std::int32_t) <= sizeof(double));
  apply_order(phase, order, reinterpret_cast<Phase*>(buffer));
  apply_order(id, order, reinterpret_cast<std::int32_t*>(buffer));
  apply_order(wall_slot, order, reinterpret_cast<std::int32_t*>(buffer));  // the wall table itself stays where it is
}

void ParticleSet::permute(const std::vector<std::uint32_t>& order) {
  void* raw = ::operator new(size() * sizeof(double));  // untyped: holds each array's type in turn
  permute(order.data(), static_cast<double*>(raw));
  ::operator delete(raw);
}

std::size_t ParticleSet::count(Phase ph) const {
  return static_cast<std::size_t>(std::count(phase.begin(), phase.end(), ph));
}

}  // namespace dmhs
