#include "particles/particle_set.hpp"

#include <algorithm>

namespace dmhs {

namespace {
template <class T>
void apply_order(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
  scratch.resize(v.size());
  for (std::size_t i = 0; i < order.size(); ++i) scratch[i] = v[order[i]];
  v.swap(scratch);
}
}  // namespace

void ParticleSet::resize(std::size_t n) {
  for_each_real_array([n](std::vector<double>& v) { v.resize(n, 0.0); });
  phase.resize(n, Phase::fluid);
  id.resize(n, 0);
}

void ParticleSet::permute(const std::vector<std::uint32_t>& order) {
  std::vector<double> scratch;
  for_each_real_array([&](std::vector<double>& v) { apply_order(v, order, scratch); });
  std::vector<Phase> sp;
  apply_order(phase, order, sp);
  std::vector<std::int32_t> si;
  apply_order(id, order, si);
}

std::size_t ParticleSet::count(Phase ph) const {
  return static_cast<std::size_t>(std::count(phase.begin(), phase.end(), ph));
}

}  // namespace dmhs
