#pragma once
// The provenance record that the plans and the outcomes file share (docs/FORMATS.md): the scenario
// (its name, its INI text and its model: the compiled model's fingerprint and every MJCF file's text),
// the command line and the versions of rcap and MuJoCo.

#include <string>

#include "planner/base/model_source.h"
#include "planner/io/h5.h"

namespace rcap {

struct Provenance {
  std::string scenario;      ///< the scenario's name
  std::string scenario_ini;  ///< the scenario INI file's text
  /// The scenario's model: fingerprint and MJCF texts (not recorded before plans format version 3 and
  /// outcomes format version 4: empty).
  ModelSource model;
  std::string command_line;
  std::string rcap_version;  ///< version and `git describe`
  std::string mujoco_version;
};

/// The root attribute holding ModelSource::fingerprint.
inline constexpr const char* kModelFingerprintAttr = "model_fingerprint_fnv1a64";

/// Writes the record into `root` (a file's root group): root attributes `scenario`, `scenario_ini`,
/// `command_line`, `rcap_version`, `mujoco_version`, `model_fingerprint_fnv1a64`, and the group
/// /mjcf (attribute `main`: the main MJCF as loaded; one subgroup per file, 000, 001, ..., with the
/// attribute `path` and the string dataset `text`). Requires a recorded model.
void WriteProvenance(const h5::Node& root, const Provenance& p);

/// Reads the record; `with_model`: the file's format version records the model (else it is left
/// empty). Throws naming the file and the attribute or dataset that is missing or malformed.
Provenance ReadProvenance(const h5::Node& root, bool with_model);

/// Whether `s` is a fingerprint as rcap writes it (16 lower-case hex digits).
bool IsModelFingerprint(const std::string& s);

/// The root attribute `execution` both files record (ExecutionName), checked; "open-loop" when it is
/// absent (files from before goal-held execution). Throws naming the file and attribute.
std::string ReadExecution(const h5::Node& root);

/// The root attribute `execution_ends_at_insertion` both files record: 1 when goal-held executions
/// ended at the confirmed insertion (goal.end_when_held), else 0. When it is absent (files written
/// before 2026-12-22): 0 for open-loop files, -1 (not recorded) for goal-held ones, since binaries
/// before 2026-12-21 held to the plan's end and those of 2026-12-21 ended at the insertion. Must be 0
/// or 1 when present, and 0 when the file's `execution` is open-loop. Throws naming the file and
/// attribute.
std::int64_t ReadEndsAtInsertion(const h5::Node& root);

/// What the writers check before they touch a file: `execution` a known mode, and
/// `execution_ends_at_insertion` -1 (not recorded, not written), 0 or 1, and other than 0 only with a
/// goal-held `execution` (an open-loop file reads back as 0), so no tool writes a file that
/// ReadEndsAtInsertion refuses or that reads back otherwise. Throws std::invalid_argument naming `path`
/// (the file the writer was about to write) and the field.
void CheckEndsAtInsertion(const std::string& path, const std::string& execution, std::int64_t ends_at_insertion);

}  // namespace rcap
