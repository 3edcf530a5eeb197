// Sharded runs (rcap-plan --shard, rcap-evaluate --shard) merged by rcap-merge equal the unsharded
// run in every dataset, for any shard count and merge order; the merge refuses what is not one run.
#include "planner/io/merge.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "planner/io/h5.h"
#include "planner/io/outcome_file.h"
#include "planner/io/plan_file.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

using testing::FreshTempDir;
using testing::Shell;
using testing::ShellResult;

// EST on PEG, 5 trajectories of at most 60 iterations: some solved, some not, in seconds.
std::string PlanCommand(int seed = 3) {
  return std::string(RCAP_PLAN_EXE) + " --scenario peg --method est --trajectories 5 --seed " + std::to_string(seed) +
         " --time-budget 0 --max-iterations 60 --estimate 0 --validation 0 --shorten 0 --threads 1";
}
std::string EvaluateCommand(int block = 4) {
  return std::string(RCAP_EVALUATE_EXE) + " --executions 3 --seed 9 --include-unsolved --block " + std::to_string(block);
}
const std::string kPlan = PlanCommand();
const std::string kEvaluate = EvaluateCommand();

void RunOk(const std::string& command) {
  const ShellResult r = Shell(command);
  ASSERT_EQ(r.code, 0) << command << "\n" << r.output;
}

// reports/h5_compare.py: every dataset and attribute bitwise, wall times and provenance excepted.
void ExpectSameFiles(const std::string& a, const std::string& b) {
  const ShellResult r = Shell("/usr/bin/python3 " + std::string(RCAP_SOURCE_DIR) + "/reports/h5_compare.py " + a + " " + b);
  EXPECT_EQ(r.code, 0) << a << " vs " << b << "\n" << r.output;
}

std::string Merge(const std::string& out, std::vector<std::string> shards) {
  std::string command = std::string(RCAP_MERGE_EXE) + " --out " + out;
  for (const std::string& s : shards) command += " " + s;
  return command;
}

class MergeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = FreshTempDir("merge_test", ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  std::string dir_;
};

TEST_F(MergeTest, MergedPlanShardsEqualTheUnshardedRunForAnyCountAndOrder) {
  RunOk(kPlan + " --out " + dir_ + "/whole.h5");
  const PlanFile whole = ReadPlanFile(dir_ + "/whole.h5");
  ASSERT_EQ(whole.plans.size(), 5u);
  int solved = 0;
  for (const StoredPlan& p : whole.plans) solved += p.solved();
  EXPECT_GT(solved, 0) << "the check needs solved plans";
  for (int n : {1, 2, 3, 7}) {  // 7 > 5 trajectories: two shards are empty
    std::vector<std::string> shards;
    for (int i = 1; i <= n; ++i) {
      const std::string s = dir_ + "/p" + std::to_string(i) + "of" + std::to_string(n) + ".h5";
      RunOk(kPlan + " --shard " + std::to_string(i) + "/" + std::to_string(n) + " --out " + s);
      const PlanFile f = ReadPlanFile(s);
      EXPECT_EQ(f.header.shard, (Shard{i, n}));
      EXPECT_EQ(f.header.trajectories_total, 5);
      shards.push_back(s);
    }
    std::reverse(shards.begin(), shards.end());  // any order
    if (n == 7) std::rotate(shards.begin(), shards.begin() + 3, shards.end());
    const std::string merged = dir_ + "/merged" + std::to_string(n) + ".h5";
    RunOk(Merge(merged, shards));
    ExpectSameFiles(dir_ + "/whole.h5", merged);
    const PlanFile m = ReadPlanFile(merged);
    EXPECT_TRUE(m.header.shard.whole());
    ASSERT_EQ(m.plans.size(), 5u);
    for (std::size_t k = 0; k < 5; ++k) {
      EXPECT_EQ(m.plans[k].index, k);
      EXPECT_EQ(m.plans[k].metrics.iterations, whole.plans[k].metrics.iterations);
      EXPECT_EQ(m.plans[k].reference.points.size(), whole.plans[k].reference.points.size());
    }
  }
}

