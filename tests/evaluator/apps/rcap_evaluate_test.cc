// rcap-evaluate: resume equals a clean run, pandas reads its output, named conditions, bad inputs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <gtest/gtest.h>

#include "planner/base/hash.h"
#include "planner/io/h5.h"
#include "planner/io/outcome_file.h"
#include "planner/io/plan_file.h"
#include "planner/sim/model_source.h"
#include "tests/support/peg_fixture.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;

using testing::Shell;
using testing::ShellResult;

std::string Temp(const std::string& name) { return testing::TempPath("rcap_evaluate_test", name); }

class EvaluateCliTest : public testing::MujocoTest {
 protected:
  // Each test makes its own plans file: ctest runs tests as parallel processes. Open loop (peg.ini
  // holds at the goal by default), so that goal-held replays of the same plans differ from them.
  static std::string Plans(const std::string& name) {
    const std::string path = Temp("plans_" + name + ".h5");
    fs::remove(path);
    const ShellResult r = Shell(std::string(RCAP_PLAN_EXE) + " --method mbest --particles 3 --seed 8 " +
                                "--draw-scale log-uniform --validation 0 --estimate 0 --shorten 0 --time-budget 0 "
                                "--max-iterations 2500 --execution open-loop --out " + path);
    EXPECT_EQ(r.code, 0) << r.output;
    return path;
  }
  static std::string Evaluate(const std::string& args) { return std::string(RCAP_EVALUATE_EXE) + " " + args; }
};

