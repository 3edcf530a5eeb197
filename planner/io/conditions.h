#pragma once
// Named execution conditions (docs/EVALUATION.md): a CSV of `condition,friction[,note]` rows, each
// fixing the friction of a set of executions, e.g. a surface material (the paper's Table I). The
// evaluator reads them from a file; outcomes files store their text.

#include <limits>
#include <string>
#include <vector>

namespace rcap {

struct Condition {
  std::string name;
  double friction = 0.0;
  std::string note;  ///< free text (e.g. where the value comes from)
};

/// The interval a condition's friction must lie in, and how messages name it.
struct FrictionBounds {
  double min = 0.0;
  double max = std::numeric_limits<double>::infinity();
  std::string what = "the friction interval";
};

/// Parses a conditions CSV: names non-empty, unique and without commas, friction finite, > 0 and
/// within `bounds`. Throws std::runtime_error naming the file (`path`), line and column.
std::vector<Condition> ParseConditions(const std::string& text, const std::string& path,
                                       const FrictionBounds& bounds = {});
std::vector<Condition> ReadConditionsFile(const std::string& path, const FrictionBounds& bounds = {});
/// The CSV text of conditions (what ParseConditions reads); stored in outcomes files.
std::string FormatConditions(const std::vector<Condition>& conditions);

}  // namespace rcap
