#pragma once
// Regression gate for CI-scheduled robustness benchmarks: did a (scenario, method) get worse?

#include <cstdint>
#include <string>
#include <vector>

#include "stats/fisher.h"

namespace rcap {

/// Pooled success counts of one (scenario, method) key, e.g. "peg/mbest_N10".
struct GateCount {
  std::string key;
  SuccessCount count;
};

struct GateRow {
  std::string key;
  SuccessCount baseline, current;
  bool missing = false;          ///< in the baseline but not in the current run, or there with 0 executions
  double p_worse = 1.0;          ///< Fisher one-sided: current worse than baseline
  double log10_p_worse = 0.0;
  bool regressed = false;        ///< missing, or p_worse < alpha
};

struct GateResult {
  std::vector<GateRow> rows;  ///< one per baseline key, in baseline order
  bool regressed() const;
};

/// Compares each baseline key with the current run's (counts of equal keys are summed first).
/// A key of the current run absent from the baseline is new and not judged; a baseline key the current
/// run lacks, or holds with zero executions, is missing and fails. Throws std::invalid_argument for
/// alpha outside (0, 1) and for a baseline without a single execution (nothing would be checked).
GateResult RegressionGate(const std::vector<GateCount>& baseline, const std::vector<GateCount>& current,
                          double alpha);

/// Counts pooled by key (first-appearance order) as CSV `key,successes,trials`: a baseline that
/// can be committed and reviewed instead of outcomes files.
std::string FormatGateCounts(const std::vector<GateCount>& counts);
/// Reads FormatGateCounts' CSV; throws std::runtime_error naming the file, line and column.
std::vector<GateCount> ReadGateCounts(const std::string& path);

/// The gate's table and verdict as text; regressions are named on lines starting "REGRESSION".
std::string FormatGate(const GateResult& result, double alpha);

}  // namespace rcap
