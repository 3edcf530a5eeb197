// Table I: success per named condition and method with Fisher tests, from trials or a trial log.
#include "stats/condition_table.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/support/shell.h"

namespace rcap {
namespace {

// The paper's real-robot counts (STATS_REFERENCE.md): B-EST vs MB-EST, 30 runs per material.
std::vector<Trial> PaperTrials() {
  const int best[] = {23, 21, 27, 23}, mbest[] = {29, 28, 27, 29};
  const char* materials[] = {"lubricated_plastic", "plastic", "paper", "sandpaper"};
  std::vector<Trial> trials;
  for (int m = 0; m < 4; ++m) {
    for (int i = 0; i < 30; ++i) {
      trials.push_back({"B-EST", materials[m], i < best[m]});
      trials.push_back({"MB-EST", materials[m], i < mbest[m]});
    }
  }
  return trials;
}

TEST(ConditionTableTest, ReproducesThePapersTableOne) {
  const ConditionTable t = TabulateTrials(PaperTrials());
  ASSERT_EQ(t.methods, (std::vector<std::string>{"B-EST", "MB-EST"}));
  ASSERT_EQ(t.conditions.size(), 4u);
  EXPECT_EQ(t.counts[0][1].successes, 21);
  EXPECT_EQ(t.counts[1][1].trials, 30);
  EXPECT_EQ(t.Pooled(0).successes, 94);
  EXPECT_EQ(t.Pooled(1).successes, 113);
  EXPECT_EQ(t.Pooled(1).trials, 120);
  const std::string md = FormatConditionTableMarkdown(t, "MB-EST");
  // Header, and the reference values of STATS_REFERENCE.md (one-sided, then two-sided).
  EXPECT_NE(md.find("| condition | B-EST | MB-EST | p one-sided (B-EST worse than MB-EST) | p two-sided |"),
            std::string::npos) << md;
  EXPECT_NE(md.find("| lubricated_plastic | 23/30 (76.7 %) | 29/30 (96.7 %) | 0.0261574 | 0.0523148 |"),
            std::string::npos) << md;
  EXPECT_NE(md.find("| plastic | 21/30 (70.0 %) | 28/30 (93.3 %) | 0.0209501 | 0.0419001 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| paper | 27/30 (90.0 %) | 27/30 (90.0 %) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| **all** | 94/120 (78.3 %) | 113/120 (94.2 %) | 0.000282125 | 0.00056425 |"),
            std::string::npos) << md;
  // The CSV carries the same p values at full precision.
  const std::string csv = FormatConditionTableCsv(t, "MB-EST");
  const std::size_t all = csv.find("all,nan,B-EST,94,120,");
  ASSERT_NE(all, std::string::npos) << csv;
  const std::string row = csv.substr(all, csv.find('\n', all) - all);
  const double p = std::stod(row.substr(row.find("MB-EST,") + 7));
  EXPECT_NEAR(p, 2.821252287e-4, 1e-12);
}

TEST(ConditionTableTest, OrderMissingCellsAndReference) {
  std::vector<Trial> trials = {{"a", "dry", true}, {"b", "wet", false}, {"a", "wet", true}, {"c", "dry", true}};
  const ConditionTable t = TabulateTrials(trials, {"wet", "icy"});
  EXPECT_EQ(t.conditions, (std::vector<std::string>{"wet", "icy", "dry"}));
  EXPECT_EQ(t.counts[1][2].trials, 0);  // b never ran on dry
  const std::string md = FormatConditionTableMarkdown(t, "a");
  EXPECT_NE(md.find("| icy | - | - | - | - | - | - | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("p one-sided (b worse than a)"), std::string::npos) << md;
  EXPECT_NE(md.find("p one-sided (c worse than a)"), std::string::npos) << md;
  EXPECT_THROW(FormatConditionTableMarkdown(t, "z"), std::invalid_argument);
  // A method without trials (no solved plans) keeps its column.
  const ConditionTable u = TabulateTrials(trials, {}, {"none", "a"});
  EXPECT_EQ(u.methods, (std::vector<std::string>{"none", "a", "b", "c"}));
  EXPECT_EQ(u.Pooled(0).trials, 0);
  EXPECT_NE(FormatConditionTableMarkdown(u, "a").find("| dry | - | 1/1 (100.0 %) | - | 1/1 (100.0 %) | - | - | - | - | 1 | 1 |"), std::string::npos)
      << FormatConditionTableMarkdown(u, "a");
  EXPECT_THROW(TabulateTrials({}), std::invalid_argument);
  EXPECT_THROW(TabulateTrials({{"", "dry", true}}), std::invalid_argument);
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempPath("condition_table_test", name);
  std::ofstream(path) << text;
  return path;
}

TEST(ConditionTableTest, TrialLogCsv) {
  const std::string path = WriteTemp("log.csv",
                                     "# robot cell 2, 2026-11\n"
                                     "run,method,condition,success\n"
                                     "1,B-EST,paper,1\n2,B-EST,paper,FALSE\n3,MB-EST,paper,yes\n4,MB-EST,paper,success\n");
  const std::vector<Trial> trials = ReadTrialLog(path);
  ASSERT_EQ(trials.size(), 4u);
  EXPECT_TRUE(trials[0].success);
  EXPECT_FALSE(trials[1].success);
  EXPECT_TRUE(trials[3].success);
  EXPECT_EQ(trials[2].method, "MB-EST");
  const std::string bad = WriteTemp("bad.csv", "method,condition,success\nB-EST,paper,maybe\n");
  try {
    ReadTrialLog(bad);
    ADD_FAILURE() << "accepted 'maybe'";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ":2: column 'success': 'maybe' is not a success value"),
              std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadTrialLog(WriteTemp("nocol.csv", "method,success\na,1\n")), std::runtime_error);
  EXPECT_THROW(ReadTrialLog(WriteTemp("empty.csv", "method,condition,success\n")), std::runtime_error);
}

}  // namespace
}  // namespace rcap
