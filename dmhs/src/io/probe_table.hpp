#pragma once
// A time-series table (named columns, one row per sample) written as CSV.
#include <filesystem>
#include <string>
#include <vector>

namespace dmhs {

struct ProbeTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  void add(std::vector<double> row) { rows.push_back(std::move(row)); }
  std::size_t column(const std::string& name) const;  // throws if absent
  std::vector<double> series(const std::string& name) const;
  std::string to_csv() const;
  void write_csv(const std::filesystem::path& path) const;  // atomic
};

/// Reads a CSV written by ProbeTable::write_csv (a header row, then numbers);
/// errors name the file and the line.
ProbeTable read_probe_csv(const std::filesystem::path& path);

}  // namespace dmhs
