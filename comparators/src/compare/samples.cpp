#include "compare/samples.hpp"

#include <cmath>
#include <stdexcept>

namespace dmhs::compare {

const Field& Samples::field(const std::string& name) const {
  const auto it = fields.find(name);
  if (it != fields.end()) return it->second;
  std::string have;
  for (const auto& [k, v] : fields) have += (have.empty() ? "" : ", ") + k;
  throw std::runtime_error("field '" + name + "' not found (present: " + have + ")");
}

std::vector<double> magnitude(const Field& f) {
  const std::size_t n = f.values.size() / static_cast<std::size_t>(f.components);
  std::vector<double> m(n);
  for (std::size_t i = 0; i < n; ++i) {
    double s = 0;
    for (int c = 0; c < f.components; ++c) s += f.at(i, c) * f.at(i, c);
    m[i] = std::sqrt(s);
  }
  return m;
}

std::vector<double> component(const Field& f, int c) {
  const std::size_t n = f.values.size() / static_cast<std::size_t>(f.components);
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = f.at(i, c);
  return v;
}

}  // namespace dmhs::compare
