#include "similarity/unit_dimension.hpp"

#include <charconv>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace dmhs::similarity {

namespace {

Dimension base_of(const std::string& symbol) {
  if (symbol == "kg" || symbol == "g") return {1, 0, 0};
  if (symbol == "m") return {0, 1, 0};
  if (symbol == "s") return {0, 0, 1};
  if (symbol == "Hz") return {0, 0, -1};
  if (symbol == "N") return {1, 1, -2};
  if (symbol == "Pa") return {1, -1, -2};
  if (symbol == "J") return {1, 2, -2};
  if (symbol == "W") return {1, 2, -3};
  throw std::invalid_argument("unknown unit symbol '" + symbol + "' (known: kg g m s Hz N Pa J W)");
}

}  // namespace

Dimension parse_unit(const std::string& unit) {
  std::string spaced = unit;
  for (char& c : spaced)
    if (c == '.' || c == '*') c = ' ';
  std::istringstream in(spaced);
  Dimension total;
  std::string token;
  while (in >> token) {
    const auto caret = token.find('^');
    const std::string symbol = token.substr(0, caret);
    int power = 1;
    if (caret != std::string::npos) {
      const std::string e = token.substr(caret + 1);
      const char* first = e.data() + (!e.empty() && e[0] == '+' ? 1 : 0);
      const auto [end, ec] = std::from_chars(first, e.data() + e.size(), power);
      if (ec != std::errc() || end != e.data() + e.size() || e.empty())
        throw std::invalid_argument("unit '" + unit + "': cannot read the exponent in '" + token + "'");
    }
    const Dimension b = base_of(symbol);
    total.mass += power * b.mass;
    total.length += power * b.length;
    total.time += power * b.time;
  }
  return total;
}

std::string to_string(const Dimension& d) {
  std::vector<std::string> parts;
  auto add = [&](const char* s, int p) {
    if (p == 0) return;
    parts.push_back(p == 1 ? std::string(s) : std::string(s) + "^" + std::to_string(p));
  };
  add("kg", d.mass);
  add("m", d.length);
  add("s", d.time);
  if (parts.empty()) return "1";
  std::string out = parts[0];
  for (std::size_t i = 1; i < parts.size(); ++i) out += " " + parts[i];
  return out;
}

}  // namespace dmhs::similarity