TEST_F(EvaluateCliTest, ResumeAfterAnInterruptionEqualsACleanRun) {
  const std::string plans = Plans("resume");
  const std::string clean = Temp("clean.h5"), resumed = Temp("resumed.h5");
  fs::remove(clean);
  fs::remove(resumed);
  fs::remove(resumed + ".tmp");
  const std::string common = "--plans " + plans + " --vary friction --executions 23 --seed 3 --block 5 ";
  ShellResult r = Shell(Evaluate(common + "--out " + clean));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("[rcap-evaluate] peg mbest: "), std::string::npos) << r.output;
  r = Shell(Evaluate(common + "--stop-after 12 --out " + resumed));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_FALSE(fs::exists(resumed));
  EXPECT_TRUE(fs::exists(resumed + ".tmp"));
  // A resume with different inputs is refused, naming what differs.
  r = Shell(Evaluate("--plans " + plans + " --vary friction --executions 23 --seed 4 --block 5 --resume --out " + resumed));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("cannot resume: 'seed' differs"), std::string::npos) << r.output;
  r = Shell(Evaluate(common + "--resume --out " + resumed));
  ASSERT_EQ(r.code, 0) << r.output;

  const OutcomeTable a = ReadOutcomeFile(clean), b = ReadOutcomeFile(resumed);
  ASSERT_EQ(a.rows.size(), 23u);
  ASSERT_EQ(b.rows.size(), a.rows.size());
  for (size_t i = 0; i < a.rows.size(); ++i) {
    EXPECT_EQ(a.rows[i].draw, b.rows[i].draw);
    EXPECT_EQ(a.rows[i].goal_distance_m, b.rows[i].goal_distance_m) << i;
    EXPECT_EQ(a.rows[i].params.friction, b.rows[i].params.friction);
    EXPECT_EQ(a.rows[i].failure, b.rows[i].failure);
  }
  EXPECT_EQ(a.header.plans_hash, FileHash(plans));
  EXPECT_EQ(a.header.vary, "friction");
  EXPECT_EQ(a.header.execution, "open-loop") << "plans made for open-loop execution replay open loop";

  // --execution goal-held replays the same plans held at the goal and says so in the file; the
  // recorded scenario INI stays the plans' own.
  const std::string held = Temp("held.h5");
  fs::remove(held);
  r = Shell(Evaluate("--plans " + plans + " --vary friction --executions 23 --seed 3 --execution goal-held --out " + held));
  ASSERT_EQ(r.code, 0) << r.output;
  const OutcomeTable g = ReadOutcomeFile(held);
  EXPECT_EQ(g.header.execution, "goal-held");
  EXPECT_EQ(g.header.provenance.scenario_ini, a.header.provenance.scenario_ini);
  ASSERT_EQ(g.rows.size(), a.rows.size());
  int same_until_goal = 0;
  for (size_t i = 0; i < a.rows.size(); ++i) {
    // Identical up to the first goal contact, so the first goal time is the same; held, no execution
    // that reached the goal can end out of it unless the hold itself fails.
    if (std::isnan(a.rows[i].first_goal_time_s)) {
      EXPECT_TRUE(std::isnan(g.rows[i].first_goal_time_s)) << i;
      EXPECT_EQ(g.rows[i].goal_distance_m, a.rows[i].goal_distance_m) << i;
    } else {
      EXPECT_EQ(g.rows[i].first_goal_time_s, a.rows[i].first_goal_time_s) << i;
      ++same_until_goal;
    }
  }
  EXPECT_GT(same_until_goal, 0);

  // Plans made for goal-held execution (peg.ini's default) say so, and are replayed so unless asked
  // otherwise.
  const std::string held_plans = Temp("plans_held.h5"), default_held = Temp("default_held.h5"),
                    forced_open = Temp("forced_open.h5");
  for (const std::string& p : {held_plans, default_held, forced_open}) fs::remove(p);
  r = Shell(std::string(RCAP_PLAN_EXE) + " --method est --seed 8 --validation 0 --estimate 0 --shorten 0 "
            "--time-budget 0 --max-iterations 300 --out " + held_plans);
  ASSERT_EQ(r.code, 0) << r.output;
  const PlanFile made_held = ReadPlanFile(held_plans);
  EXPECT_EQ(made_held.header.execution, "goal-held");
  EXPECT_EQ(ReadPlanFile(plans).header.execution, "open-loop");
  EXPECT_EQ(made_held.header.provenance.scenario_ini, ReadPlanFile(plans).header.provenance.scenario_ini);
  r = Shell(Evaluate("--plans " + held_plans + " --include-unsolved --executions 3 --out " + default_held));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(ReadOutcomeHeader(default_held).execution, "goal-held");
  r = Shell(Evaluate("--plans " + held_plans + " --include-unsolved --executions 3 --execution open-loop --out " +
                     forced_open));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(ReadOutcomeHeader(forced_open).execution, "open-loop");

  // h5py and pandas read it without custom code.
  const ShellResult py = Shell(
      "/usr/bin/python3 -c \"import h5py, pandas as pd; f = h5py.File('" + clean +
      "', 'r'); df = pd.DataFrame({k: f['outcomes'][k][:] for k in f['outcomes']}); "
      "print(len(df), int(df['success'].sum()), f.attrs['format'].decode())\"");
  ASSERT_EQ(py.code, 0) << py.output;
  int successes = 0;
  for (const ExecutionOutcome& o : a.rows) successes += o.success;
  EXPECT_EQ(py.output, "23 " + std::to_string(successes) + " rcap-outcomes\n");

  // Its success curve: every execution lands in one of the bins, the counts add up.
  const std::string curve = Temp("curve.csv");
  const ShellResult c = Shell(std::string(RCAP_STATS_EXE) + " curve --param friction --bins 4 --bootstrap 50 --out " +
                              curve + " " + clean);
  ASSERT_EQ(c.code, 0) << c.output;
  std::ifstream in(curve);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("# binned success rate over friction", 0), 0u) << line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("label,bin,left,right,count,successes,rate", 0), 0u) << line;
  int rows = 0, count = 0, succ = 0;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string f[6];
    for (std::string& x : f) std::getline(fields, x, ',');
    EXPECT_EQ(f[0], "mbest_N3");
    count += std::stoi(f[4]);
    succ += std::stoi(f[5]);
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  EXPECT_EQ(count, 23);
  EXPECT_EQ(succ, successes);

  // The regression gate on real files: a run against itself passes; a key the current run lacks fails.
  const ShellResult same = Shell(std::string(RCAP_STATS_EXE) + " gate --baseline " + clean + " --current " + resumed);
  EXPECT_EQ(same.code, 0) << same.output;
  EXPECT_NE(same.output.find("peg/mbest_N3"), std::string::npos) << same.output;
  EXPECT_NE(same.output.find("gate: passed"), std::string::npos) << same.output;
  // The counts it writes serve as a committed baseline: the same run passes against them.
  const std::string counts = Temp("counts.csv");
  fs::remove(counts);
  const ShellResult wrote = Shell(std::string(RCAP_STATS_EXE) + " gate --baseline " + clean + " --current " + clean +
                                  " --write-counts " + counts);
  ASSERT_EQ(wrote.code, 0) << wrote.output;
  std::ifstream counts_in(counts);
  const std::string counts_text((std::istreambuf_iterator<char>(counts_in)), std::istreambuf_iterator<char>());
  EXPECT_NE(counts_text.find("peg/mbest_N3," + std::to_string(successes) + ",23\n"), std::string::npos) << counts_text;
  const ShellResult from_csv = Shell(std::string(RCAP_STATS_EXE) + " gate --baseline " + counts + " --current " + resumed);
  EXPECT_EQ(from_csv.code, 0) << from_csv.output;
  const ShellResult bad = Shell(std::string(RCAP_STATS_EXE) + " gate --baseline " + clean + " --current " + Temp("missing.h5"));
  EXPECT_EQ(bad.code, 1) << bad.output;

  // A real drop: the same outcomes against a baseline where every execution succeeded exit 4.
  ASSERT_LT(successes, 23) << "the drop below needs a failed execution";
  const std::string perfect = Temp("perfect.csv"), other = Temp("other_key.csv"), header = Temp("header_only.csv");
  std::ofstream(perfect) << "key,successes,trials\npeg/mbest_N3,1000,1000\n";
  const ShellResult drop = Shell(std::string(RCAP_STATS_EXE) + " gate --baseline " + perfect + " --current " + clean);
  EXPECT_EQ(drop.code, 4) << drop.output;
  EXPECT_NE(drop.output.find("REGRESSION peg/mbest_N3: 1000/1000 100.0% -> " + std::to_string(successes) + "/23"),
            std::string::npos) << drop.output;
  // A key the current run lacks: exit 4, named as missing (the current file exists and is read).
  std::ofstream(other) << "key,successes,trials\npeg/mbest_N3,1,23\ngear/best_N5,10,20\n";
  const ShellResult lacks = Shell(std::string(RCAP_STATS_EXE) + " gate --baseline " + other + " --current " + clean);
  EXPECT_EQ(lacks.code, 4) << lacks.output;
  EXPECT_NE(lacks.output.find("REGRESSION gear/best_N5: missing from the current run"), std::string::npos) << lacks.output;
  EXPECT_EQ(lacks.output.find("REGRESSION peg/mbest_N3"), std::string::npos) << lacks.output;
  // A baseline with a header only checks nothing: an error naming it, not "passed".
  std::ofstream(header) << "key,successes,trials\n";
  const ShellResult empty = Shell(std::string(RCAP_STATS_EXE) + " gate --baseline " + header + " --current " + clean);
  EXPECT_EQ(empty.code, 1) << empty.output;
  EXPECT_NE(empty.output.find("baseline " + header + " holds no executions"), std::string::npos) << empty.output;
  EXPECT_EQ(empty.output.find("passed"), std::string::npos) << empty.output;

  // make robustness-gate (the last step of make robustness-benchmark) carries exit 4 through its pipe
  // to tee: the make fails, gate.txt names the regression; against the counts it wrote, it passes.
  const fs::path bench = fs::path(Temp("benchmark"));
  fs::create_directories(bench);
  fs::copy_file(clean, bench / "outcomes_mbest.h5", fs::copy_options::overwrite_existing);
  const std::string build = fs::path(RCAP_STATS_EXE).parent_path().parent_path().string();
  const std::string make = "make --no-print-directory -C " + std::string(RCAP_SOURCE_DIR) + " robustness-gate BUILD=" +
                           build + " BENCHMARK_OUT=" + bench.string() + " BASELINE=";
  const ShellResult gate_fails = Shell(make + perfect);
  EXPECT_NE(gate_fails.code, 0) << gate_fails.output;
  std::ifstream gate_txt(bench / "gate.txt");
  const std::string gate_text((std::istreambuf_iterator<char>(gate_txt)), std::istreambuf_iterator<char>());
  EXPECT_NE(gate_text.find("REGRESSION peg/mbest_N3"), std::string::npos) << gate_text;
  const ShellResult gate_passes = Shell(make + counts);
  EXPECT_EQ(gate_passes.code, 0) << gate_passes.output;
  EXPECT_NE(gate_passes.output.find("gate: passed"), std::string::npos) << gate_passes.output;
}