TEST_F(MergeTest, MergedOutcomeShardsEqualTheUnshardedRunAndAKilledShardResumes) {
  RunOk(kPlan + " --out " + dir_ + "/plans.h5");
  const std::string eval = kEvaluate + " --plans " + dir_ + "/plans.h5";
  const std::string eval_by_one = EvaluateCommand(1) + " --plans " + dir_ + "/plans.h5";
  RunOk(eval + " --out " + dir_ + "/whole.h5");
  const OutcomeTable whole = ReadOutcomeFile(dir_ + "/whole.h5");
  ASSERT_EQ(whole.header.total, 15);
  for (int n : {1, 2, 3, 7}) {
    std::vector<std::string> shards;
    std::int64_t rows = 0;
    for (int i = 1; i <= n; ++i) {
      const std::string s = dir_ + "/o" + std::to_string(i) + "of" + std::to_string(n) + ".h5";
      RunOk(eval + " --shard " + std::to_string(i) + "/" + std::to_string(n) + " --out " + s);
      const OutcomeTable t = ReadOutcomeFile(s);
      EXPECT_EQ(t.header.first_execution, rows);
      EXPECT_EQ(t.header.executions_total, 15);
      // Row r of a shard is execution first + r of the whole run.
      for (std::size_t r = 0; r < t.rows.size(); ++r) {
        const ExecutionOutcome& a = t.rows[r];
        const ExecutionOutcome& b = whole.rows[static_cast<std::size_t>(rows) + r];
        EXPECT_EQ(a.plan, b.plan);
        EXPECT_EQ(a.draw, b.draw);
        EXPECT_EQ(a.params.friction, b.params.friction);
        EXPECT_EQ(a.goal_distance_m, b.goal_distance_m);
      }
      rows += t.header.total;
      shards.push_back(s);
    }
    EXPECT_EQ(rows, 15);
    std::reverse(shards.begin(), shards.end());
    const std::string merged = dir_ + "/merged" + std::to_string(n) + ".h5";
    RunOk(Merge(merged, shards));
    ExpectSameFiles(dir_ + "/whole.h5", merged);
    EXPECT_EQ(ReadOutcomeFile(merged).header.total, 15);
  }
  // Shard 2/3 killed after 2 of its 5 executions (--stop-after leaves OUT.tmp), then resumed: the
  // same file as the uninterrupted shard.
  const std::string cut = dir_ + "/cut.h5";
  RunOk(eval_by_one + " --shard 2/3 --stop-after 2 --out " + cut);
  ASSERT_TRUE(std::filesystem::exists(cut + ".tmp"));
  ASSERT_FALSE(std::filesystem::exists(cut));
  const ShellResult other = Shell(eval_by_one + " --shard 1/3 --resume --out " + cut);
  EXPECT_NE(other.code, 0) << "resuming with another shard must be refused";
  EXPECT_NE(other.output.find("shard_index"), std::string::npos) << other.output;
  RunOk(eval_by_one + " --shard 2/3 --resume --out " + cut);
  ExpectSameFiles(dir_ + "/o2of3.h5", cut);
}

