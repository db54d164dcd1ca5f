#pragma once
// Dimensions of printed SI units, to check a table's unit column: "kg m^-3 s^-2"
// -> mass^1 length^-3 time^-2. Accepts the symbols kg, g, m, s, Pa, N, J, Hz, W
// and an integer exponent after '^' ("m^-3", "s^-1"); factors are separated by
// spaces or '.'. Derived units are expanded (Pa = kg m^-1 s^-2).
#include <string>

namespace dmhs::similarity {

struct Dimension {
  int mass = 0, length = 0, time = 0;
  bool operator==(const Dimension&) const = default;
};

/// Throws std::invalid_argument naming the token it cannot read.
Dimension parse_unit(const std::string& unit);

/// "kg m^3 s^-2" (canonical order; "1" for dimensionless).
std::string to_string(const Dimension& d);

}  // namespace dmhs::similarity
