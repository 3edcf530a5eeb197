// Runs the built rcap-stats executable and checks its numbers and exit codes.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "planner/base/model_params.h"
#include "planner/io/outcome_file.h"
#include "tests/planner/io/sample_provenance.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

CliResult RunStats(const std::string& args) {
  const std::string cmd = std::string(RCAP_STATS_EXE) + " " + args + " 2>&1";
  CliResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[512];
  while (std::fgets(buf, sizeof(buf), pipe) != nullptr) r.output += buf;
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// The line of `text` containing `label`.
std::string LineWith(const std::string& text, const std::string& label) {
  const std::size_t at = text.find(label);
  if (at == std::string::npos) return "";
  const std::size_t begin = text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
  return text.substr(begin, text.find('\n', at) - begin);
}

// The number printed after `key` on the line containing `label`; NaN if absent.
double NumberAfter(const std::string& text, const std::string& label, const std::string& key) {
  const std::string line = LineWith(text, label);
  const std::size_t at = line.find(key);
  if (at == std::string::npos) return std::nan("");
  return std::strtod(line.c_str() + at + key.size(), nullptr);
}

void ExpectRelNear(double actual, double expected, double rel, const std::string& what) {
  EXPECT_NEAR(actual, expected, rel * std::fabs(expected)) << what;
}

TEST(StatsCliTest, FisherPrintsTableRatesAndAllPValues) {
  const CliResult r = RunStats("fisher 23/30 29/30");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string& out = r.output;
  // The table rows: successes, failures, trials, rate, Wilson interval.
  const std::string row_a = LineWith(out, "  A ");
  EXPECT_NE(row_a.find("23         7        30  0.766667  [0.590717, 0.882076]"), std::string::npos)
      << out;
  const std::string row_b = LineWith(out, "  B ");
  EXPECT_NE(row_b.find("29         1        30  0.966667  [0.833296, 0.994091]"), std::string::npos)
      << out;
  // p values (6 significant digits) and their log10 (6 decimals).
  ExpectRelNear(NumberAfter(out, "two-sided (A != B)", "p = "), 0.05231484386, 1e-5, out);
  ExpectRelNear(NumberAfter(out, "one-sided less (A worse than B)", "p = "), 0.02615742193, 1e-5, out);
  ExpectRelNear(NumberAfter(out, "one-sided greater (A better than B)", "p = "), 0.9977124688, 1e-5,
                out);
  EXPECT_NEAR(NumberAfter(out, "two-sided", "log10 p = "), std::log10(0.05231484386), 1e-6) << out;
  EXPECT_NEAR(NumberAfter(out, "one-sided less", "log10 p = "), std::log10(0.02615742193), 1e-6)
      << out;
  EXPECT_NEAR(NumberAfter(out, "one-sided greater", "log10 p = "), std::log10(0.9977124688), 1e-6)
      << out;
  EXPECT_NE(out.find("A = 23/30 (first argument)"), std::string::npos) << out;
}

TEST(StatsCliTest, FisherLargeCountsPrintFiniteLog10) {
  const CliResult r = RunStats("fisher 3900/4000 3000/4000");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NEAR(NumberAfter(r.output, "one-sided greater", "log10 p = "), -212.473249855014, 1e-6)
      << r.output;
  EXPECT_NEAR(NumberAfter(r.output, "two-sided", "log10 p = "), -212.172219859350, 1e-6) << r.output;
  ExpectRelNear(NumberAfter(r.output, "one-sided greater", "p = "), 3.363180257658e-213, 1e-5,
                r.output);
  EXPECT_EQ(NumberAfter(r.output, "one-sided less", "p = "), 1.0) << r.output;

  // Beyond the double range: p is printed from its log10.
  const CliResult u = RunStats("fisher 9900/10000 7000/10000");
  ASSERT_EQ(u.exit_code, 0) << u.output;
  EXPECT_NE(LineWith(u.output, "one-sided greater").find("p = 5.36111e-852"), std::string::npos)
      << u.output;
  EXPECT_NEAR(NumberAfter(u.output, "one-sided greater", "log10 p = "), -851.270745501139, 1e-6)
      << u.output;
}

TEST(StatsCliTest, IntervalPrintsWilsonAndClopperPearson) {
  const CliResult r = RunStats("interval 29/30");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(LineWith(r.output, "Wilson").find("[0.833296, 0.994091]"), std::string::npos) << r.output;
  EXPECT_NE(LineWith(r.output, "Clopper-Pearson").find("[0.827831, 0.999156]"), std::string::npos)
      << r.output;
}

TEST(StatsCliTest, FisherAndIntervalPrintCsvAndJsonRecords) {
  const CliResult csv = RunStats("fisher --format csv 23/30 29/30");
  ASSERT_EQ(csv.exit_code, 0) << csv.output;
  EXPECT_EQ(csv.output.rfind("confidence,a_successes,a_trials,", 0), 0u) << csv.output;
  EXPECT_NE(csv.output.find("\n0.94999999999999996,23,30,"), std::string::npos) << csv.output;
  const CliResult json = RunStats("fisher 23/30 29/30 --format=json");
  ASSERT_EQ(json.exit_code, 0) << json.output;
  EXPECT_NE(json.output.find("\"p_less\": 0.0261574219"), std::string::npos) << json.output;
  const CliResult rate = RunStats("interval --format json 29/30");
  ASSERT_EQ(rate.exit_code, 0) << rate.output;
  EXPECT_NE(rate.output.find("\"wilson_lower\": 0.8332960"), std::string::npos) << rate.output;
  EXPECT_NE(rate.output.find("\"clopper_pearson_upper\": 0.99915"), std::string::npos) << rate.output;
}

TEST(StatsCliTest, MalformedArgumentsFailWithAMessage) {
  struct Case {
    std::string args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"fisher 23/ 29/30", "invalid success count '23/': missing trials"},
      {"fisher 23/30 31/30", "successes (31) exceed trials (30)"},
      {"fisher -1/5 3/5", "'-1/5': successes '-1' is not a non-negative integer"},
      {"fisher a/b 1/2", "'a/b'"},
      {"fisher 23/30", "fisher takes 2 argument(s), got 1"},
      {"fisher 1/2 1/2 1/2", "fisher takes 2 argument(s), got 3"},
      {"interval 0/0", "trials must be positive"},
      {"fisher --format xml 1/2 1/2", "--format must be text, csv or json, not 'xml'"},
      {"interval 1/2 --format", "--format needs a value"},
      {"frobnicate 1/2", "unknown subcommand 'frobnicate'"},
      {"", "missing subcommand"},
  };
  for (const Case& c : cases) {
    const CliResult r = RunStats(c.args);
    EXPECT_EQ(r.exit_code, 2) << "'" << c.args << "': " << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << "'" << c.args << "': " << r.output;
    EXPECT_NE(r.output.find("Usage:"), std::string::npos) << "'" << c.args << "': " << r.output;
  }
}

