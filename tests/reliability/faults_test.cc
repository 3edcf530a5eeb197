// Faults (docs/RELIABILITY.md): a full disk, signals, MuJoCo errors. A full disk is injected with a
// file-size limit (ulimit -f, SIGXFSZ ignored: every write past the limit fails with EFBIG, as on a
// full file system), which needs no root and no mount. Each case checks exit code, message and what
// is left on disk.
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "planner/base/hash.h"
#include "planner/io/outcome_file.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;
using testing::Shell;
using testing::ShellResult;

using testing::DirEntries;

std::string Dir(const std::string& test) { return testing::FreshTempDir("faults_test", test); }

const std::string kPlan = std::string(RCAP_PLAN_EXE) + " --method est --seed 3 --time-budget 0 --max-iterations 300 "
                          "--estimate 0 --shorten 0 --validation 0";

// `command` with writes limited to `kib` KiB per file.
std::string Limited(int kib, const std::string& command) {
  return "sh -c 'trap \"\" XFSZ; ulimit -f " + std::to_string(kib) + "; exec " + command + "'";
}

TEST(FaultsTest, APlanWriteOnAFullDiskFailsCleanlyAndLeavesNothing) {
  const std::string dir = Dir("plan_full");
  const ShellResult r = Shell(Limited(20, kPlan + " --out " + dir + "/plans.h5"));
  EXPECT_EQ(r.code, 1) << r.output;  // an error exit, not SIGSEGV at exit inside HDF5
  EXPECT_NE(r.output.find("rcap-plan: error: " + dir + "/plans.h5.tmp: /: cannot write to the file (is the disk "
                          "full?)"), std::string::npos) << r.output;
  EXPECT_TRUE(DirEntries(dir).empty());
  // With space, the same command writes the file.
  const ShellResult ok = Shell(kPlan + " --out " + dir + "/plans.h5");
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_EQ(DirEntries(dir), std::set<std::string>{"plans.h5"});
}

TEST(FaultsTest, AnEvaluationOnAFullDiskFailsCleanlyAndCanBeRunAgain) {
  const std::string dir = Dir("evaluate_full");
  ASSERT_EQ(Shell(kPlan + " --out " + dir + "/plans.h5").code, 0);
  const std::string evaluate = std::string(RCAP_EVALUATE_EXE) + " --plans " + dir +
                               "/plans.h5 --executions 1200 --block 100 --seed 2 --out " + dir + "/outcomes.h5";
  for (const int kib : {30, 60}) {  // the first block fails, or a later one
    const ShellResult r = Shell(Limited(kib, evaluate));
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot write to the file (is the disk full?); " + dir +
                            "/outcomes.h5.tmp cannot be continued and was removed: free space and run again"),
              std::string::npos) << r.output;
    EXPECT_EQ(DirEntries(dir), std::set<std::string>{"plans.h5"}) << kib;
  }
  const ShellResult ok = Shell(evaluate);
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_EQ(ReadOutcomeFile(dir + "/outcomes.h5").rows.size(), 1200u);
}

TEST(FaultsTest, ResumingFromADamagedTmpStartsOverWithAWarning) {
  const std::string dir = Dir("damaged_tmp");
  ASSERT_EQ(Shell(kPlan + " --out " + dir + "/plans.h5").code, 0);
  const std::string evaluate = std::string(RCAP_EVALUATE_EXE) + " --plans " + dir + "/plans.h5 --executions 7 ";
  ASSERT_EQ(Shell(evaluate + "--out " + dir + "/clean.h5").code, 0);
  std::ofstream(dir + "/outcomes.h5.tmp") << "not an HDF5 file";
  const ShellResult r = Shell(evaluate + "--resume --out " + dir + "/outcomes.h5");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("rcap-evaluate: warning: " + dir + "/outcomes.h5.tmp: not an HDF5 file (interrupted while "
                          "it was written); starting over"), std::string::npos) << r.output;
  const OutcomeTable a = ReadOutcomeFile(dir + "/clean.h5"), b = ReadOutcomeFile(dir + "/outcomes.h5");
  ASSERT_EQ(a.rows.size(), 7u);
  ASSERT_EQ(b.rows.size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) EXPECT_EQ(a.rows[i].goal_distance_m, b.rows[i].goal_distance_m) << i;
  EXPECT_EQ(DirEntries(dir), (std::set<std::string>{"plans.h5", "clean.h5", "outcomes.h5"}));
}

// Runs `command` in the background of a shell with SIGINT at its default (a non-interactive shell starts
// background jobs with SIGINT ignored, so Ctrl-C reaches only the foreground), then sends `signal` once
// `ready` (a shell test) holds, and prints the exit status as exit=N.
std::string KillWhen(const std::string& command, const std::string& ready, const std::string& signal) {
  return "/usr/bin/python3 -c 'import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); "
         "os.execvp(\"sh\", [\"sh\", \"-c\", sys.argv[1]])' '" + command + "' & pid=$!; while ! " + ready +
         " && kill -0 $pid 2>/dev/null; do sleep 0.02; done; kill -" + signal + " $pid; wait $pid; echo exit=$?";
}