// Runs `python_body` with h5py on an interrupted run's .tmp (f: the file, g: its outcomes group), to
// fake what a kill in the middle of a block, or damage, leaves behind.
ShellResult EditTmp(const std::string& tmp, const std::string& python_body) {
  const std::string script = Temp("edit_tmp.py");
  std::ofstream(script) << "import sys, h5py\nf = h5py.File(sys.argv[1], 'r+')\ng = f['outcomes']\n"
                        << python_body << "\nf.close()\n";
  return Shell("/usr/bin/python3 " + script + " " + tmp);
}

TEST_F(EvaluateCliTest, ResumeSimulatesOnlyTheRemainingExecutionsAndCutsAHalfWrittenBlock) {
  const std::string plans = Plans("resume_blocks");
  const std::string clean = Temp("rb_clean.h5");
  fs::remove(clean);
  const std::string common = "--plans " + plans + " --vary friction --executions 23 --seed 5 --block 5 ";
  ShellResult r = Shell(Evaluate(common + "--out " + clean));
  ASSERT_EQ(r.code, 0) << r.output;
  const OutcomeTable a = ReadOutcomeFile(clean);
  auto expect_equal_to_clean = [&](const std::string& path) {
    const OutcomeTable b = ReadOutcomeFile(path);
    ASSERT_EQ(b.rows.size(), a.rows.size()) << path;
    for (size_t i = 0; i < a.rows.size(); ++i) {
      EXPECT_EQ(a.rows[i].draw, b.rows[i].draw) << path << " row " << i;
      EXPECT_EQ(a.rows[i].goal_distance_m, b.rows[i].goal_distance_m) << path << " row " << i;
      EXPECT_EQ(a.rows[i].params.friction, b.rows[i].params.friction) << path << " row " << i;
      EXPECT_EQ(a.rows[i].steps, b.rows[i].steps) << path << " row " << i;
      EXPECT_EQ(a.rows[i].failure, b.rows[i].failure) << path << " row " << i;
    }
  };
  EXPECT_NE(r.output.find("rcap-evaluate: 23 executions,"), std::string::npos) << r.output;

  // A plain resume simulates the 11 executions after the 12 that were kept, not all 23.
  const std::string plain = Temp("rb_plain.h5");
  fs::remove(plain);
  fs::remove(plain + ".tmp");
  ASSERT_EQ(Shell(Evaluate(common + "--stop-after 12 --out " + plain)).code, 0);
  r = Shell(Evaluate(common + "--resume --out " + plain));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("rcap-evaluate: 11 executions,"), std::string::npos) << r.output;
  expect_equal_to_clean(plain);

  // Killed while a block was being written: the columns hold rows past 'completed' (some columns
  // longer than others). The resume cuts them back and continues from the last complete block.
  const std::string half = Temp("rb_half.h5");
  fs::remove(half);
  fs::remove(half + ".tmp");
  ASSERT_EQ(Shell(Evaluate(common + "--stop-after 10 --out " + half)).code, 0);
  const ShellResult grow = EditTmp(half + ".tmp",
                                   "names = list(g.keys())\n"
                                   "for i, n in enumerate(names):\n"
                                   "    extra = 3 if i < len(names) // 2 else 1\n"
                                   "    g[n].resize((g[n].shape[0] + extra,))\n"
                                   "    g[n][-extra:] = 7\n"
                                   "print(f.attrs['completed'], g['success'].shape[0])");
  ASSERT_EQ(grow.code, 0) << grow.output;
  EXPECT_EQ(grow.output.substr(0, 3), "10 ") << grow.output;  // 10 completed, more rows on disk
  r = Shell(Evaluate(common + "--resume --out " + half));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("rcap-evaluate: 13 executions,"), std::string::npos) << r.output;
  expect_equal_to_clean(half);

  // A column shorter than the completed executions is damage, not an interruption: refused, naming
  // the column, and the .tmp is left as it was.
  const std::string damaged = Temp("rb_damaged.h5");
  fs::remove(damaged);
  fs::remove(damaged + ".tmp");
  ASSERT_EQ(Shell(Evaluate(common + "--stop-after 10 --out " + damaged)).code, 0);
  ASSERT_EQ(EditTmp(damaged + ".tmp", "g['goal_distance_m'].resize((7,))").code, 0);
  r = Shell(Evaluate(common + "--resume --out " + damaged));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("cannot resume: column 'goal_distance_m' holds 7 rows, fewer than the 10 completed"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find(damaged + ".tmp"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(damaged));
}

