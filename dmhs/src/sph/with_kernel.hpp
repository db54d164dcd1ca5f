#pragma once
#include <type_traits>

#include "scene/scene.hpp"
#include "sph/kernels.hpp"

namespace dmhs {

/// Call f with the concrete kernel object selected by the scene; used once at set-up
/// so that hot loops are instantiated per kernel type.
template <class F>
decltype(auto) with_kernel(KernelKind kind, double support, F&& f) {
  if (kind == KernelKind::lucy) return f(LucyKernel(support));
  return f(WendlandC2(support));
}

/// Call f with std::true_type or std::false_type: a scene switch turned into a
/// template parameter at set-up, so that a pair loop carries no per-pair branch (and
/// no arithmetic) for a part the scene does not use.
template <class F>
decltype(auto) with_flag(bool on, F&& f) {
  if (on) return f(std::true_type{});
  return f(std::false_type{});
}

}  // namespace dmhs
