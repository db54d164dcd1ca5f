#pragma once
// Field samples on scattered points: particles (weight = volume per unit depth,
// m / rho [m^2]) or mesh cells (weight = cell area [m^2]), with named fields of one
// or more components. The common currency of the comparator: readers produce it,
// interpolation maps one onto another's points, metrics compare two on the same points.
#include <map>
#include <string>
#include <vector>

namespace dmhs::compare {

/// `components` values per point, stored point-major.
struct Field {
  int components = 1;
  std::vector<double> values;
  double at(std::size_t i, int c = 0) const { return values[i * static_cast<std::size_t>(components) + c]; }
};

struct Samples {
  std::vector<double> x, y;    // positions [m]
  std::vector<double> weight;  // volume or area per unit depth [m^2]
  std::map<std::string, Field> fields;
  double time = 0;  // [s]
  std::size_t size() const { return x.size(); }
  /// The named field; throws naming the field and the ones present if it is missing.
  const Field& field(const std::string& name) const;
};

/// |v| of a vector field, one value per point.
std::vector<double> magnitude(const Field& f);

/// Component c of a field, one value per point.
std::vector<double> component(const Field& f, int c);

}  // namespace dmhs::compare