TEST(StatsCliTest, TableFromARealRobotTrialLog) {
  // Two materials of the paper's Table I as a trial log: 23/30 vs 29/30 and 21/30 vs 28/30.
  const std::filesystem::path dir = std::filesystem::path(testing::TempPath("rcap_stats_test", "trials"));
  std::filesystem::create_directories(dir);
  const std::string log = (dir / "trials.csv").string(), md = (dir / "table.md").string();
  std::filesystem::remove(md);
  {
    std::ofstream f(log);
    f << "method,condition,success\n";
    for (int i = 0; i < 30; ++i) {
      f << "B-EST,plastic," << (i < 23) << "\nMB-EST,plastic," << (i < 29) << "\n";
      f << "B-EST,paper," << (i < 21) << "\nMB-EST,paper," << (i < 28) << "\n";
    }
  }
  CliResult r = RunStats("table --trials " + log + " --out " + md);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(md);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("| plastic | 23/30 (76.7 %) | 29/30 (96.7 %) | 0.0261574 | 0.0523148 |"), std::string::npos) << text;
  EXPECT_NE(text.find("| paper | 21/30 (70.0 %) | 28/30 (93.3 %) | 0.0209501 | 0.0419001 |"), std::string::npos) << text;
  EXPECT_NE(text.find("| **all** | 44/60 (73.3 %) | 57/60 (95.0 %) |"), std::string::npos) << text;
  // Bad input: an unknown reference and a malformed log exit 1 or 2 with a message, writing nothing.
  std::filesystem::remove(md);
  r = RunStats("table --trials " + log + " --reference EST --out " + md);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--reference 'EST' is not one of the table's methods"), std::string::npos) << r.output;
  std::ofstream(log) << "method,condition,success\nB-EST,paper,2\n";
  r = RunStats("table --trials " + log + " --out " + md);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(log + ":2: column 'success'"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(md));
  r = RunStats("table");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

