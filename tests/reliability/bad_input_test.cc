// Bad input across every executable (docs/RELIABILITY.md): each case asserts the exit code, that the
// message names the option, file or field, and that nothing is left at the output path (no OUT, no
// OUT.tmp). Faults (a full disk, signals, MuJoCo errors) are in faults_test.cc.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "planner/base/hash.h"
#include "planner/io/plan_file.h"
#include "tests/support/refusal.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;
using testing::Shell;
using testing::ShellResult;

using testing::DirEntries;

std::string Dir(const std::string& test) { return testing::FreshTempDir("bad_input_test", test); }

// One solved EST plan (a fraction of a second), made once per test process.
const std::string& PlansFile() {
  static const std::string path = [] {
    const std::string p = testing::TempPath("bad_input_test", "plans.h5");
    const ShellResult r = Shell(std::string(RCAP_PLAN_EXE) + " --method est --seed 3 --time-budget 0 "
                                "--max-iterations 300 --estimate 0 --shorten 0 --validation 0 --out " + p);
    EXPECT_EQ(r.code, 0) << r.output;
    return p;
  }();
  return path;
}

using Case = testing::RefusalCase;

// Runs every case in its own empty directory and checks code, message and that the directory is still
// empty afterwards (nothing written, not even OUT.tmp): tests/support/refusal.h.
void ExpectRefused(const std::string& test, const std::vector<Case>& cases) {
  testing::ExpectRefusals("bad_input_test", test, cases);
}

const std::string kPlan = RCAP_PLAN_EXE;
const std::string kEvaluate = RCAP_EVALUATE_EXE;
const std::string kStats = RCAP_STATS_EXE;

TEST(BadInputTest, NonFiniteAndOutOfRangeOptionsAreRefusedNamingTheOption) {
  const std::string plans = " --plans " + PlansFile();
  const std::string plan = kPlan + " --method est --max-iterations 20 --out out.h5 ";
  ExpectRefused("options", {
      {kEvaluate + plans + " --out out.h5 --settle-time -1", 2, "--settle-time must be a finite number in [0, 3600], got -1"},
      {kEvaluate + plans + " --out out.h5 --settle-time nan", 2, "--settle-time must be a finite number in [0, 3600], got nan"},
      {kEvaluate + plans + " --out out.h5 --settle-time 1e9", 2, "--settle-time must be a finite number in [0, 3600], got 1e+09"},
      {kEvaluate + plans + " --out out.h5 --executions 0", 2, "--executions must be in [1, 1e9]"},
      {kEvaluate + plans + " --out out.h5 --execution closed-loop", 2,
       "--execution must be open-loop or goal-held, got 'closed-loop'"},
      {kEvaluate + plans + " --out out.h5 --executions 10000000000", 2, "--executions must be in [1, 1e9]"},
      {kEvaluate + plans + " --out out.h5 --block 0", 2, "--block must be in [1, 1e7]"},
      {kEvaluate + plans + " --out out.h5 --threads 100000", 2, "--threads must be in [0, 256], got 100000"},
      {kEvaluate + plans + " --out out.h5 --threads -1", 2, "--threads must be in [0, 256], got -1"},
      {plan + "--time-budget nan", 2, "--time-budget must be a finite number in [0, 1e+07], got nan"},
      {plan + "--time-budget inf", 2, "--time-budget must be a finite number in [0, 1e+07], got inf"},
      {plan + "--time-budget -1", 2, "--time-budget must be a finite number in [0, 1e+07], got -1"},
      {plan + "--threads 100000", 2, "--threads must be in [0, 256]"},
      {plan + "--particles 0", 2, "--particles must be in [1, 10000]"},
      {plan + "--execution held", 2, "--execution must be open-loop or goal-held, got 'held'"},
      {kPlan + " --method est --max-iterations -5 --out out.h5", 2, "--max-iterations must be >= 0"},
      {kStats + " curve --param friction --bins 10000000 --out c.csv x.h5", 2, "--bins must be in [1, 100000]"},
      {kStats + " curve --param friction --bootstrap -1 --out c.csv x.h5", 2, "--bootstrap must be in [0, 1e6]"},
      {kStats + " heatmap --x stiffness --y damping --bins 100000 --out g.csv x.h5", 2, "--bins must be in [1, 10000]"},
      {kStats + " gate --baseline b.csv --current c.h5 --alpha nan", 2, "--alpha must be a finite number"},
      {kStats + " gate --baseline b.csv --current c.h5 --alpha 2", 2, "--alpha must be a finite number in [1e-300, 0.5], got 2"},
      {kStats + " fisher 3/2 1/2", 2, "invalid success count '3/2': successes (3) exceed trials (2)"},
      {kStats + " fisher 1/2 x/2", 2, "invalid success count 'x/2'"},
      {std::string(RCAP_SIMULATE_EXE) + " --threads 999 --out sim", 2, "--threads must be in [0, 256], got 999"},
      {std::string(RCAP_SIMULATE_EXE) + " --entry-height nan --out sim", 2, "--entry-height must be a finite number"},
      {std::string(RCAP_BENCH_PROPAGATE_EXE) + " --particles 0", 2, "--particles, --repeats and --rounds must be >= 1"},
  });
}

