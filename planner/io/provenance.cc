#include "planner/io/provenance.h"

#include <cstdio>
#include <stdexcept>

#include "planner/base/execution.h"

namespace rcap {
namespace {

std::string FileGroupName(std::size_t i) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%03zu", i);
  return buf;
}

}  // namespace

bool IsModelFingerprint(const std::string& s) {
  if (s.size() != 16) return false;
  for (char c : s) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

void WriteProvenance(const h5::Node& root, const Provenance& p) {
  if (!IsModelFingerprint(p.model.fingerprint) || p.model.files.empty()) {
    throw std::logic_error(root.file() + ": WriteProvenance without a recorded model (ScenarioModelSource)");
  }
  root.SetAttr("scenario", p.scenario);
  root.SetAttr("scenario_ini", p.scenario_ini);
  root.SetAttr("command_line", p.command_line);
  root.SetAttr("rcap_version", p.rcap_version);
  root.SetAttr("mujoco_version", p.mujoco_version);
  root.SetAttr(kModelFingerprintAttr, p.model.fingerprint);
  const h5::Node mjcf = root.CreateGroup("mjcf");
  mjcf.SetAttr("main", p.model.mjcf_path);
  mjcf.SetAttr("files", static_cast<std::int64_t>(p.model.files.size()));
  for (std::size_t i = 0; i < p.model.files.size(); ++i) {
    const h5::Node g = mjcf.CreateGroup(FileGroupName(i));
    g.SetAttr("path", p.model.files[i].path);
    g.WriteString("text", p.model.files[i].text);
  }
}

Provenance ReadProvenance(const h5::Node& root, bool with_model) {
  Provenance p;
  p.scenario = root.StringAttr("scenario");
  p.scenario_ini = root.StringAttr("scenario_ini");
  p.command_line = root.StringAttr("command_line");
  p.rcap_version = root.StringAttr("rcap_version");
  p.mujoco_version = root.StringAttr("mujoco_version");
  if (!with_model) return p;
  p.model.fingerprint = root.StringAttr(kModelFingerprintAttr);
  if (!IsModelFingerprint(p.model.fingerprint)) {
    root.Fail(std::string("attribute '") + kModelFingerprintAttr + "' must be 16 hex digits, got '" +
              p.model.fingerprint + "'");
  }
  const h5::Node mjcf = root.OpenGroup("mjcf");
  p.model.mjcf_path = mjcf.StringAttr("main");
  const std::int64_t n = mjcf.IntAttr("files");
  if (n < 1 || n > 100000) mjcf.Fail("attribute 'files' must be in [1, 100000], got " + std::to_string(n));
  for (std::int64_t i = 0; i < n; ++i) {
    const h5::Node g = mjcf.OpenGroup(FileGroupName(static_cast<std::size_t>(i)));
    p.model.files.push_back(MjcfFile{g.StringAttr("path"), g.ReadString("text")});
  }
  return p;
}

std::string ReadExecution(const h5::Node& root) {
  if (!root.HasAttr("execution")) return ExecutionName(Execution::kOpenLoop);
  const std::string e = root.StringAttr("execution");
  try {
    ParseExecution(e);
  } catch (const std::invalid_argument& err) {
    root.Fail(std::string("attribute 'execution' ") + err.what());
  }
  return e;
}

std::int64_t ReadEndsAtInsertion(const h5::Node& root) {
  if (!root.HasAttr("execution_ends_at_insertion")) {
    // Open loop nothing ends early; goal-held files of older binaries did not say which way they ended.
    return ReadExecution(root) == ExecutionName(Execution::kGoalHeld) ? -1 : 0;
  }
  const std::int64_t v = root.IntAttr("execution_ends_at_insertion");
  if (v != 0 && v != 1) {
    root.Fail("attribute 'execution_ends_at_insertion' must be 0 or 1, got " + std::to_string(v));
  }
  if (v == 1 && ReadExecution(root) != ExecutionName(Execution::kGoalHeld)) {
    root.Fail("attribute 'execution_ends_at_insertion' is 1, but 'execution' is not goal-held");
  }
  return v;
}

void CheckEndsAtInsertion(const std::string& path, const std::string& execution, std::int64_t ends_at_insertion) {
  try {
    ParseExecution(execution);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": execution " + e.what());
  }
  if (ends_at_insertion < -1 || ends_at_insertion > 1) {
    throw std::invalid_argument(path + ": execution_ends_at_insertion must be -1 (not recorded), 0 or 1, not " +
                                std::to_string(ends_at_insertion));
  }
  if (ends_at_insertion != 0 && execution != ExecutionName(Execution::kGoalHeld)) {
    throw std::invalid_argument(path + ": execution_ends_at_insertion is " + std::to_string(ends_at_insertion) +
                                ", but the execution is '" + execution + "': open-loop executions record 0");
  }
}

}  // namespace rcap
