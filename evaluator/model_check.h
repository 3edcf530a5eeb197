#pragma once
// Whether stored plans were made on the model they are about to be replayed on (docs/EVALUATION.md).

#include <string>

#include "planner/base/model_source.h"
#include "planner/io/plan_file.h"

namespace rcap {

struct ModelCheck {
  enum class Result {
    kSame,        ///< the plans file's model fingerprint equals the scenario's
    kUnrecorded,  ///< the plans file records no model (format version before 3)
    kDifferent,   ///< the fingerprints differ
  };
  Result result = Result::kSame;
  /// For kUnrecorded and kDifferent: what differs, naming the plans file and both fingerprints (and,
  /// for kDifferent, the MJCF files whose text changed).
  std::string message;
};

/// Compares the model recorded in the plans file `plans_path` (`plans`) with `current`, the model of
/// the scenario the plans are replayed on.
ModelCheck CheckPlansModel(const std::string& plans_path, const PlanFileHeader& plans, const ModelSource& current);

}  // namespace rcap