// An outcomes file of wins.size() plans x 4 executions; execution e of plan p succeeds when e < wins[p];
// the draws are a function of the row, so two files written here share them unless `nudged_row`
// moves one parameter (kModelParamFields[nudged_field], friction unless told) or `last_plan` renumbers
// the last plan.
std::string OutcomesFile(const std::string& name, const std::string& method, const std::vector<int>& wins,
                         int nudged_row = -1, int last_plan = -1, std::size_t nudged_field = 2) {
  const std::string path = testing::TempPath("rcap_stats_test", name);
  std::filesystem::remove(path);
  OutcomeFileHeader h;
  h.provenance = testing::SampleProvenance();
  h.method = method;
  h.particles = 10;
  h.vary = "friction";
  h.executions_per_plan = 4;
  h.total = 4 * static_cast<std::int64_t>(wins.size());
  std::vector<ExecutionOutcome> rows;
  for (int i = 0; i < h.total; ++i) {
    ExecutionOutcome o;
    o.plan = i / 4;
    o.draw = i % 4;
    o.params = ModelParams{1e-4 * (i % 4), -1e-4 * (i % 3), 0.1 * (1 + i % 4), 2.0 + i % 3, 0.05 * (1 + i % 2)};
    if (i == nudged_row) o.params.*kModelParamFields[nudged_field].member += 1e-9;
    o.success = (i % 4) < wins[o.plan];
    o.failure = o.success ? Failure::kNone : Failure::kNotInserted;
    if (last_plan >= 0 && o.plan == static_cast<std::int64_t>(wins.size()) - 1) o.plan = last_plan;
    rows.push_back(o);
  }
  OutcomeWriter w(path, h, false);
  w.Append(rows);
  w.Finish();
  return path;
}

TEST(StatsCliTest, DifferencePairsPlansReplayedOnTheSameDraws) {
  // Three trajectories: A wins 1, 2 and 3 of 4, B wins 2, 2 and 4. A paired resample of plan indices
  // gains 1/4 on each pick of plan 0 or 2 and nothing on plan 1: B - A is 0 when all three picks are
  // plan 1 (1/27 of the resamples, above 2.5 %) and 3/12 when none is (8/27), so the interval is
  // [0, 25] points exactly. Pairing B's plans with other plans of A (a shifted order) would not give it.
  const std::string a = OutcomesFile("diff_a.h5", "mbest", {1, 2, 3}), b = OutcomesFile("diff_b.h5", "best", {2, 2, 4});
  CliResult r = RunStats("difference --paired " + b + " " + a);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("best_N10 - mbest_N10: +16.67 percentage points, 95 % paired plan-bootstrap interval "
                          "[+0.00, +25.00] (3 vs 3 plans, 2000 resamples)"),
            std::string::npos) << r.output;
  r = RunStats("difference " + b + " " + a);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("+16.67 percentage points, 95 % plan-bootstrap interval"), std::string::npos) << r.output;
  EXPECT_LT(NumberAfter(r.output, "plan-bootstrap", "interval ["), 0.0) << "unpaired, the plans' spread shows";
  r = RunStats("difference --paired --format csv " + b + " " + a);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(",2000,1\n"), std::string::npos) << r.output;
  // Not the same draws, or not the same plans: refused, naming both files, the field, the first row
  // that differs and both values.
  const std::string nudged = OutcomesFile("diff_nudged.h5", "mbest", {1, 2, 3}, 11);
  r = RunStats("difference --paired " + b + " " + nudged);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(b + " and " + nudged + " differ in 'friction' at execution row 11 (0.40000000000000002 "
                                                 "against 0.40000000100000005)"),
            std::string::npos) << r.output;
  // Every parameter of the draws is compared, each named as the outcomes file names it.
  for (std::size_t f = 0; f < kModelParamFieldCount; ++f) {
    const std::string name = kModelParamFields[f].name;
    const std::string other = OutcomesFile("diff_nudged_" + name + ".h5", "mbest", {1, 2, 3}, 11, -1, f);
    r = RunStats("difference --paired " + b + " " + other);
    EXPECT_EQ(r.exit_code, 1) << name << ": " << r.output;
    EXPECT_NE(r.output.find(" differ in '" + name + "' at execution row 11 ("), std::string::npos) << r.output;
  }
  const std::string renumbered = OutcomesFile("diff_renumbered.h5", "mbest", {1, 2, 3}, -1, 5);
  r = RunStats("difference --paired " + b + " " + renumbered);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(b + " and " + renumbered + " differ in 'plan' at execution row 8 (2 against 5)"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--include-unsolved"), std::string::npos) << r.output;
  const std::string fewer = OutcomesFile("diff_fewer.h5", "mbest", {1, 2});
  r = RunStats("difference --paired " + b + " " + fewer);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(b + " and " + fewer + " hold 12 and 8 executions, the first 8 of them alike"),
            std::string::npos) << r.output;
  EXPECT_EQ(RunStats("difference " + b + " " + fewer).exit_code, 0) << "unpaired, any two runs";
}

TEST(StatsCliTest, HelpExitsZero) {
  const CliResult r = RunStats("--help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("rcap-stats fisher [--format text|csv|json] A B"), std::string::npos) << r.output;
  // The usage is printed as text, not as a format: a printf escape would show as it is.
  EXPECT_NE(r.output.find("with a 95 % interval"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("%%"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace rcap
