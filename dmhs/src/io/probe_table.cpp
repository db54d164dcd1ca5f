#include "io/probe_table.hpp"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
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

ProbeTable read_probe_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}", path.string()));
  ProbeTable t;
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::size_t a = 0;
    while (true) {
      const std::size_t b = l.find(',', a);
      out.push_back(l.substr(a, b == std::string::npos ? std::string::npos : b - a));
      if (b == std::string::npos) break;
      a = b + 1;
    }
    return out;
  };
  if (!std::getline(in, line) || line.empty()) throw std::runtime_error(fmt::format("{}: no header row", path.string()));
  t.columns = split(line);
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != t.columns.size())
      throw std::runtime_error(fmt::format("{} line {}: {} values for {} columns", path.string(), number, cells.size(),
                                           t.columns.size()));
    std::vector<double> row(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const char* end = cells[i].data() + cells[i].size();
      const auto [p, ec] = std::from_chars(cells[i].data(), end, row[i]);
      if (ec != std::errc() || p != end)
        throw std::runtime_error(fmt::format("{} line {}: '{}' in column {} is not a number", path.string(), number,
                                             cells[i], t.columns[i]));
    }
    t.add(std::move(row));
  }
  return t;
}

}  // namespace dmhs
