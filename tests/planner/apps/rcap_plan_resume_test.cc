// rcap-plan writes each trajectory to OUT.tmp as it finishes and continues a stopped run with --resume:
// a run stopped after j trajectories (--stop-after j, deterministic) and resumed gives the file an
// uninterrupted run gives, in every dataset and attribute but wall times and provenance
// (reports/h5_compare.py), and plans only the trajectories the .tmp lacks. A .tmp of another run is
// refused naming the .tmp and the setting; a .tmp HDF5 cannot open is started over with a warning
// (each trajectory has its own streams, so that gives the same plans), as is any .tmp without --resume.
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "planner/base/hash.h"
#include "planner/io/h5.h"
#include "planner/io/plan_file.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;
using testing::DirEntries;
using testing::Shell;
using testing::ShellResult;

// B-EST on PEG with a small iteration budget: of the three trajectories two solve, each with a
// validation record (a particle added), a shortening check and a robustness estimate, one times out.
// `changed` replaces options of that run ("--seed 8"; one option, given once, as boost wants it).
std::string PlanCommand(const std::string& changed = "") {
  std::vector<std::pair<std::string, std::string>> options = {
      {"--method", "best"}, {"--particles", "2"}, {"--seed", "7"}, {"--trajectories", "3"}, {"--time-budget", "0"},
      {"--max-iterations", "150"}, {"--validation", "3"}, {"--rounds", "1"}, {"--estimate", "3"}, {"--shorten", "1"}};
  std::string command = RCAP_PLAN_EXE;
  const std::string name = changed.substr(0, changed.find(' '));
  bool replaced = false;
  for (const auto& [option, value] : options) {
    if (option == name) {
      command += " " + changed;
      replaced = true;
    } else {
      command += " " + option + " " + value;
    }
  }
  return replaced || changed.empty() ? command : command + " " + changed;
}
const std::string kRun = PlanCommand();

std::string Dir(const std::string& test) { return testing::FreshTempDir("rcap_plan_resume_test", test); }

ShellResult Compare(const std::string& a, const std::string& b) {
  return Shell("/usr/bin/python3 " + std::string(RCAP_SOURCE_DIR) + "/reports/h5_compare.py " + a + " " + b);
}

// The uninterrupted run, made once per process.
const std::string& Clean() {
  static const std::string path = [] {
    const std::string p = testing::TempPath("rcap_plan_resume_test", "clean.h5");
    const ShellResult r = Shell(kRun + " --out " + p);
    EXPECT_EQ(r.code, 0) << r.output;
    const PlanFile f = ReadPlanFile(p);
    EXPECT_EQ(f.plans.size(), 3u);
    int solved = 0;
    for (const StoredPlan& plan : f.plans) {
      solved += plan.solved();
      if (plan.solved()) {
        EXPECT_FALSE(plan.metrics.validation.empty());
        EXPECT_GT(plan.estimate.trials, 0);
      }
    }
    EXPECT_GE(solved, 1) << "the comparison should cover solved plans";
    return p;
  }();
  return path;
}

// Stopped after j trajectories and resumed (j = 1 with the next trajectory half written, as a kill
// during its write leaves it): the same file, and only trajectories j+1.. are planned again.
TEST(RcapPlanResumeTest, AResumedRunEqualsAnUninterruptedOne) {
  const std::string clean = Clean();
  for (const int j : {1, 2}) {
    const std::string dir = Dir("stopped_after_" + std::to_string(j)), out = dir + "/plans.h5";
    const ShellResult stopped = Shell(kRun + " --stop-after " + std::to_string(j) + " --out " + out);
    ASSERT_EQ(stopped.code, 0) << stopped.output;
    EXPECT_NE(stopped.output.find("stopped after " + std::to_string(j) + " of 3 trajectories; continue with --resume"),
              std::string::npos) << stopped.output;
    EXPECT_EQ(DirEntries(dir), std::set<std::string>{"plans.h5.tmp"});
    if (j == 1) {
      const h5::Node f = h5::OpenFile(out + ".tmp", /*writable=*/true);
      EXPECT_EQ(f.IntAttr("completed"), 1);
      const h5::Node g = f.OpenGroup("trajectories").CreateGroup("000001");
      g.SetAttr("index", std::int64_t{1});
    }
    const ShellResult resumed = Shell(kRun + " --resume --out " + out);
    ASSERT_EQ(resumed.code, 0) << resumed.output;
    EXPECT_NE(resumed.output.find("resumed " + std::to_string(j) + " of 3 trajectories from " + out + ".tmp"),
              std::string::npos) << resumed.output;
    EXPECT_NE(resumed.output.find("(" + std::to_string(j) + " resumed from " + out + ".tmp); wrote " + out),
              std::string::npos) << resumed.output;
    for (int k = 1; k <= 3; ++k) {  // progress lines name trajectory k as "trajectory k/3"
      const bool planned = resumed.output.find("trajectory " + std::to_string(k) + "/3") != std::string::npos;
      EXPECT_EQ(planned, k > j) << "trajectory " << k << " of 3 after " << j << " resumed:\n" << resumed.output;
    }
    EXPECT_EQ(DirEntries(dir), std::set<std::string>{"plans.h5"});
    const ShellResult same = Compare(clean, out);
    EXPECT_EQ(same.code, 0) << "resumed after " << j << ":\n" << same.output;
  }
  // Negative control: the comparison tells another run (seed 8) from the clean one.
  const std::string other = Dir("other_seed") + "/plans.h5";
  ASSERT_EQ(Shell(PlanCommand("--seed 8") + " --out " + other).code, 0);
  EXPECT_EQ(Compare(clean, other).code, 1);
}

