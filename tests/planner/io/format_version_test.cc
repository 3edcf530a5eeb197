// The format-version checks of the plans and outcomes files, on files edited by another HDF5 writer
// (h5py, as a user's script would): a newer, an older-than-supported, a missing or a non-integer
// `format_version` is refused with a message naming the file and the version (and the versions this
// rcap reads), by the readers and by the commands that read them, which write nothing.
#include <cstdint>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "planner/io/outcome_file.h"
#include "planner/io/plan_file.h"
#include "tests/planner/io/sample_provenance.h"
#include "tests/support/refusal.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;
using testing::Shell;
using testing::ShellResult;

std::string Temp(const std::string& name) { return testing::TempPath("format_version_test", name); }

// Sets (or, with value "delete", removes) the root attribute format_version with h5py. `value` is a
// Python expression: "numpy.int64(4)", "'3'".
void EditVersion(const std::string& path, const std::string& value) {
  const std::string edit = value == "delete" ? "del f.attrs['format_version']" : "f.attrs['format_version'] = " + value;
  const ShellResult r = Shell("/usr/bin/python3 -c \"import sys, numpy, h5py\nwith h5py.File(sys.argv[1], 'r+') as f:\n    " +
                              edit + "\" " + path);
  ASSERT_EQ(r.code, 0) << r.output;
}

std::string PlansFile(const std::string& name) {
  PlanFileHeader h;
  h.provenance = testing::SampleProvenance();
  h.method = "est";
  StoredPlan p;
  p.status = PlannerStatus::kExactSolution;
  p.controls.push_back(Control{});
  p.reference.dt_s = 0.005;
  p.reference.points.resize(3);
  for (ReferencePoint& pt : p.reference.points) pt.q.setZero(), pt.qd.setZero(), pt.qdd.setZero();
  p.particles = {ModelParams{}};
  p.final_goal_distance_m = {0.0};
  const std::string path = Temp(name);
  WritePlanFile(path, h, {p});
  return path;
}

std::string OutcomesFile(const std::string& name) {
  OutcomeFileHeader h;
  h.provenance = testing::SampleProvenance();
  h.total = 1;
  h.intervals = {{"friction", 0.5, 0.0625, 4.0}};
  const std::string path = Temp(name);
  fs::remove(path);
  OutcomeWriter w(path, h, false);
  w.Append({ExecutionOutcome{}});
  w.Finish();
  return path;
}

template <typename Read>
std::string Refusal(Read read, const std::string& path) {
  try {
    read(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " was read";
  return "";
}

TEST(FormatVersionTest, PlansFilesOfOtherVersionsAreRefused) {
  const std::string range = "(this rcap reads versions " + std::to_string(kPlansOldestReadableVersion) + " to " +
                            std::to_string(kPlansFormatVersion) + "; re-run rcap-plan)";
  const std::int64_t newer = kPlansFormatVersion + 1, older = kPlansOldestReadableVersion - 1;
  const std::string good = PlansFile("good_plans.h5");
  EXPECT_EQ(ReadPlanFile(good).header.format_version, kPlansFormatVersion);
  EditVersion(good, "numpy.int64(" + std::to_string(kPlansFormatVersion) + ")");  // h5py's own write reads back
  EXPECT_EQ(ReadPlanFile(good).plans.size(), 1u);
  for (const auto& [name, version] : {std::pair<std::string, std::int64_t>{"newer", newer}, {"older", older},
                                      {"far_newer", 1000000}}) {
    const std::string path = PlansFile(name + "_plans.h5");
    EditVersion(path, "numpy.int64(" + std::to_string(version) + ")");
    const std::string m = Refusal(ReadPlanFile, path);
    EXPECT_NE(m.find(path + ": /: plans format version " + std::to_string(version) + " is not supported " + range),
              std::string::npos) << m;
  }
  const std::string missing = PlansFile("missing_plans.h5");
  EditVersion(missing, "delete");
  EXPECT_NE(Refusal(ReadPlanFile, missing).find(missing + ": /: missing attribute 'format_version'"), std::string::npos);
  const std::string text = PlansFile("text_plans.h5");
  EditVersion(text, "'3'");
  EXPECT_NE(Refusal(ReadPlanFile, text).find(text + ": /: attribute 'format_version' is not an integer"),
            std::string::npos) << Refusal(ReadPlanFile, text);
}

TEST(FormatVersionTest, OutcomesFilesOfOtherVersionsAreRefused) {
  const std::string range = "(this rcap reads versions " + std::to_string(kOutcomesOldestReadableVersion) + " to " +
                            std::to_string(kOutcomesFormatVersion) + "; re-run rcap-evaluate)";
  for (const std::int64_t version : {kOutcomesFormatVersion + 1, kOutcomesOldestReadableVersion - 1, std::int64_t{0}}) {
    const std::string path = OutcomesFile("v" + std::to_string(version) + "_outcomes.h5");
    EditVersion(path, "numpy.int64(" + std::to_string(version) + ")");
    for (const std::string& m : {Refusal(ReadOutcomeFile, path), Refusal(ReadOutcomeHeader, path)}) {
      EXPECT_NE(m.find(path + ": /: unsupported outcomes format version " + std::to_string(version) + " " + range),
                std::string::npos) << m;
    }
  }
  const std::string missing = OutcomesFile("missing_outcomes.h5");
  EditVersion(missing, "delete");
  EXPECT_NE(Refusal(ReadOutcomeFile, missing).find(missing + ": /: missing attribute 'format_version'"),
            std::string::npos);
  const std::string text = OutcomesFile("text_outcomes.h5");
  EditVersion(text, "'4'");
  EXPECT_NE(Refusal(ReadOutcomeFile, text).find("attribute 'format_version' is not an integer"), std::string::npos);
}

// The commands refuse such files before any work: rcap-evaluate and rcap-export on a newer plans
// file, rcap-merge on a newer outcomes shard; nothing is written.
TEST(FormatVersionTest, CommandsRefuseANewerFileAndWriteNothing) {
  const std::string plans = PlansFile("cli_plans.h5");
  EditVersion(plans, "numpy.int64(" + std::to_string(kPlansFormatVersion + 1) + ")");
  const std::string outcomes = OutcomesFile("cli_outcomes.h5");
  EditVersion(outcomes, "numpy.int64(" + std::to_string(kOutcomesFormatVersion + 1) + ")");
  const std::string not_supported = "plans format version " + std::to_string(kPlansFormatVersion + 1) + " is not supported";
  testing::ExpectRefusals("format_version_test", "cli", {
      {std::string(RCAP_EVALUATE_EXE) + " --plans " + plans + " --executions 2 --out out.h5", 1, plans + ": /: " + not_supported},
      {std::string(RCAP_EXPORT_EXE) + " --plans " + plans + " --out ref.csv", 1, plans + ": /: " + not_supported},
      {std::string(RCAP_MERGE_EXE) + " --out merged.h5 " + outcomes, 1,
       outcomes + ": /: unsupported outcomes format version " + std::to_string(kOutcomesFormatVersion + 1)},
  });
}

}  // namespace
}  // namespace rcap