TEST(BadInputTest, OutputsAreCheckedBeforeAnyWork) {
  const std::string plans = " --plans " + PlansFile();
  const std::string plan = kPlan + " --method est --max-iterations 20 ";
  const std::string sub = Dir("outputs_sub");  // an existing directory given as an output file
  ExpectRefused("outputs", {
      {kEvaluate + plans + " --out ''", 2, "--out: the output path is empty"},
      {kEvaluate + plans + " --out " + sub, 2, "--out " + sub + ": is a directory, not a file"},
      {kEvaluate + plans + " --out somewhere/", 2, "names a directory, not a file"},
      {plan + "--out ''", 2, "--out: the output path is empty"},
      {plan + "--out " + sub, 2, "is a directory, not a file"},
      {kStats + " curve --param friction --out '' x.h5", 2, "--out: the output path is empty"},
      {kStats + " heatmap --x stiffness --y damping --out " + sub + " x.h5", 2, "is a directory, not a file"},
      {kStats + " table --out " + sub + " x.h5", 2, "is a directory, not a file"},
      {std::string(RCAP_EXPORT_EXE) + plans + " --out ''", 2, "--out: the output path is empty"},
      {std::string(RCAP_SIMULATE_EXE) + " --out ''", 2, "--out: the output directory is empty"},
  });
  EXPECT_TRUE(DirEntries(sub).empty());
}

TEST(BadInputTest, AnOutputThatIsAnInputIsRefusedAndTheInputKept) {
  const std::string dir = Dir("same_file");
  const std::string plans = dir + "/plans.h5";
  fs::copy_file(PlansFile(), plans);
  fs::create_symlink(plans, dir + "/link.h5");
  const std::string before = FileHash(plans);
  for (const std::string& args : {"--plans " + plans + " --out " + plans,
                                  "--plans " + plans + " --out " + dir + "/./plans.h5",
                                  "--plans " + dir + "/link.h5 --out " + plans}) {
    const ShellResult r = Shell(kEvaluate + " --executions 2 " + args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("is the same file as --plans"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("refusing to overwrite an input"), std::string::npos) << r.output;
  }
  // rcap-stats: an output that is one of the outcomes files read; rcap-export: the plans file.
  ShellResult r = Shell(kStats + " curve --param friction --out " + plans + " " + plans);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("is the same file as input"), std::string::npos) << r.output;
  r = Shell(std::string(RCAP_EXPORT_EXE) + " --plans " + dir + "/link.h5 --out " + plans);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(FileHash(plans), before);
  EXPECT_EQ(DirEntries(dir), (std::set<std::string>{"plans.h5", "link.h5"}));
}

// A plans file whose reference holds a NaN is damaged: it is named, not replayed as "unstable".
TEST(BadInputTest, ANonFiniteNumberInAPlanIsRefusedNamingItsDataset) {
  const std::string dir = Dir("nan_plan");
  PlanFile f = ReadPlanFile(PlansFile());
  ASSERT_FALSE(f.plans.empty());
  ASSERT_GT(f.plans[0].reference.points.size(), 6u);
  PlanFile bad_q = f;
  bad_q.plans[0].reference.points[5].q(2) = std::nan("");
  WritePlanFile(dir + "/nan_q.h5", bad_q.header, bad_q.plans);
  PlanFile bad_mu = f;
  bad_mu.plans[0].particles[0].friction = INFINITY;
  WritePlanFile(dir + "/inf_mu.h5", bad_mu.header, bad_mu.plans);
  ExpectRefused("nan_plan_runs", {
      {kEvaluate + " --plans " + dir + "/nan_q.h5 --out out.h5", 1,
       "/trajectories/000000/reference: dataset 'q_rad' holds a non-finite value at row 5, column 2"},
      {kEvaluate + " --plans " + dir + "/inf_mu.h5 --out out.h5", 1,
       "/trajectories/000000/particles: dataset 'friction' holds a non-finite value at row 0"},
      {std::string(RCAP_EXPORT_EXE) + " --plans " + dir + "/nan_q.h5 --out ref.csv", 1, "non-finite value"},
  });
}

