#pragma once
// The audit of the seed paper's Table 1 (reference_cases/table1.toml): every
// derived entry (Lambda, Re, N_f, N_R) recomputed from the primary entries it is
// defined by (similarity/dimensionless_groups.hpp), set beside the printed value,
// and, where the two differ, the simplest explanation the table itself supports:
//   - a power of ten (an exponent slip in the printed value);
//   - one primary entry replaced by a value printed elsewhere for the same
//     quantity (the other column, the text) or by a rounding of it to fewer
//     significant digits (Z = 0.012 for 0.0125), which reproduces the printed
//     value to 0.5 %;
//   - for N_R, whether it is the product of the printed Re and N_f;
// and "not evident" where none of those does. The printed units are checked
// against the dimensions the groups need (unit_dimension.hpp).
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace dmhs::similarity {

struct PrintedColumn {
  std::string source;    // "simulations" or "experiments"
  std::string membrane;  // "soft", "intermediate", "hard"
  std::map<std::string, double> entries;  // the source's shared rows and the membrane's rows
};

struct PrintedTable {
  std::map<std::string, std::string> units;  // row -> unit as printed
  std::vector<PrintedColumn> columns;        // sources x membranes, in file order
  std::map<std::string, std::map<std::string, double>> text;  // source -> row -> value stated in the text
};

/// Reads table1.toml; errors name the missing or malformed key.
PrintedTable read_table1(const std::filesystem::path& file);

struct AuditEntry {
  std::string source, membrane;  // membrane "all" for the rows printed once per source
  std::string quantity;          // "Lambda", "Re", "N_f", "N_R", "N_R/(Re N_f)"
  std::string formula;
  double printed = 0, recomputed = 0;
  double ratio = 0;     // printed / recomputed
  bool flagged = false; // |ratio - 1| > tolerance
  std::vector<std::string> causes;  // empty when the entry agrees within 1 %
};

struct UnitFinding {
  std::string quantity, printed, required;  // units as strings (required: canonical SI)
  bool consistent = false;
  std::string cause;
};

struct Table1Audit {
  double tolerance = 0.05;
  std::vector<AuditEntry> entries;
  std::vector<UnitFinding> units;
};

Table1Audit audit_table1(const PrintedTable& table, double tolerance = 0.05);

/// The audit as a table (printed, recomputed, ratio, flag, causes) and as JSON.
std::string describe(const Table1Audit& a);
nlohmann::json to_json(const Table1Audit& a);

}  // namespace dmhs::similarity
