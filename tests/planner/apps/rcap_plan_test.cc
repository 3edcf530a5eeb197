// rcap-plan's bad arguments and its --config file: a missing, malformed or unknown-keyed config, an
// option value of the wrong type or out of range (on the command line or in the config) exits
// non-zero with a message naming the file and the field or option, and plans nothing (its output
// directory stays empty). A good config is read, recorded in the plans file, and the command line
// overrides it.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "planner/io/plan_file.h"
#include "tests/support/refusal.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

using testing::Shell;
using testing::ShellResult;

const std::string kPlan = RCAP_PLAN_EXE;

struct ParticleCountCase {
  std::string method, flags;
  int n;
};

// A config file outside the cases' own (empty) directories.
std::string Config(const std::string& name, const std::string& text) {
  const std::string path = testing::TempPath("rcap_plan_test_configs", name);
  std::ofstream(path) << text;
  return path;
}

TEST(RcapPlanTest, BadArgumentsAreRefusedNamingTheOption) {
  const std::string plan = kPlan + " --method est --time-budget 0 --max-iterations 20 --out out.h5 ";
  testing::ExpectRefusals("rcap_plan_test", "arguments", {
      {plan + "--trajectories 0", 2, "--trajectories must be in [1, 100000]"},
      {plan + "--trajectories 100001", 2, "--trajectories must be in [1, 100000]"},
      {plan + "--particles 10001", 2, "--particles must be in [1, 10000]"},
      {plan + "--shard 3/2", 2, "--shard: "},
      {plan + "--shard 0/2", 2, "--shard: "},
      {plan + "--shard two", 2, "--shard: "},
      {plan + "--draw-scale cubic", 2, "--design/--draw-scale/--validation-scale: "},
      {plan + "--design grid", 2, "--design/--draw-scale/--validation-scale: "},
      {plan + "--validation -1", 2, "--validation must be in [0, 100000]"},
      {plan + "--rounds 256", 2, "--rounds must be in [0, 255]"},
      {plan + "--estimate 1000001", 2, "--estimate must be in [0, 1000000]"},
      {plan + "--shorten -1", 2, "--shorten must be in [0, 100000]"},
      {plan + "--particles many", 2, "particles"},
      {plan + "--seed -x", 2, "seed"},
      {plan + "--no-such-option 1", 2, "no-such-option"},
      {plan + "--scenario no_such_scenario", 1, "no_such_scenario"},
      {kPlan + " --method est --time-budget 0 --max-iterations 0 --out out.h5", 2,
       "--time-budget and --max-iterations are both 0: a search needs a budget"},
  });
}

TEST(RcapPlanTest, BadConfigFilesAreRefusedNamingFileAndField) {
  const std::string plan = kPlan + " --time-budget 0 --max-iterations 20 --out out.h5 --config ";
  const std::string missing = testing::TempPath("rcap_plan_test_configs", "missing.ini");
  const std::string malformed = Config("malformed.ini", "method = est\nthis line has no equals sign\n");
  const std::string unknown = Config("unknown.ini", "method = est\nparticls = 3\n");
  const std::string bad_type = Config("bad_type.ini", "method = est\nparticles = three\n");
  const std::string bad_method = Config("bad_method.ini", "method = fastest\n");
  const std::string out_of_range = Config("out_of_range.ini", "method = mbest\nparticles = 0\n");
  const std::string rounds = Config("rounds.ini", "method = mbest\nrounds = 999\n");
  const std::string not_utf8 = Config("not_utf8.ini", "method = est\nscenario = p\xe9g\n");
  const std::string self = Config("self.ini", "method = est\n");
  testing::ExpectRefusals("rcap_plan_test", "config", {
      {plan + missing, 1, missing + ": cannot open config file"},
      {plan + malformed, 1, malformed + ": "},
      {plan + malformed, 1, "this line has no equals sign"},
      {plan + unknown, 1, unknown + ": "},
      {plan + unknown, 1, "particls"},
      {plan + bad_type, 1, bad_type + ": "},
      {plan + bad_type, 1, "particles"},
      {plan + bad_method, 1, "unknown method 'fastest'"},
      {plan + out_of_range, 2, out_of_range + ": field 'particles': --particles must be in [1, 10000]"},
      {plan + rounds, 2, rounds + ": field 'rounds': --rounds must be in [0, 255]"},
      // The same bad value on the command line is the command line's, not the file's.
      {plan + rounds + " --rounds 300", 2, "--rounds must be in [0, 255]"},
      {plan + not_utf8, 1, not_utf8},
      {kPlan + " --time-budget 0 --max-iterations 20 --config " + self + " --out " + self, 2,
       "is the same file as --config " + self + ": refusing to overwrite an input"},
  });
  // The config a refused run named is kept as it was.
  std::ifstream in(self);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "method = est\n");
}

