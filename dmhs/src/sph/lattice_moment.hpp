#pragma once
// Second moment of the kernel gradient over a full square lattice of spacing dx:
//   C0 = -(1/2) sum_{j != i} dx^2 r_ij^2 F(r_ij),
// the value of C_i in the interior of the initial lattice and in the walls. The
// continuous integral is exactly 1; on the lattice it differs by a few per cent
// (0.974 for Wendland C2 at r_c = 2.6 dx), which is the relative error of the
// plain Morris Laplacian and of the pressure gradient on that lattice.
#include <cmath>

namespace dmhs {

template <class Kernel>
double lattice_moment(const Kernel& k, double dx) {
  const int n = static_cast<int>(std::ceil(k.rc / dx)) + 1;
  double s = 0;
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      if (i == 0 && j == 0) continue;
      const double r = dx * std::hypot(i, j);
      if (r < k.rc) s += dx * dx * r * r * k.F(r);
    }
  return -0.5 * s;
}

}  // namespace dmhs
