#pragma once
// The evaluator's outcomes file (HDF5, docs/FORMATS.md): one row per execution, written block by
// block to PATH.tmp (resumable), renamed to PATH when complete.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "planner/base/atomic_file.h"
#include "planner/base/model_params.h"
#include "planner/base/shard.h"
#include "planner/base/verdict.h"
#include "planner/io/h5.h"
#include "planner/io/provenance.h"

namespace rcap {

inline constexpr const char* kOutcomesFormat = "rcap-outcomes";
/// Version 2 added the `condition` column and the `conditions` / `executions_per_condition`
/// attributes; version 3 the evaluation intervals of the scenario's parameters (`parameters`,
/// `nominal_P`, `eval_min_P`, `eval_max_P`) and the `peak_contact_force_N` column; version 4 the
/// scenario's model (Provenance::model) and the plans file's model fingerprint. Version 2 and 3 files
/// are still read (without intervals before 3, contact forces NaN; without the model before 4).
inline constexpr std::int64_t kOutcomesFormatVersion = 4;
inline constexpr std::int64_t kOutcomesOldestReadableVersion = 2;

/// The evaluation interval of one uncertain model parameter, as the study used it.
struct EvalInterval {
  std::string parameter;  ///< "friction", "stiffness" or "damping"
  double nominal = 0.0;
  double min = 0.0;
  double max = 0.0;
};

/// One execution: which plan, which draw, the parameters and the verdict (one outcomes row).
struct ExecutionOutcome {
  std::int64_t plan = 0;
  std::int64_t draw = 0;
  ModelParams params;
  bool success = false;
  Failure failure = Failure::kNotInserted;
  double goal_distance_m = 0.0;
  double peak_torque_ratio = 0.0;
  double max_penetration_m = 0.0;
  double first_goal_time_s = 0.0;  ///< NaN if never
  double peak_contact_force_N = 0.0;  ///< largest contact normal force (NaN in files before version 3)
  std::int64_t condition = -1;     ///< index into the run's conditions, -1 without conditions
  std::int64_t steps = 0;          ///< simulated steps (for rates; not stored in the outcomes file)
};

struct OutcomeFileHeader {
  /// The scenario replayed on (its INI and model), the command line and versions.
  Provenance provenance;
  std::string plans_file;
  std::string plans_hash;  ///< FNV-1a 64 of the plans file
  /// The model fingerprint the plans file recorded (equal to provenance.model's unless rcap-evaluate
  /// ran with --allow-model-mismatch; empty when the plans file recorded none, or before version 4).
  std::string plans_model_fingerprint;
  std::string method;
  std::int64_t particles = 0;
  std::uint64_t seed = 0;
  std::string vary;
  std::int64_t executions_per_plan = 0;  ///< all executions of one plan (over every condition)
  std::string conditions;                ///< CSV text of the named conditions (FormatConditions), or ""
  std::int64_t executions_per_condition = 0;  ///< per plan and condition, 0 without conditions
  double settle_time_s = 0.0;
  /// How the plans were executed: "open-loop" (to the end) or "goal-held" (each execution holds once
  /// its part is in the goal; scenario key goal.hold). Files without the attribute: "open-loop".
  std::string execution = "open-loop";
  /// 1: goal-held executions ended at the confirmed insertion (goal.end_when_held); 0: open loop, or
  /// held to the plan's end; -1: not recorded (a goal-held file written before 2026-12-22), and then
  /// not written either.
  std::int64_t ends_at_insertion = 0;
  std::int64_t total = 0;  ///< executions (rows) in the finished file
  /// Which share of the run this file holds (docs/SCALE.md): shard I/N replays the executions
  /// [first_execution, first_execution + total) of executions_total = ShardRange(executions_total,
  /// shard); 1/1, 0 and total for an unsharded (or merged) file and for files without these attributes.
  Shard shard;
  std::int64_t first_execution = 0;
  std::int64_t executions_total = 0;  ///< written as `total` when 0 (a whole run)
  /// Every uncertain model parameter of the scenario with its evaluation interval (empty in files
  /// of format version 2).
  std::vector<EvalInterval> intervals;
  std::int64_t format_version = kOutcomesFormatVersion;  ///< of the file read

  /// The interval of `parameter`; throws naming `file` when the file does not record it.
  const EvalInterval& Interval(const std::string& parameter, const std::string& file) const;
};

class OutcomeWriter {
 public:
  /// Creates PATH.tmp; with `resume` reopens an existing PATH.tmp instead, after checking that it
  /// was made with the same inputs (else throws naming the attribute that differs). A PATH.tmp that
  /// HDF5 cannot open (a kill while it was created or flushed) is removed and started over.
  OutcomeWriter(const std::string& path, const OutcomeFileHeader& header, bool resume);
  std::int64_t completed() const { return completed_; }
  /// With `resume`: why an existing PATH.tmp could not be opened and was started over (empty if not).
  const std::string& damaged_tmp() const { return damaged_; }
  /// Appends a block of outcomes (the next ones in execution order) and flushes the file. A failed
  /// write (a full disk) removes PATH.tmp, which HDF5 could not reopen, and throws saying so.
  void Append(const std::vector<ExecutionOutcome>& block);
  /// Closes and renames PATH.tmp to PATH; requires every execution to be written.
  void Finish();

 private:
  void AppendUnchecked(const std::vector<ExecutionOutcome>& block);
  [[noreturn]] void Abandon(const std::runtime_error& e);

  AtomicOutput output_;
  std::int64_t total_;
  std::int64_t completed_ = 0;
  std::string damaged_;
  std::unique_ptr<h5::Node> file_;
  std::unique_ptr<h5::Node> outcomes_;
};

struct OutcomeTable {
  OutcomeFileHeader header;
  std::vector<ExecutionOutcome> rows;
};

/// The datasets of /outcomes, in the order the file writes them.
std::vector<std::string> OutcomeColumns();

/// Reads a finished outcomes file; throws naming the file and what is wrong.
OutcomeTable ReadOutcomeFile(const std::string& path);

/// Reads only the header of an outcomes file (its root attributes); throws like ReadOutcomeFile.
OutcomeFileHeader ReadOutcomeHeader(const std::string& path);

}  // namespace rcap
