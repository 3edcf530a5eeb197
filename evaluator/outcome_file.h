#pragma once
// The evaluator's outcomes file (HDF5, docs/FORMATS.md): one row per execution, written block by
// block to PATH.tmp (resumable), renamed to PATH when complete.

#include <cstdint>
#include <string>
#include <vector>

#include "evaluator/replay.h"
#include "planner/io/h5.h"

namespace rcap {

inline constexpr const char* kOutcomesFormat = "rcap-outcomes";
/// Version 2 added the `condition` column and the `conditions` / `executions_per_condition`
/// attributes.
inline constexpr std::int64_t kOutcomesFormatVersion = 2;

struct OutcomeFileHeader {
  std::string scenario;
  std::string scenario_ini;
  std::string plans_file;
  std::string plans_hash;  ///< FNV-1a 64 of the plans file
  std::string method;
  std::int64_t particles = 0;
  std::uint64_t seed = 0;
  std::string vary;
  std::int64_t executions_per_plan = 0;  ///< all executions of one plan (over every condition)
  std::string conditions;                ///< CSV text of the named conditions (FormatConditions), or ""
  std::int64_t executions_per_condition = 0;  ///< per plan and condition, 0 without conditions
  double settle_time_s = 0.0;
  std::int64_t total = 0;  ///< executions in the finished file
  std::string command_line;
  std::string rcap_version;
  std::string mujoco_version;
};

class OutcomeWriter {
 public:
  /// Creates PATH.tmp; with `resume` reopens an existing PATH.tmp instead, after checking that it
  /// was made with the same inputs (else throws naming the attribute that differs).
  OutcomeWriter(const std::string& path, const OutcomeFileHeader& header, bool resume);
  std::int64_t completed() const { return completed_; }
  /// Appends a block of outcomes (the next ones in execution order) and flushes the file.
  void Append(const std::vector<ExecutionOutcome>& block);
  /// Closes and renames PATH.tmp to PATH; requires every execution to be written.
  void Finish();

 private:
  std::string path_;
  std::string tmp_;
  std::int64_t total_;
  std::int64_t completed_ = 0;
  std::unique_ptr<h5::Node> file_;
  std::unique_ptr<h5::Node> outcomes_;
};

struct OutcomeTable {
  OutcomeFileHeader header;
  std::vector<ExecutionOutcome> rows;
};

/// Reads a finished outcomes file; throws naming the file and what is wrong.
OutcomeTable ReadOutcomeFile(const std::string& path);

}  // namespace rcap
