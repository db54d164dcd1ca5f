#include "scene/toml_section.hpp"

#include <fmt/format.h>

#include <cmath>

#include "scene/scene_error.hpp"

namespace dmhs {

toml::table parse_toml_file(const std::filesystem::path& file, std::string_view what) {
  if (!std::filesystem::exists(file)) throw SceneError(fmt::format("{}: file not found: {}", what, file.string()));
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw SceneError(fmt::format("{}: {}:{}:{}: malformed TOML: {}", what, file.string(), b.line, b.column,
                                 e.description()));
  }
}


bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string Range::describe(std::string_view unit) const {
  auto bound = [](double b) { return std::isinf(b) ? std::string(b < 0 ? "-inf" : "inf") : fmt::format("{:g}", b); };
  std::string s = fmt::format("{}{}, {}{}", lo_open ? "(" : "[", bound(lo), bound(hi), hi_open ? ")" : "]");
  if (!unit.empty()) s += fmt::format(" {}", unit);
  return s;
}

TomlSection::TomlSection(const toml::table* table, std::string name) : table_(table), name_(std::move(name)) {}

bool TomlSection::has(std::string_view key) const { return table_ && table_->get(key) != nullptr; }

const toml::node* TomlSection::get(std::string_view key) {
  used_.insert(std::string(key));
  return table_ ? table_->get(key) : nullptr;
}

void TomlSection::fail(std::string_view key, const std::string& what) const {
  throw SceneError(fmt::format("{}.{}: {}", name_, key, what));
}

static std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    default: return "a date/time";
  }
}

double TomlSection::as_number(std::string_view key, const toml::node& n) const {
  if (auto i = n.as_integer()) return static_cast<double>(i->get());
  if (auto f = n.as_floating_point()) return f->get();
  fail(key, fmt::format("expected a number, got {}", type_name(n)));
}

std::optional<double> TomlSection::optional_number(std::string_view key, Range r, std::string_view unit) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  const double v = as_number(key, *n);
  if (!r.contains(v)) fail(key, fmt::format("value {:g} is out of range; allowed {}", v, r.describe(unit)));
  return v;
}

double TomlSection::number(std::string_view key, Range r, std::string_view unit) {
  auto v = optional_number(key, r, unit);
  if (!v) fail(key, fmt::format("missing required key (a number in {})", r.describe(unit)));
  return *v;
}

double TomlSection::number(std::string_view key, Range r, std::string_view unit, double fallback) {
  return optional_number(key, r, unit).value_or(fallback);
}

std::optional<long long> TomlSection::optional_integer(std::string_view key, long long lo, long long hi) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  auto i = n->as_integer();
  if (!i) fail(key, fmt::format("expected an integer, got {}", type_name(*n)));
  const long long v = i->get();
  if (v < lo || v > hi) fail(key, fmt::format("value {} is out of range; allowed integers in [{}, {}]", v, lo, hi));
  return v;
}

long long TomlSection::integer(std::string_view key, long long lo, long long hi, long long fallback) {
  return optional_integer(key, lo, hi).value_or(fallback);
}

bool TomlSection::boolean(std::string_view key, bool fallback) {
  const toml::node* n = get(key);
  if (!n) return fallback;
  auto b = n->as_boolean();
  if (!b) fail(key, fmt::format("expected true or false, got {}", type_name(*n)));
  return b->get();
}

std::string TomlSection::string(std::string_view key, std::string fallback) {
  const toml::node* n = get(key);
  if (!n) return fallback;
  auto s = n->as_string();
  if (!s) fail(key, fmt::format("expected a string, got {}", type_name(*n)));
  return s->get();
}

std::string TomlSection::choice(std::string_view key, const std::vector<std::string>& allowed, std::string fallback) {
  const std::string v = string(key, std::move(fallback));
  for (const auto& a : allowed)
    if (a == v) return v;
  fail(key, fmt::format("\"{}\" is not allowed; choose one of: {}", v, fmt::join(allowed, ", ")));
}

std::vector<double> TomlSection::number_array(std::string_view key, Range r, std::string_view unit) {
  const toml::node* n = get(key);
  std::vector<double> out;
  if (!n) return out;
  auto a = n->as_array();
  if (!a) fail(key, fmt::format("expected an array of numbers, got {}", type_name(*n)));
  for (const auto& e : *a) {
    const double v = as_number(key, e);
    if (!r.contains(v)) fail(key, fmt::format("entry {:g} is out of range; allowed {}", v, r.describe(unit)));
    out.push_back(v);
  }
  return out;
}

void TomlSection::finish() const {
  if (!table_) return;
  for (const auto& [k, v] : *table_) {
    if (!used_.count(k.str())) {
      std::vector<std::string> known(used_.begin(), used_.end());
      throw SceneError(fmt::format("{}.{}: unknown key; keys allowed in [{}]: {}", name_, k.str(), name_,
                                   fmt::join(known, ", ")));
    }
  }
}

}  // namespace dmhs