TEST_F(MergeTest, RefusesWhatIsNotOneCompleteRunNamingTheFile) {
  const std::string p1 = dir_ + "/p1.h5", p2 = dir_ + "/p2.h5", p3 = dir_ + "/p3.h5";
  RunOk(kPlan + " --shard 1/3 --out " + p1);
  RunOk(kPlan + " --shard 2/3 --out " + p2);
  RunOk(kPlan + " --shard 3/3 --out " + p3);
  const std::string seed = dir_ + "/seed.h5", halves = dir_ + "/half.h5";
  RunOk(PlanCommand(4) + " --shard 3/3 --out " + seed);
  RunOk(kPlan + " --shard 2/2 --out " + halves);
  RunOk(kPlan + " --out " + dir_ + "/plans.h5");
  const std::string o1 = dir_ + "/o1.h5";
  RunOk(kEvaluate + " --plans " + dir_ + "/plans.h5 --shard 1/2 --out " + o1);
  struct Case {
    std::vector<std::string> shards;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{p1, p2}, "shard 3/3 of the run of " + p1 + " is missing"},
      {{p1, p2, p2}, p2 + ": shard 2/3 is given twice"},
      {{p1, p2, seed}, seed + ": not a shard of the same run: its 'seed' differs from that of " + p1},
      {{p1, p2, halves}, halves + ": not a shard of the same run: it is shard 2/2, " + p1 + " is shard 1/3"},
      {{p1, p2, o1}, o1 + ": a rcap-outcomes file, but " + p1 + " is a rcap-plans file"},
      {{p1, p2, dir_ + "/none.h5"}, dir_ + "/none.h5"},
  };
  for (const Case& c : cases) {
    const std::string out = dir_ + "/merged.h5";
    const ShellResult r = Shell(Merge(out, c.shards));
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << "expected: " << c.message << "\ngot: " << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.message;
    EXPECT_FALSE(std::filesystem::exists(out + ".tmp")) << c.message;
  }
  // Outcomes of another plans file: its plans hash differs.
  RunOk(PlanCommand(5) + " --out " + dir_ + "/other_plans.h5");
  const std::string foreign = dir_ + "/foreign.h5";
  RunOk(kEvaluate + " --plans " + dir_ + "/other_plans.h5 --shard 2/2 --out " + foreign);
  const ShellResult r = Shell(Merge(dir_ + "/merged.h5", {o1, foreign}));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.output.find(foreign + ": not a shard of the same run: its 'plans_hash_fnv1a64' differs"),
            std::string::npos)
      << r.output;
  // Shards whose goal-held executions ended otherwise (one ended at the insertion, one held to the
  // plan's end) are not one run.
  const std::string o2 = dir_ + "/o2.h5", ended = dir_ + "/ended.h5";
  RunOk(kEvaluate + " --plans " + dir_ + "/plans.h5 --shard 2/2 --out " + o2);
  std::filesystem::copy_file(o2, ended);
  // peg.ini's executions end at the insertion, and both files say so.
  EXPECT_EQ(ReadPlanFile(dir_ + "/plans.h5").header.ends_at_insertion, 1);
  EXPECT_EQ(ReadOutcomeHeader(o1).ends_at_insertion, 1);
  for (const std::string& path : {o1, ended}) h5::OpenFile(path, true).SetAttr("execution", std::string("goal-held"));
  h5::OpenFile(o1, true).SetAttr("execution_ends_at_insertion", std::int64_t{1});
  h5::OpenFile(ended, true).SetAttr("execution_ends_at_insertion", std::int64_t{0});
  const ShellResult how = Shell(Merge(dir_ + "/merged.h5", {o1, ended}));
  EXPECT_EQ(how.code, 1) << how.output;
  EXPECT_NE(how.output.find(ended + ": not a shard of the same run: its 'execution_ends_at_insertion' differs"),
            std::string::npos)
      << how.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/merged.h5"));
  // The output may not be one of the shards.
  const ShellResult self = Shell(Merge(p1, {p1, p2, p3}));
  EXPECT_EQ(self.code, 2) << self.output;
  // A bad shard spec is a usage error naming the option.
  const ShellResult spec = Shell(kPlan + " --shard 4/3 --out " + dir_ + "/x.h5");
  EXPECT_EQ(spec.code, 2) << spec.output;
  EXPECT_NE(spec.output.find("--shard"), std::string::npos) << spec.output;
}

}  // namespace
}  // namespace rcap
