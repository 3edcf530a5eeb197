#pragma once
// Success rates per named condition and method, with Fisher's exact tests: a table in the style of
// the paper's Table I (B-EST vs MB-EST on four surface materials, per material and pooled). The
// table is built from trials (method, condition, success), which come either from simulated
// outcomes files evaluated under named conditions or from a real-robot trial log (CSV).

#include <limits>
#include <string>
#include <vector>

#include "stats/fisher.h"

namespace rcap {

/// One execution: which method's plan, under which condition, and whether it succeeded.
struct Trial {
  std::string method;
  std::string condition;
  bool success = false;
};

struct ConditionTable {
  std::vector<std::string> methods;     ///< column order: `method_order`, then first appearance
  std::vector<std::string> conditions;  ///< row order: `condition_order`, then first appearance
  /// Friction of each condition where known (simulated conditions), NaN otherwise.
  std::vector<double> friction;
  /// counts[m][c]: method m under condition c (trials 0 where a method has none there).
  std::vector<std::vector<SuccessCount>> counts;

  SuccessCount Pooled(std::size_t method) const;  ///< over every condition
  int MethodIndex(const std::string& method) const;  ///< -1 if absent
};

/// Tabulates trials. Conditions listed in `condition_order` come first, in that order (they need
/// not all occur), and likewise methods in `method_order` (a method without trials, e.g. one that
/// solved no plan, gets a column of "-"); others follow in order of first appearance. Throws
/// std::invalid_argument for an empty trial list or an empty method or condition name.
ConditionTable TabulateTrials(const std::vector<Trial>& trials, const std::vector<std::string>& condition_order = {},
                              const std::vector<std::string>& method_order = {});

/// Reads a trial log CSV with columns `method`, `condition`, `success` (others are ignored):
/// success is 1/0, true/false, yes/no or success/failure (any case). Throws std::runtime_error
/// naming the file, line and column of a bad field.
std::vector<Trial> ReadTrialLog(const std::string& path);

/// The Markdown table: one row per condition and a pooled "all" row; per method "k/n (rate %)";
/// for every method other than `reference`, the one-sided Fisher p of "method worse than
/// reference" (the sidedness the paper's Table I uses) and the two-sided p. Rows where a method has
/// no trials show "-". Throws std::invalid_argument if `reference` is not a method of the table.
std::string FormatConditionTableMarkdown(const ConditionTable& table, const std::string& reference);
/// The same numbers as CSV (one row per condition and method, plus "all"), for figures.
std::string FormatConditionTableCsv(const ConditionTable& table, const std::string& reference);

}  // namespace rcap
