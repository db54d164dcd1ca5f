#pragma once
// Schema-checked access to one TOML table: every read names its key, type and
// allowed range, and finish() rejects keys nobody asked for.
#include <toml++/toml.h>

#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace dmhs {

/// An interval of allowed values, open or closed at each end.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = true;
  bool hi_open = true;

  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range open_closed(double a, double b) { return {a, b, true, false}; }
  static Range any() { return {}; }
  bool contains(double v) const;
  std::string describe(std::string_view unit) const;
};

/// A whole TOML file (reference tables, study manifests); SceneError naming `what`
/// and the file when it is missing, with the line and column when it is malformed.
toml::table parse_toml_file(const std::filesystem::path& file, std::string_view what);

class TomlSection {
 public:
  /// `table` may be null (section absent): every read then returns its default.
  TomlSection(const toml::table* table, std::string name);

  bool present() const { return table_ != nullptr; }
  const std::string& name() const { return name_; }
  bool has(std::string_view key) const;

  double number(std::string_view key, Range r, std::string_view unit);  // required
  double number(std::string_view key, Range r, std::string_view unit, double fallback);
  std::optional<double> optional_number(std::string_view key, Range r, std::string_view unit);
  long long integer(std::string_view key, long long lo, long long hi, long long fallback);
  std::optional<long long> optional_integer(std::string_view key, long long lo, long long hi);
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key, std::string fallback);
  std::string choice(std::string_view key, const std::vector<std::string>& allowed, std::string fallback);
  std::vector<double> number_array(std::string_view key, Range r, std::string_view unit);

  /// Throws SceneError naming every key of this table that was never read.
  void finish() const;

 private:
  const toml::node* get(std::string_view key);
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;
  double as_number(std::string_view key, const toml::node& n) const;

  const toml::table* table_;
  std::string name_;
  std::set<std::string, std::less<>> used_;
};

}  // namespace dmhs