TEST_F(EvaluateCliTest, NamedConditionsGiveATableOneI) {
  const std::string plans = Plans("conditions");
  const std::string out = Temp("conditions.h5"), table = Temp("table.md"), csv = Temp("table.csv");
  fs::remove(out);
  const std::string materials = std::string(RCAP_TEST_DATA_DIR) + "/conditions/peg_materials.csv";
  ShellResult r = Shell(Evaluate("--plans " + plans + " --conditions " + materials + " --executions 5 --out " + out));
  ASSERT_EQ(r.code, 0) << r.output;
  const OutcomeTable t = ReadOutcomeFile(out);
  ASSERT_EQ(t.rows.size(), 20u);  // one plan, 4 conditions x 5
  EXPECT_EQ(t.header.vary, "none");
  EXPECT_EQ(t.header.executions_per_condition, 5);
  EXPECT_EQ(t.header.executions_per_plan, 20);
  const double frictions[] = {0.1, 0.5, 0.8, 2.0};
  int successes[4] = {0, 0, 0, 0};
  for (const ExecutionOutcome& o : t.rows) {
    ASSERT_GE(o.condition, 0);
    ASSERT_LT(o.condition, 4);
    EXPECT_EQ(o.params.friction, frictions[o.condition]);
    successes[o.condition] += o.success;
  }
  // Table I from the file: a row per material with its counts, and the pooled row.
  r = Shell(std::string(RCAP_STATS_EXE) + " table --out " + table + " --csv " + csv + " " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream md(table);
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  const char* names[] = {"lubricated_plastic", "plastic", "paper", "sandpaper"};
  for (int c = 0; c < 4; ++c) {
    const std::string count = std::to_string(successes[c]) + "/5";
    EXPECT_NE(text.find("| " + std::string(names[c]) + " | " + (c == 3 ? "2" : c == 0 ? "0.1" : c == 1 ? "0.5" : "0.8") +
                        " | " + count), std::string::npos) << text;
  }
  const int total = successes[0] + successes[1] + successes[2] + successes[3];
  EXPECT_NE(text.find("| **all** |  | " + std::to_string(total) + "/20"), std::string::npos) << text;
  EXPECT_TRUE(fs::exists(csv));
  // A file evaluated without conditions cannot make the table; nor can --vary friction be combined.
  const std::string plain = Temp("no_conditions.h5");
  fs::remove(plain);
  ASSERT_EQ(Shell(Evaluate("--plans " + plans + " --executions 2 --out " + plain)).code, 0);
  r = Shell(std::string(RCAP_STATS_EXE) + " table " + plain);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("not evaluated under named conditions"), std::string::npos) << r.output;
  r = Shell(Evaluate("--plans " + plans + " --conditions " + materials + " --vary friction --out " + Temp("x.h5")));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--conditions fixes the friction"), std::string::npos) << r.output;
}