// A .tmp of another run (seed, method, budget, shortening, shard) is refused: exit 1, the .tmp and the
// setting named, nothing at --out, the .tmp unchanged.
TEST(RcapPlanResumeTest, ATmpOfAnotherRunIsRefusedNamingTheFileAndSetting) {
  const std::string dir = Dir("other_run"), out = dir + "/plans.h5";
  ASSERT_EQ(Shell(kRun + " --stop-after 1 --out " + out).code, 0);
  const std::string before = FileHash(out + ".tmp");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--seed 8", "'seed' differs from this run's (file: '7', this run: '8')"},
      {"--method mbest", "'method' differs from this run's (file: 'best', this run: 'mbest')"},
      {"--max-iterations 151", "'max_iterations' differs"},
      {"--shorten 0", "'shorten_checks' differs"},
      {"--shorten-guard 3", "'shorten_guard' differs"},
      {"--particles 3", "'particles' differs"},
      {"--trajectories 4", "'trajectories_total' differs"},
      {"--shard 1/2", "'shard_count' differs"},
  };
  for (const auto& [option, message] : cases) {
    const ShellResult r = Shell(PlanCommand(option) + " --resume --out " + out);
    EXPECT_EQ(r.code, 1) << option << "\n" << r.output;
    EXPECT_NE(r.output.find("rcap-plan: error: " + out + ".tmp: /: cannot resume: " + message), std::string::npos)
        << option << "\n" << r.output;
    EXPECT_EQ(DirEntries(dir), std::set<std::string>{"plans.h5.tmp"}) << option;
    EXPECT_EQ(FileHash(out + ".tmp"), before) << option;
  }
}

// A .tmp HDF5 cannot open (cut off while it was created) is started over with a warning; without
// --resume an existing .tmp is started over too, saying so. Both give the clean run's file.
TEST(RcapPlanResumeTest, ADamagedTmpOrOneWithoutResumeIsStartedOver) {
  const std::string clean = Clean();
  const std::string dir = Dir("damaged"), out = dir + "/plans.h5";
  std::ofstream(out + ".tmp") << "not an HDF5 file";
  const ShellResult r = Shell(kRun + " --resume --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("rcap-plan: warning: " + out + ".tmp: not an HDF5 file (interrupted while it was written); "
                          "starting over"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("resumed 0 of 3 trajectories"), std::string::npos) << r.output;
  EXPECT_EQ(DirEntries(dir), std::set<std::string>{"plans.h5"});
  EXPECT_EQ(Compare(clean, out).code, 0);

  const std::string again = dir + "/again.h5";
  ASSERT_EQ(Shell(kRun + " --stop-after 1 --out " + again).code, 0);
  const ShellResult fresh = Shell(kRun + " --out " + again);
  ASSERT_EQ(fresh.code, 0) << fresh.output;
  EXPECT_NE(fresh.output.find("rcap-plan: warning: " + again + ".tmp is left from an unfinished run; starting over "
                              "(--resume continues it)"), std::string::npos) << fresh.output;
  EXPECT_NE(fresh.output.find("trajectory 1/3"), std::string::npos) << fresh.output;
  EXPECT_EQ(Compare(clean, again).code, 0);
}

// A finished plans file in the place of the .tmp is no unfinished run: refused, naming it.
TEST(RcapPlanResumeTest, AFinishedFileAsTheTmpIsRefused) {
  const std::string dir = Dir("finished"), out = dir + "/plans.h5";
  ASSERT_EQ(Shell(PlanCommand("--max-iterations 5") + " --out " + dir + "/finished.h5").code, 0);
  fs::rename(dir + "/finished.h5", out + ".tmp");
  const ShellResult r = Shell(kRun + " --resume --out " + out);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find(out + ".tmp: /: cannot resume: not the .tmp of an unfinished run"), std::string::npos)
      << r.output;
  EXPECT_EQ(DirEntries(dir), std::set<std::string>{"plans.h5.tmp"});
}

}  // namespace
}  // namespace rcap
