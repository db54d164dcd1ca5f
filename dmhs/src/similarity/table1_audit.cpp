#include "similarity/table1_audit.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <set>
#include <toml++/toml.h>

#include "scene/scene_error.hpp"
#include "scene/toml_section.hpp"
#include "similarity/dimensionless_groups.hpp"
#include "similarity/unit_dimension.hpp"

namespace dmhs::similarity {

namespace {

const char* const kSources[] = {"simulations", "experiments"};
const char* const kMembranes[] = {"soft", "intermediate", "hard"};
const char* const kSharedRows[] = {"Z", "L", "rho", "mu", "Lambda"};
const char* const kMembraneRows[] = {"U", "d", "f", "F", "Re", "N_f", "N_R"};

double number_at(const toml::table& t, const std::string& where, const std::string& key) {
  const toml::node* n = t.get(key);
  if (!n) throw SceneError(fmt::format("table1: [{}] has no '{}'", where, key));
  if (const auto v = n->value<double>()) return *v;
  throw SceneError(fmt::format("table1: [{}].{} must be a number", where, key));
}

const toml::table& table_at(const toml::table& t, const std::string& where, const std::string& key) {
  const toml::table* sub = t[key].as_table();
  if (!sub) throw SceneError(fmt::format("table1: missing table [{}{}]", where.empty() ? "" : where + ".", key));
  return *sub;
}

// The number of significant digits the value was printed with (0.0125 -> 3,
// 1056 -> 4, 1000 -> 1, 2.3e-7 -> 2).
int significant_digits(double v) {
  for (int s = 1; s < 16; ++s) {
    const double r = std::stod(fmt::format("{:.{}e}", v, s - 1));
    if (std::abs(r - v) <= 1e-12 * std::abs(v)) return s;
  }
  return 16;
}

// The value rounded down and up to s significant digits, for s below its own.
std::vector<double> roundings(double v) {
  std::vector<double> out;
  const int digits = significant_digits(v);
  const int e = static_cast<int>(std::floor(std::log10(std::abs(v))));
  for (int s = 1; s < digits; ++s) {
    const double unit = std::pow(10.0, e - s + 1);
    for (double q : {std::floor(v / unit) * unit, std::ceil(v / unit) * unit})
      if (std::abs(q - v) > 1e-12 * std::abs(v)) out.push_back(q);
  }
  return out;
}

struct Factor {
  std::string name;
  double value;
  int power;  // the formula is proportional to value^power
};

std::string g4(double v) { return fmt::format("{:.4g}", v); }

// Explanations of printed = recomputed * ratio (see the header).
std::vector<std::string> explain(double ratio, const std::vector<Factor>& factors,
                                 const std::map<std::string, std::set<double>>& elsewhere, double tolerance) {
  std::vector<std::string> causes;
  if (std::abs(ratio - 1.0) <= 0.01) return causes;
  const int k = static_cast<int>(std::lround(std::log10(ratio)));
  const double residual = ratio / std::pow(10.0, k);
  if (std::abs(k) == 1)
    causes.push_back(fmt::format("a factor 10^{}: the printed exponent is one too {}", k, k > 0 ? "high" : "low"));
  if (std::abs(k) > 1) {
    // Orders of magnitude: not a typo. Say what each entry would have to be.
    std::vector<std::string> needed;
    for (const Factor& f : factors)
      needed.push_back(fmt::format("{} = {}", f.name, g4(f.value * std::pow(ratio, 1.0 / f.power))));
    causes.push_back(fmt::format("a factor {} (10^{}): no exponent slip or rounding; the printed value needs one of {} "
                                 "(printed {})",
                                 g4(ratio), k, fmt::join(needed, ", "), [&] {
                                   std::vector<std::string> have;
                                   for (const Factor& f : factors) have.push_back(fmt::format("{} = {}", f.name, g4(f.value)));
                                   return fmt::format("{}", fmt::join(have, ", "));
                                 }()));
    return causes;
  }
  if (std::abs(residual - 1.0) <= 0.01) return causes;
  if (std::abs(k) <= 1) {
    // One primary entry p (entering as p^n) taken as q: printed/recomputed = (q/p)^n.
    std::vector<std::string> found;
    for (const Factor& f : factors) {
      const double needed = f.value * std::pow(residual, 1.0 / f.power);
      std::vector<std::pair<double, std::string>> candidates;
      if (auto it = elsewhere.find(f.name); it != elsewhere.end())
        for (double q : it->second) candidates.emplace_back(q, "printed elsewhere for " + f.name);
      for (double q : roundings(f.value)) candidates.emplace_back(q, "a rounding of " + g4(f.value));
      for (const auto& [q, why] : candidates)
        if (std::abs(q - f.value) > 1e-12 * f.value && std::abs(needed / q - 1.0) <= 0.005)
          found.push_back(fmt::format("consistent with {} = {} in place of {} ({}): {} = {} reproduces the printed "
                                      "value to {:.2f} %",
                                      f.name, g4(q), g4(f.value), why, f.name, g4(q),
                                      100.0 * std::abs(std::pow(q / f.value, f.power) / residual - 1.0)));
    }
    if (!found.empty()) {
      causes.insert(causes.end(), found.begin(), found.end());
      return causes;
    }
  }
  causes.push_back(fmt::format("{}a factor {} not evident: no single printed entry, rounding or power of ten explains it",
                               k != 0 ? "beyond it, " : "", g4(residual)));
  if (std::abs(residual - 1.0) <= tolerance) causes.back() += fmt::format(" (within the {:g} % tolerance)", 100 * tolerance);
  return causes;
}

AuditEntry entry(const PrintedColumn& c, const std::string& membrane, const std::string& quantity,
                 const std::string& formula, double recomputed, const std::vector<Factor>& factors,
                 const std::map<std::string, std::set<double>>& elsewhere, double tolerance) {
  AuditEntry e;
  e.source = c.source;
  e.membrane = membrane;
  e.quantity = quantity;
  e.formula = formula;
  e.printed = c.entries.at(quantity);
  e.recomputed = recomputed;
  e.ratio = e.printed / recomputed;
  e.flagged = std::abs(e.ratio - 1.0) > tolerance;
  e.causes = explain(e.ratio, factors, elsewhere, tolerance);
  return e;
}

// The dimension each row must have for Re, N_f, Lambda and N_R to be dimensionless.
const std::map<std::string, std::pair<std::string, std::string>>& required_units() {
  static const std::map<std::string, std::pair<std::string, std::string>> r = {
      {"Z", {"m", "a length"}},
      {"L", {"m", "a length"}},
      {"d", {"m", "a length"}},
      {"rho", {"kg m^-3", "a density"}},
      {"mu", {"Pa s", "a dynamic viscosity"}},
      {"U", {"m s^-1", "a velocity"}},
      {"f", {"s^-1", "a frequency"}},
      {"F", {"kg m^3 s^-2", "a flexural rigidity E I [N m^2], for N_f = rho f^2 d^5 / (F/L) to be dimensionless"}},
  };
  return r;
}

}  // namespace

PrintedTable read_table1(const std::filesystem::path& file) {
  const toml::table root = parse_toml_file(file, "table1");
  PrintedTable t;
  const toml::table& units = table_at(root, "", "units");
  for (const auto& [row, _] : required_units()) {
    const auto u = units[row].value<std::string>();
    if (!u) throw SceneError(fmt::format("table1: [units].{} is missing or not a string (the unit printed beside the row)", row));
    t.units[row] = *u;
  }
  for (const char* src : kSources) {
    const toml::table& s = table_at(root, "", src);
    std::map<std::string, double> shared;
    for (const char* row : kSharedRows) shared[row] = number_at(s, src, row);
    for (const char* mem : kMembranes) {
      const toml::table& m = table_at(s, src, mem);
      PrintedColumn c{src, mem, shared};
      for (const char* row : kMembraneRows) c.entries[row] = number_at(m, fmt::format("{}.{}", src, mem), row);
      t.columns.push_back(std::move(c));
    }
  }
  if (const toml::table* text = root["text"].as_table())
    for (const auto& [src, node] : *text)
      if (const toml::table* s = node.as_table())
        for (const auto& [row, v] : *s) {
          const auto x = v.value<double>();
          if (!x) throw SceneError(fmt::format("table1: [text.{}].{} must be a number", src.str(), row.str()));
          t.text[std::string(src.str())][std::string(row.str())] = *x;
        }
  return t;
}

Table1Audit audit_table1(const PrintedTable& table, double tolerance) {
  Table1Audit a;
  a.tolerance = tolerance;
  // Every value printed anywhere (table or text) for each primary quantity.
  std::map<std::string, std::set<double>> elsewhere;
  for (const PrintedColumn& c : table.columns)
    for (const auto& [row, v] : c.entries) elsewhere[row].insert(v);
  for (const auto& [src, rows] : table.text)
    for (const auto& [row, v] : rows) elsewhere[row].insert(v);

  std::set<std::string> lambda_done;
  for (const PrintedColumn& c : table.columns) {
    const auto& p = c.entries;
    const double rho = p.at("rho"), mu = p.at("mu"), U = p.at("U"), Z = p.at("Z"), L = p.at("L"), d = p.at("d"),
                 f = p.at("f"), F = p.at("F");
    const Groups g = groups_of({rho, mu, U, Z, f, L, d, F});
    if (lambda_done.insert(c.source).second)
      a.entries.push_back(entry(c, "all", "Lambda", "Z / L", *g.aspect, {{"Z", Z, 1}, {"L", L, -1}}, elsewhere,
                                tolerance));
    a.entries.push_back(entry(c, c.membrane, "Re", "rho U Z / mu", g.reynolds,
                              {{"rho", rho, 1}, {"U", U, 1}, {"Z", Z, 1}, {"mu", mu, -1}}, elsewhere, tolerance));
    a.entries.push_back(entry(c, c.membrane, "N_f", "rho f^2 d^5 / (F / L)", *g.frequency_number,
                              {{"rho", rho, 1}, {"f", f, 2}, {"d", d, 5}, {"L", L, 1}, {"F", F, -1}}, elsewhere,
                              tolerance));
    a.entries.push_back(entry(c, c.membrane, "N_R", "rho^2 f^2 d^5 U Z L / (mu F)", *g.similarity,
                              {{"rho", rho, 2}, {"f", f, 2}, {"d", d, 5}, {"U", U, 1}, {"Z", Z, 1}, {"L", L, 1},
                               {"mu", mu, -1}, {"F", F, -1}},
                              elsewhere, tolerance));
    // Is the printed N_R the product of the printed Re and N_f? (Only a power of ten can tell.)
    AuditEntry prod = entry(c, c.membrane, "N_R", "Re N_f (both as printed)", p.at("Re") * p.at("N_f"), {}, {}, tolerance);
    prod.quantity = "N_R/(Re N_f)";
    a.entries.push_back(std::move(prod));
  }
  // A factor shared by all membranes of one source points at an entry they share.
  for (const char* src : kSources)
    for (const char* q : {"N_f", "N_R"}) {
      std::vector<AuditEntry*> group;
      for (AuditEntry& e : a.entries)
        if (e.source == src && e.quantity == q) group.push_back(&e);
      std::vector<double> residual;
      for (const AuditEntry* e : group) {
        const int k = static_cast<int>(std::lround(std::log10(e->ratio)));
        residual.push_back(std::abs(k) <= 1 ? e->ratio / std::pow(10.0, k) : 0.0);
      }
      if (group.size() < 2 || residual.empty()) continue;
      const auto [lo, hi] = std::minmax_element(residual.begin(), residual.end());
      if (*lo > 0 && *hi / *lo < 1.01 && std::abs(*lo - 1.0) > 0.01)
        for (AuditEntry* e : group)
          e->causes.push_back(fmt::format("the same factor ({}-{}) in all {} membranes of the {} column: it comes "
                                          "from what they share (Z, L, rho, mu, or a constant), not from their own "
                                          "U, d, f, F",
                                          g4(*lo), g4(*hi), group.size(), src));
    }
  for (const auto& [row, req] : required_units()) {
    UnitFinding u;
    u.quantity = row;
    u.printed = table.units.at(row);
    const Dimension have = parse_unit(u.printed), need = parse_unit(req.first);
    u.required = to_string(need);
    u.consistent = have == need;
    if (!u.consistent) {
      const int dm = have.mass - need.mass, dl = have.length - need.length, dt = have.time - need.time;
      const bool sign_slip = (dm == 0 || have.mass == -need.mass) && (dl == 0 || have.length == -need.length) &&
                             (dt == 0 || have.time == -need.time);
      u.cause = fmt::format("printed [{}] is not {} [{}]{}", to_string(have), req.second, u.required,
                            sign_slip ? ": an exponent with the wrong sign" : ": wrong exponents");
      if (!sign_slip) u.cause += fmt::format(" (a factor {} too many)", to_string({dm, dl, dt}));
    }
    a.units.push_back(std::move(u));
  }
  return a;
}

std::string describe(const Table1Audit& a) {
  std::string o = fmt::format("Table 1 of the seed paper, every derived entry recomputed from its primary entries "
                              "(flag: printed/recomputed off by more than {:g} %)\n\n",
                              100 * a.tolerance);
  o += fmt::format("  {:<12} {:<13} {:<13} {:>11} {:>11} {:>9}  {}\n", "column", "membrane", "entry", "printed",
                   "recomputed", "ratio", "flag");
  int flagged = 0;
  for (const AuditEntry& e : a.entries) {
    flagged += e.flagged;
    o += fmt::format("  {:<12} {:<13} {:<13} {:>11.4g} {:>11.4g} {:>9.4g}  {}\n", e.source, e.membrane, e.quantity,
                     e.printed, e.recomputed, e.ratio, e.flagged ? "OFF" : "ok");
    o += fmt::format("  {:<40} from {}\n", "", e.formula);
    for (const std::string& c : e.causes) o += fmt::format("  {:<40} - {}\n", "", c);
  }
  o += "\n  Printed units\n";
  for (const UnitFinding& u : a.units) {
    flagged += !u.consistent;
    o += fmt::format("  {:<4} printed {:<14} {}\n", u.quantity, u.printed, u.consistent ? "ok" : "OFF: " + u.cause);
  }
  o += fmt::format("\n  {} of {} entries and units flagged\n", flagged, a.entries.size() + a.units.size());
  return o;
}

nlohmann::json to_json(const Table1Audit& a) {
  using nlohmann::json;
  json j;
  j["tolerance"] = a.tolerance;
  j["entries"] = json::array();
  for (const AuditEntry& e : a.entries)
    j["entries"].push_back({{"source", e.source},
                            {"membrane", e.membrane},
                            {"quantity", e.quantity},
                            {"formula", e.formula},
                            {"printed", e.printed},
                            {"recomputed", e.recomputed},
                            {"ratio", e.ratio},
                            {"flagged", e.flagged},
                            {"causes", e.causes}});
  j["units"] = json::array();
  for (const UnitFinding& u : a.units)
    j["units"].push_back({{"quantity", u.quantity},
                          {"printed", u.printed},
                          {"required", u.required},
                          {"consistent", u.consistent},
                          {"cause", u.cause}});
  return j;
}

}  // namespace dmhs::similarity