// The cycle-time line: open loop, every successful execution runs the whole plan and its settle
// hold; goal-held (goal.end_when_held), executions end at their confirmed insertion, sooner.
double CycleMedian(const std::string& output) {
  const std::size_t at = output.find("successful executions (until each ended: ");  // this run's
  EXPECT_NE(at, std::string::npos) << output;
  if (at == std::string::npos) return NAN;
  const std::size_t m = output.find("median ", at);
  return std::stod(output.substr(m + 7));
}

TEST_F(EvaluateCliTest, CycleTimeIsTheWholePlanOpenLoopAndEndsAtTheInsertionGoalHeld) {
  const std::string plans = Plans("cycle");
  const PlanFile file = ReadPlanFile(plans);
  ASSERT_EQ(file.plans.size(), 1u);
  ASSERT_TRUE(file.plans[0].solved());
  const double settle = LoadScenario("peg").config().goal.settle_time_s;
  const double whole = file.plans[0].reference.duration_s() + settle;
  const std::string open = Temp("cycle_open.h5"), held = Temp("cycle_held.h5");
  fs::remove(open);
  fs::remove(held);
  const std::string common = "--plans " + plans + " --vary friction --executions 16 --seed 5 ";
  ShellResult r = Shell(Evaluate(common + "--out " + open));  // as planned: open loop
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("(until each ended: the whole plan and its settle hold)"), std::string::npos) << r.output;
  EXPECT_NEAR(CycleMedian(r.output), whole, 0.051) << r.output;
  r = Shell(Evaluate(common + "--execution goal-held --out " + held));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("(until each ended: at the confirmed insertion)"), std::string::npos) << r.output;
  const double median = CycleMedian(r.output);
  // At least the insertion plus the settle hold of the median success, and less than the whole plan.
  const OutcomeTable t = ReadOutcomeFile(held);
  std::vector<double> inserted;
  for (const ExecutionOutcome& o : t.rows) {
    if (o.success) inserted.push_back(o.first_goal_time_s + settle);
  }
  ASSERT_GE(inserted.size(), 4u) << "the check needs successful executions";
  std::sort(inserted.begin(), inserted.end());
  EXPECT_GE(median + 0.051, inserted[(inserted.size() - 1) / 2]) << r.output;
  EXPECT_LT(median, whole - 1.0) << r.output;
  // The outcomes say how the executions ended.
  EXPECT_EQ(ReadOutcomeFile(open).header.ends_at_insertion, 0);
  EXPECT_EQ(t.header.ends_at_insertion, 1);
  EXPECT_EQ(file.header.ends_at_insertion, 0);  // planned open loop
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
  // Goal-held plans whose executions were held to the plan's end (goal.end_when_held = false) are
  // replayed as the scenario says today, with a warning naming the file.
  const std::string old_plans = Temp("cycle_old_goal_held_plans.h5"), replayed = Temp("cycle_old.h5");
  // Replays old_plans as the scenario says today, expecting the warning `why` then "; replaying them
  // with executions that end at the confirmed insertion (goal.end_when_held = true)".
  auto replay_warning = [&](const std::string& why) {
    fs::remove(replayed);
    const ShellResult e =
        Shell(Evaluate("--plans " + old_plans + " --vary friction --executions 16 --seed 5 --out " + replayed));
    ASSERT_EQ(e.code, 0) << e.output;
    EXPECT_NE(e.output.find("rcap-evaluate: warning: " + old_plans + " " + why + "; replaying them with executions "
                            "that end at the confirmed insertion (goal.end_when_held = true)"),
              std::string::npos) << e.output;
  };
  fs::copy_file(plans, old_plans, fs::copy_options::overwrite_existing);
  h5::OpenFile(old_plans, /*writable=*/true).SetAttr("execution", std::string("goal-held"));
  ASSERT_EQ(ReadPlanFile(old_plans).header.ends_at_insertion, 0);
  replay_warning("was planned with goal-held executions held to the plan's end");
  const OutcomeTable again = ReadOutcomeFile(replayed);
  EXPECT_EQ(again.header.ends_at_insertion, 1);
  ASSERT_EQ(again.rows.size(), t.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) EXPECT_EQ(again.rows[i].success, t.rows[i].success) << i;
  // A goal-held plans file written before the attribute does not say how its executions ended.
  h5::OpenFile(old_plans, /*writable=*/true).RemoveAttr("execution_ends_at_insertion");
  ASSERT_EQ(ReadPlanFile(old_plans).header.ends_at_insertion, -1);
  replay_warning("does not record how its goal-held executions ended (a file written before 2026-12-22)");
  EXPECT_EQ(ReadOutcomeFile(replayed).header.ends_at_insertion, 1);
}

