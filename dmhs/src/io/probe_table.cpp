#include "io/probe_table.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "io/atomic_file.hpp"

namespace dmhs {

std::size_t ProbeTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  throw std::runtime_error(fmt::format("probe table has no column '{}'", name));
}

std::vector<double> ProbeTable::series(const std::string& name) const {
  const std::size_t c = column(name);
  std::vector<double> s;
  s.reserve(rows.size());
  for (const auto& r : rows) s.push_back(r[c]);
  return s;
}

std::string ProbeTable::to_csv() const {
  std::string s = fmt::format("{}\n", fmt::join(columns, ","));
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (i) s.push_back(',');
      s.append(fmt::format("{:.10g}", r[i]));
    }
    s.push_back('\n');
  }
  return s;
}

void ProbeTable::write_csv(const std::filesystem::path& path) const { write_text_atomic(path, to_csv()); }

}  // namespace dmhs