TEST(BadInputTest, ABadScenarioFieldIsNamedByTheScenarioTool) {
  const std::string dir = Dir("scenario");
  fs::copy(std::string(RCAP_TEST_DATA_DIR), dir + "/data", fs::copy_options::recursive);
  const std::string ini = dir + "/data/scenarios/peg/peg.ini";
  std::ifstream in(ini);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string good = "nominal = 0.5";
  ASSERT_NE(text.find(good), std::string::npos);
  for (const auto& [value, message] : std::vector<std::pair<std::string, std::string>>{
           {"1e308", "field 'friction.nominal': 1e+308 is above 100"},
           {"nan", "field 'friction.nominal': must be finite"},
           {"-0.5", "field 'friction.nominal'"}}) {
    std::string t = text;
    t.replace(t.find(good), good.size(), "nominal = " + value);
    std::ofstream(ini) << t;
    const ShellResult r = Shell(std::string(RCAP_SCENARIO_EXE) + " --check " + ini);
    EXPECT_EQ(r.code, 1) << value << "\n" << r.output;
    EXPECT_NE(r.output.find(ini), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << value << "\n" << r.output;
  }
}

// Big requests: Fisher's test on billions of trials stays far below 1 GiB resident (it needed 15.6 GB
// when it held every table) and prints log10 p. The peak is the child's own (wait4), so the test also
// holds under AddressSanitizer, whose address-space reservation rules out an ulimit -v.
TEST(BadInputTest, FisherOnBillionsOfTrialsFitsInOneGibibyte) {
  const std::vector<std::string> args = {kStats, "fisher", "1000000000/2000000000", "998600000/2000000000"};
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (std::freopen("/dev/null", "w", stdout) == nullptr) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  struct rusage usage {};
  ASSERT_EQ(wait4(pid, &status, 0, &usage), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_LT(usage.ru_maxrss, 1024L * 1024L) << "peak resident set " << usage.ru_maxrss << " KiB";

  const ShellResult r = Shell(kStats + " fisher 1000000000/2000000000 998600000/2000000000");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("  A    1000000000  1000000000  2000000000"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("one-sided greater (A better than B):      p = 2.2199e-428  (log10 p = -427.6"),
            std::string::npos) << r.output;
}

// Every executable, tools and benchmarks included, goes through the same command-line error path and
// prints its version (rcap version, commit, MuJoCo version where it simulates).
TEST(BadInputTest, EveryExecutableRefusesUnknownOptionsAndPrintsItsVersion) {
  std::vector<std::pair<std::string, bool>> exes = {
      {RCAP_PLAN_EXE, true},      {RCAP_EVALUATE_EXE, true},        {RCAP_STATS_EXE, false},
      {RCAP_EXPORT_EXE, false},   {RCAP_SCENARIO_EXE, true},        {RCAP_SIMULATE_EXE, true},
      {RCAP_BENCH_PROPAGATE_EXE, true}, {RCAP_MERGE_EXE, false}};
  // The optional executables, when built (tests/CMakeLists.txt).
#ifdef RCAP_RENDER_EXE
  exes.emplace_back(RCAP_RENDER_EXE, true);
#endif
#ifdef RCAP_OMPL_EST_EXE
  exes.emplace_back(RCAP_OMPL_EST_EXE, true);
#endif
  for (const auto& [exe, mujoco] : exes) {
    const std::string tool = fs::path(exe).filename().string();
    const std::string dir = Dir("cli_" + tool);
    ShellResult r = Shell("cd " + dir + " && " + exe + (tool == "rcap-stats" ? " curve" : "") + " --no-such-option");
    EXPECT_EQ(r.code, 2) << tool << "\n" << r.output;
    EXPECT_NE(r.output.find(tool + ": unrecognised option '--no-such-option' (see --help)"), std::string::npos)
        << r.output;
    EXPECT_EQ(r.output.find("terminate called"), std::string::npos) << r.output;
    r = Shell(exe + " --version");
    EXPECT_EQ(r.code, 0) << tool << "\n" << r.output;
    EXPECT_EQ(r.output.rfind(tool + " (rcap ", 0), 0u) << r.output;
    EXPECT_NE(r.output.find(", commit "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(mujoco ? "MuJoCo 2.2." : "MuJoCo: not used by this tool"), std::string::npos) << r.output;
    EXPECT_TRUE(DirEntries(dir).empty()) << tool;
  }
  const ShellResult r = Shell(std::string(RCAP_PROBE_EXE) + " --version");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("rcap-probe (rcap "), std::string::npos) << r.output;
}

}  // namespace
}  // namespace rcap