// Replaying plans on geometry they were not made for is refused, naming both fingerprints and the
// file, and nothing is written; --allow-model-mismatch replays them anyway (recording both). A plans
// file from before the fingerprint is replayed with a warning.
TEST_F(EvaluateCliTest, PlansMadeOnAnotherModelAreRefused) {
  const std::string dir = testing::FreshTempDir("rcap_evaluate_test", "model_mismatch");
  fs::create_directories(dir + "/scenarios");
  fs::copy(std::string(RCAP_TEST_DATA_DIR) + "/scenarios/peg", dir + "/scenarios/peg", fs::copy_options::recursive);
  fs::copy(std::string(RCAP_TEST_DATA_DIR) + "/robots", dir + "/robots", fs::copy_options::recursive);
  const std::string scenario = dir + "/scenarios/peg", plans = dir + "/plans.h5";
  ShellResult r = Shell(std::string(RCAP_PLAN_EXE) + " --scenario " + scenario + " --method est --seed 3 " +
                        "--time-budget 0 --max-iterations 2000 --out " + plans);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string made = ScenarioModelSource(LoadScenario(scenario)).fingerprint;
  const std::string args = "--plans " + plans + " --scenario " + scenario + " --executions 2 --out ";

  // The same model: replayed, and the outcomes record its fingerprint (and the plans file's).
  const std::string same = dir + "/same.h5";
  r = Shell(Evaluate(args + same));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
  const OutcomeTable t = ReadOutcomeFile(same);
  EXPECT_EQ(t.header.provenance.model.fingerprint, made);
  EXPECT_EQ(t.header.plans_model_fingerprint, made);
  ASSERT_FALSE(t.header.provenance.model.files.empty());
  EXPECT_EQ(t.header.provenance.model.files[0].path, "peg.xml");

  // One number of the fixture changed: refused, naming the file, both fingerprints and the MJCF file.
  std::string xml;
  {
    std::ifstream in(scenario + "/peg.xml");
    xml.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string from = "pos=\" 0.02025 0 -0.015\"";
  ASSERT_NE(xml.find(from), std::string::npos);
  xml.replace(xml.find(from), from.size(), "pos=\" 0.0203 0 -0.015\"");
  std::ofstream(scenario + "/peg.xml") << xml;
  const std::string now = ScenarioModelSource(LoadScenario(scenario)).fingerprint;
  ASSERT_NE(now, made);
  const std::string refused = dir + "/refused.h5";
  r = Shell(Evaluate(args + refused));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("rcap-evaluate: error: " + plans + ": the plans were made on a different model of scenario "
                          "'peg': model fingerprint " + made + " in the plans file, " + now + " of " + scenario +
                          "/peg.xml (changed MJCF: peg.xml)"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--allow-model-mismatch"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(refused));
  EXPECT_FALSE(fs::exists(refused + ".tmp"));

  // Asked for: replayed with a warning; the outcomes record both fingerprints.
  const std::string allowed = dir + "/allowed.h5";
  r = Shell(Evaluate(args + allowed + " --allow-model-mismatch"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("rcap-evaluate: warning: " + plans + ": the plans were made on a different model"),
            std::string::npos) << r.output;
  const OutcomeTable u = ReadOutcomeFile(allowed);
  EXPECT_EQ(u.header.provenance.model.fingerprint, now);
  EXPECT_EQ(u.header.plans_model_fingerprint, made);

  // A plans file from before the fingerprint (format version 2): replayed, with a warning that names it.
  const std::string old = dir + "/plans_v2.h5";
  fs::copy_file(plans, old);
  {
    const h5::Node f = h5::OpenFile(old, /*writable=*/true);
    ASSERT_GE(H5Adelete(f.id(), "model_fingerprint_fnv1a64"), 0);
    ASSERT_GE(H5Ldelete(f.id(), "mjcf", H5P_DEFAULT), 0);
    f.SetAttr("format_version", std::int64_t{2});
  }
  const std::string unchecked = dir + "/unchecked.h5";
  r = Shell(Evaluate("--plans " + old + " --scenario " + scenario + " --executions 2 --out " + unchecked));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("rcap-evaluate: warning: " + old + " records no model fingerprint (plans format version 2)"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find(now), std::string::npos) << r.output;
  const OutcomeTable v = ReadOutcomeFile(unchecked);
  EXPECT_EQ(v.header.plans_model_fingerprint, "");
  EXPECT_EQ(v.header.provenance.model.fingerprint, now);
}

TEST_F(EvaluateCliTest, BadInputsFailCleanly) {
  const std::string out = Temp("never.h5");
  fs::remove(out);
  ShellResult r = Shell(Evaluate("--plans " + Temp("missing.h5") + " --out " + out));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("missing.h5: cannot open file"), std::string::npos) << r.output;
  const std::string plans = Plans("bad_inputs");
  r = Shell(Evaluate("--plans " + plans + " --vary stiffness --out " + out));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("rigid part"), std::string::npos) << r.output;
  r = Shell(Evaluate("--plans " + plans + " --executions 0 --out " + out));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".tmp"));
}

}  // namespace
}  // namespace rcap