// rcap-evaluate killed by each signal mid-run: nothing at --out, and --resume then gives the same file
// as a run that was never interrupted. The kill comes once the .tmp exists; whenever it lands, the
// assertions are the same (the run is several seconds of replays, far longer than the wait).
TEST(FaultsTest, AKilledEvaluationLeavesNothingAtOutAndResumesToTheSameFile) {
  const std::string dir = Dir("signals");
  ASSERT_EQ(Shell(kPlan + " --out " + dir + "/plans.h5").code, 0);
  const std::string args = " --plans " + dir + "/plans.h5 --seed 4 --threads 2";
  ASSERT_EQ(Shell(std::string(RCAP_EVALUATE_EXE) + args + " --executions 400 --out " + dir + "/clean.h5").code, 0);
  for (const std::string signal : {"KILL", "TERM", "INT"}) {
    const std::string out = dir + "/killed_" + signal + ".h5";
    const ShellResult r = Shell(KillWhen("exec " + std::string(RCAP_EVALUATE_EXE) + args +
                                         " --executions 400 --block 50 --out " + out,
                                         "[ -e " + out + ".tmp ]", signal));
    // Killed before it finished: the exit status says so and nothing is at --out.
    EXPECT_EQ(r.output.find("exit=0"), std::string::npos) << signal << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << signal;
    const ShellResult resumed =
        Shell(std::string(RCAP_EVALUATE_EXE) + args + " --executions 400 --block 50 --resume --out " + out);
    ASSERT_EQ(resumed.code, 0) << resumed.output;
    const OutcomeTable a = ReadOutcomeFile(dir + "/clean.h5"), b = ReadOutcomeFile(out);
    ASSERT_EQ(a.rows.size(), b.rows.size());
    for (std::size_t i = 0; i < a.rows.size(); ++i) {
      EXPECT_EQ(a.rows[i].success, b.rows[i].success) << signal << " row " << i;
      EXPECT_EQ(a.rows[i].steps, b.rows[i].steps) << signal << " row " << i;
      EXPECT_EQ(a.rows[i].goal_distance_m, b.rows[i].goal_distance_m) << signal << " row " << i;
    }
  }
}

// rcap-plan killed mid-search leaves the previous file at --out untouched; what it leaves is its
// OUT.tmp (the trajectories it finished, for --resume: RcapPlanResumeTest), nothing else.
TEST(FaultsTest, AKilledPlanningRunKeepsThePreviousFile) {
  const std::string dir = Dir("plan_signals");
  const std::string out = dir + "/plans.h5";
  ASSERT_EQ(Shell(kPlan + " --out " + out).code, 0);
  const std::string before = FileHash(out);
  for (const std::string signal : {"KILL", "TERM", "INT"}) {
    fs::remove(out + ".tmp");
    // A search of a few minutes, killed once its .tmp exists (if a signal failed to stop it, it would
    // end by itself, exit 0, and fail the test).
    const ShellResult r = Shell(KillWhen("exec " + std::string(RCAP_PLAN_EXE) +
                                         " --method mbest --particles 10 --time-budget 0 --max-iterations 3000 --out " +
                                         out, "[ -e " + out + ".tmp ]", signal));
    EXPECT_EQ(r.output.find("exit=0"), std::string::npos) << signal << "\n" << r.output;
    EXPECT_EQ(FileHash(out), before) << signal;
    EXPECT_EQ(DirEntries(dir), (std::set<std::string>{"plans.h5", "plans.h5.tmp"})) << signal;
  }
}

// A MuJoCo error (here: a model whose stack is far too small for one step) ends the run with an rcap
// message on stderr and exit code 1: no "Press Enter", no MUJOCO_LOG.TXT, no output.
TEST(FaultsTest, AMujocoErrorBecomesAnRcapErrorWithoutALogFile) {
  const std::string dir = Dir("mujoco_error");
  fs::copy(std::string(RCAP_TEST_DATA_DIR), dir + "/data", fs::copy_options::recursive);
  const std::string xml = dir + "/data/scenarios/peg/peg.xml";
  std::ifstream in(xml);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string stack = "nstack=\"20000\"";
  ASSERT_NE(text.find(stack), std::string::npos);
  text.replace(text.find(stack), stack.size(), "nstack=\"300\"");
  std::ofstream(xml) << text;
  fs::create_directories(dir + "/work");
  const ShellResult r = Shell("cd " + dir + "/work && RCAP_DATA_DIR=" + dir + "/data " + RCAP_SIMULATE_EXE +
                              " --particles 2 --out sim < /dev/null");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("rcap: error: MuJoCo: Stack overflow"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Press Enter"), std::string::npos) << r.output;
  EXPECT_TRUE(DirEntries(dir + "/work").empty());  // no MUJOCO_LOG.TXT, no sim/
}

}  // namespace
}  // namespace rcap
