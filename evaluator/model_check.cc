#include "evaluator/model_check.h"

#include <map>
#include <vector>

namespace rcap {
namespace {

// The MJCF files whose text differs between the two records ("peg.xml", "payload.xml (new)", ...).
std::vector<std::string> ChangedFiles(const ModelSource& made, const ModelSource& now) {
  std::map<std::string, const std::string*> before;
  for (const MjcfFile& f : made.files) before[f.path] = &f.text;
  std::vector<std::string> changed;
  for (const MjcfFile& f : now.files) {
    const auto it = before.find(f.path);
    if (it == before.end()) {
      changed.push_back(f.path + " (new)");
    } else {
      if (*it->second != f.text) changed.push_back(f.path);
      before.erase(it);
    }
  }
  for (const auto& [path, text] : before) changed.push_back(path + " (no longer included)");
  return changed;
}

}  // namespace

ModelCheck CheckPlansModel(const std::string& plans_path, const PlanFileHeader& plans, const ModelSource& current) {
  const ModelSource& made = plans.provenance.model;
  ModelCheck out;
  if (!made.recorded()) {
    out.result = ModelCheck::Result::kUnrecorded;
    out.message = plans_path + " records no model fingerprint (plans format version " +
                  std::to_string(plans.format_version) + "): cannot check that its plans were made on the model of " +
                  current.mjcf_path + " (model fingerprint " + current.fingerprint + ")";
    return out;
  }
  if (made.fingerprint == current.fingerprint) return out;
  out.result = ModelCheck::Result::kDifferent;
  const std::vector<std::string> changed = ChangedFiles(made, current);
  std::string what;
  for (const std::string& c : changed) what += (what.empty() ? "" : ", ") + c;
  out.message = plans_path + ": the plans were made on a different model of scenario '" + plans.provenance.scenario +
                "': model fingerprint " + made.fingerprint + " in the plans file, " + current.fingerprint + " of " +
                current.mjcf_path + " (" +
                (changed.empty() ? std::string("the MJCF texts are the same: an asset they load or MuJoCo differs")
                                 : "changed MJCF: " + what) +
                ")";
  return out;
}

}  // namespace rcap
