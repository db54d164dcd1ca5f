#pragma once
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

}  // namespace dmhs