// A good config is applied and recorded (its text in the plans file); the command line wins over it.
TEST(RcapPlanTest, AConfigIsAppliedAndRecordedAndTheCommandLineOverridesIt) {
  const std::string text = "# a study's planning settings\nmethod = est\nseed = 3\ntime-budget = 0\n"
                           "max-iterations = 300\nestimate = 0\nshorten = 0\nvalidation = 0\ntrajectories = 2\n";
  const std::string config = Config("good.ini", text);
  const std::string out = testing::TempPath("rcap_plan_test", "configured.h5");
  const ShellResult r = Shell(kPlan + " --config " + config + " --trajectories 1 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const PlanFile f = ReadPlanFile(out);
  EXPECT_EQ(f.header.config_text, text);
  EXPECT_EQ(f.header.method, "est");
  EXPECT_EQ(f.header.seed, 3u);
  EXPECT_EQ(f.header.max_iterations, 300);
  EXPECT_EQ(f.header.time_budget_s, 0.0);
  EXPECT_EQ(f.header.estimate_particles, 0);
  EXPECT_EQ(f.plans.size(), 1u) << "--trajectories 1 on the command line overrides the config's 2";
}

// N is the scenario's belief.particles (peg.ini: 20) unless --particles gives it; EST plans with one.
TEST(RcapPlanTest, TheParticleCountIsTheScenariosUnlessGiven) {
  const std::string plan = kPlan + " --time-budget 0 --max-iterations 1 --validation 0 --estimate 0 --shorten 0 ";
  const ParticleCountCase peg = {"mbest", "", 20};
  for (const ParticleCountCase& c : {peg, ParticleCountCase{"best", "--particles 4", 4}, ParticleCountCase{"est", "", 1}}) {
    const std::string out = testing::TempPath("rcap_plan_test", "particles_" + c.method + ".h5");
    const ShellResult r = Shell(plan + "--method " + c.method + " " + c.flags + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    const PlanFile f = ReadPlanFile(out);
    EXPECT_EQ(f.header.particles, c.n) << c.method;
    ASSERT_EQ(f.plans.size(), 1u);
    EXPECT_EQ(f.plans[0].particles.size(), static_cast<std::size_t>(c.n)) << c.method;
  }
}

// Without --max-iterations or --time-budget the search budget is the scenario's [budget] (peg.ini: 6000
// iterations, no wall time), recorded as resolved; each option overrides its own key.
TEST(RcapPlanTest, TheBudgetIsTheScenariosUnlessGiven) {
  const std::string plan = kPlan + " --method est --validation 0 --estimate 0 --shorten 0 ";
  struct Case {
    std::string flags;
    std::int64_t iterations;
    double time_s;
  };
  int i = 0;
  for (const Case& c : {Case{"", 6000, 0.0}, Case{"--time-budget 30", 6000, 30.0},
                        Case{"--time-budget 30 --max-iterations 0", 0, 30.0}, Case{"--max-iterations 400", 400, 0.0}}) {
    const std::string out = testing::TempPath("rcap_plan_test", "budget_" + std::to_string(i++) + ".h5");
    const ShellResult r = Shell(plan + c.flags + " --out " + out);
    ASSERT_EQ(r.code, 0) << c.flags << ": " << r.output;
    const PlanFile f = ReadPlanFile(out);
    EXPECT_EQ(f.header.max_iterations, c.iterations) << c.flags;
    EXPECT_EQ(f.header.time_budget_s, c.time_s) << c.flags;
    ASSERT_EQ(f.plans.size(), 1u);
    EXPECT_TRUE(f.plans[0].solved()) << c.flags;
    if (c.iterations > 0) {
      EXPECT_LE(f.plans[0].metrics.iterations, c.iterations) << c.flags;
    }
  }
  // The INI's own value, not a built-in one: a copy of peg.ini whose budget is 25 iterations.
  std::ifstream in(std::string(RCAP_TEST_DATA_DIR) + "/scenarios/peg/peg.ini");
  std::string ini((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_NE(ini.find("max_iterations = 6000"), std::string::npos);
  ini.replace(ini.find("max_iterations = 6000"), 21, "max_iterations = 25");
  ini.replace(ini.find("mjcf = peg.xml"), 14, "mjcf = " + std::string(RCAP_TEST_DATA_DIR) + "/scenarios/peg/peg.xml");
  const std::string scenario = Config("budget25.ini", ini);
  const std::string out = testing::TempPath("rcap_plan_test", "budget_ini.h5");
  const ShellResult r = Shell(plan + "--scenario " + scenario + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const PlanFile f = ReadPlanFile(out);
  EXPECT_EQ(f.header.max_iterations, 25);
  EXPECT_EQ(f.header.time_budget_s, 0.0);
  ASSERT_EQ(f.plans.size(), 1u);
  EXPECT_LE(f.plans[0].metrics.iterations, 25);
  // Both 0 in a --config file: refused, naming the file and the key.
  const std::string config = Config("no_budget.ini", "time-budget = 0\nmax-iterations = 0\n");
  const ShellResult none = Shell(plan + "--config " + config + " --out " + testing::TempPath("rcap_plan_test", "none.h5"));
  EXPECT_EQ(none.code, 2) << none.output;
  EXPECT_NE(none.output.find(config + ": field 'time-budget'"), std::string::npos) << none.output;
  EXPECT_FALSE(std::filesystem::exists(testing::TempPath("rcap_plan_test", "none.h5")));
}

TEST(RcapPlanTest, TheShorteningPassShowsProgress) {
  // The pass after a solved search replays candidates silently for minutes at large N: its start is
  // a milestone line, then throttled lines with the candidates replayed, their rate and an ETA.
  const std::string out = testing::TempPath("rcap_plan_test", "shortened.h5");
  const ShellResult r = Shell(kPlan + " --method est --seed 11 --time-budget 0 --max-iterations 3000 --estimate 0 "
                                      "--validation 0 --shorten 4 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const PlanFile f = ReadPlanFile(out);
  ASSERT_EQ(f.plans.size(), 1u);
  ASSERT_TRUE(f.plans[0].solved()) << r.output;
  EXPECT_GE(f.plans[0].metrics.shorten.checks, 1);
  EXPECT_NE(r.output.find("trajectory 1/1, shortening the plan: 1 of at most 4 candidates replayed ("), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace rcap
