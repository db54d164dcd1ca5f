#pragma once
// Uniform cell grid over the channel box, periodic in x. Cells are at least the
// search radius wide, so all neighbours of a particle lie in its 3x3 block.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace dmhs {

struct CellGrid {
  double length = 0;  // periodic length Lx [m]
  double y_min = 0;   // lower edge of the grid [m]
  int ncx = 0, ncy = 0;
  double inv_wx = 0, inv_wy = 0;

  CellGrid() = default;
  CellGrid(double lx, double ylo, double yhi, double min_cell) : length(lx), y_min(ylo) {
    ncx = std::max(1, static_cast<int>(std::floor(lx / min_cell)));
    ncy = std::max(1, static_cast<int>(std::floor((yhi - ylo) / min_cell)));
    inv_wx = ncx / lx;
    inv_wy = ncy / (yhi - ylo);
  }
  int cx(double x) const { return std::clamp(static_cast<int>(x * inv_wx), 0, ncx - 1); }
  int cy(double y) const { return std::clamp(static_cast<int>((y - y_min) * inv_wy), 0, ncy - 1); }
  std::uint32_t cell(double x, double y) const { return static_cast<std::uint32_t>(cy(y) * ncx + cx(x)); }
  std::uint32_t cells() const { return static_cast<std::uint32_t>(ncx * ncy); }
};

}  // namespace dmhs
