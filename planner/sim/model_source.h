#pragma once
// A scenario's model for provenance: the fingerprint of the compiled model and its MJCF files
// (planner/base/model_source.h). rcap-plan and rcap-evaluate record it; rcap-evaluate refuses plans
// made on another model (docs/EVALUATION.md).

#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "planner/base/model_source.h"
#include "planner/sim/scenario.h"

namespace rcap {

/// FNV-1a 64 of mj_saveModel's buffer of `m` (every size, option and array of the compiled model),
/// 16 hex digits: two models with the same fingerprint simulate alike.
std::string ModelFingerprint(const mjModel& m);

/// The MJCF file `mjcf_path` and every file it includes, recursively, in document order (each once).
/// As MuJoCo 2.2 does, every <include file="..."/>, in the main file or an included one, is resolved
/// against the main file's directory. Throws std::runtime_error naming the file that includes a file
/// that cannot be read.
std::vector<MjcfFile> ReadMjcfFiles(const std::string& mjcf_path);

/// Compiles `mjcf_path` and reads its files: the model as the MJCF defines it.
ModelSource LoadModelSource(const std::string& mjcf_path);

/// The model source of a scenario's MJCF (config().mjcf_path), compiled anew: the fingerprint is the
/// MJCF's alone (the INI's timestep and nominal parameters are in the INI text, recorded beside it).
ModelSource ScenarioModelSource(const Scenario& s);

}  // namespace rcap
