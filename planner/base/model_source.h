#pragma once
// What a scenario's model was compiled from, for provenance (docs/FORMATS.md): a fingerprint of the
// compiled model and the text of every MJCF file. The sim layer fills it (planner/sim/model_source.h);
// the plans and outcomes files store it (planner/io/provenance.h).

#include <string>
#include <vector>

namespace rcap {

/// One MJCF file of a model and its text.
struct MjcfFile {
  /// Relative to the main file's directory, against which MuJoCo resolves every <include file>; the
  /// main file is its file name.
  std::string path;
  std::string text;
};

struct ModelSource {
  /// FNV-1a 64 of mj_saveModel's buffer of the MJCF as MuJoCo compiles it (before the scenario INI's
  /// timestep and nominal parameters), 16 hex digits; empty when not recorded (older files).
  std::string fingerprint;
  std::string mjcf_path;        ///< the main MJCF file as loaded
  std::vector<MjcfFile> files;  ///< the main file first, then every include in document order
  bool recorded() const { return !fingerprint.empty(); }
};

}  // namespace rcap
