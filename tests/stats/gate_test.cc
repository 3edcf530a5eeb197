// The regression gate's verdicts on hand-made counts.
#include "stats/gate.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/support/shell.h"

namespace rcap {
namespace {

GateCount C(const std::string& key, std::int64_t k, std::int64_t n) { return GateCount{key, SuccessCount{k, n}}; }

TEST(GateTest, SignificantDropIsARegressionAndIsNamed) {
  const GateResult r = RegressionGate({C("peg/mbest_N10", 29, 30), C("peg/best_N10", 23, 30)},
                                      {C("peg/mbest_N10", 23, 30), C("peg/best_N10", 22, 30)}, 0.05);
  ASSERT_EQ(r.rows.size(), 2u);
  // 23/30 against 29/30: one-sided p = 0.0261574 (STATS_REFERENCE.md, A worse).
  EXPECT_NEAR(r.rows[0].p_worse, 0.02615742193, 1e-9);
  EXPECT_TRUE(r.rows[0].regressed);
  EXPECT_FALSE(r.rows[1].regressed);  // 22/30 vs 23/30: no evidence of a drop
  EXPECT_TRUE(r.regressed());
  const std::string text = FormatGate(r, 0.05);
  EXPECT_NE(text.find("REGRESSION peg/mbest_N10: 29/30 96.7% -> 23/30 76.7%"), std::string::npos) << text;
  EXPECT_EQ(text.find("REGRESSION peg/best_N10"), std::string::npos) << text;
  EXPECT_NE(text.find("gate: FAILED"), std::string::npos);
}

TEST(GateTest, AlphaDecidesAndImprovementsPass) {
  const std::vector<GateCount> base = {C("peg/mbest_N10", 29, 30)};
  EXPECT_FALSE(RegressionGate(base, {C("peg/mbest_N10", 23, 30)}, 0.01).regressed());  // p = 0.026 > 0.01
  const GateResult better = RegressionGate({C("peg/est_N1", 10, 30)}, {C("peg/est_N1", 30, 30)}, 0.05);
  EXPECT_FALSE(better.regressed());
  EXPECT_GT(better.rows[0].p_worse, 0.99);
  EXPECT_NE(FormatGate(better, 0.05).find("gate: passed"), std::string::npos);
  EXPECT_THROW(RegressionGate(base, base, 0.0), std::invalid_argument);
  EXPECT_THROW(RegressionGate(base, base, 1.0), std::invalid_argument);
}

TEST(GateTest, MissingKeysFailNewKeysAreIgnoredAndCountsPool) {
  const GateResult r = RegressionGate({C("peg/best_N5", 10, 20), C("gear/best_N5", 5, 10)},
                                      {C("peg/best_N5", 6, 10), C("peg/best_N5", 4, 10), C("puzzle/est_N1", 0, 9)}, 0.05);
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].current.successes, 10);  // 6 + 4 pooled
  EXPECT_EQ(r.rows[0].current.trials, 20);
  EXPECT_FALSE(r.rows[0].regressed);
  EXPECT_TRUE(r.rows[1].missing);
  EXPECT_TRUE(r.rows[1].regressed);
  EXPECT_NE(FormatGate(r, 0.05).find("REGRESSION gear/best_N5: missing from the current run"), std::string::npos);
}

TEST(GateTest, ZeroExecutionsAreMissingAndAnEmptyBaselineIsRefused) {
  const GateResult r = RegressionGate({C("peg/mbest_N5", 40, 50)}, {C("peg/mbest_N5", 0, 0)}, 0.05);
  ASSERT_EQ(r.rows.size(), 1u);
  EXPECT_TRUE(r.rows[0].missing);
  EXPECT_TRUE(r.regressed());
  const std::string text = FormatGate(r, 0.05);
  EXPECT_NE(text.find("REGRESSION peg/mbest_N5: missing from the current run (no executions of this key)"),
            std::string::npos) << text;
  EXPECT_EQ(text.find("< alpha"), std::string::npos) << text;  // no p-value is claimed for zero executions
  // A baseline without a single execution would check nothing: refused, not "passed".
  EXPECT_THROW(RegressionGate({}, {C("peg/est_N1", 3, 10)}, 0.05), std::invalid_argument);
  EXPECT_THROW(RegressionGate({C("peg/est_N1", 0, 0)}, {C("peg/est_N1", 3, 10)}, 0.05), std::invalid_argument);
}

TEST(GateTest, CountsCsvRoundTripPoolsByKey) {
  const std::string csv = FormatGateCounts({C("peg/est_N1", 3, 10), C("peg/mbest_N3", 7, 8), C("peg/est_N1", 2, 10)});
  EXPECT_EQ(csv, "# rcap-stats gate counts: pooled successes per (scenario, method)\n"
                 "key,successes,trials\npeg/est_N1,5,20\npeg/mbest_N3,7,8\n");
  const std::string path = testing::TempPath("gate_test", "counts.csv");
  std::ofstream(path) << csv;
  const std::vector<GateCount> back = ReadGateCounts(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].key, "peg/est_N1");
  EXPECT_EQ(back[0].count.successes, 5);
  EXPECT_EQ(back[1].count.trials, 8);
  std::ofstream(path) << "key,successes,trials\npeg/est_N1,9,8\n";
  try {
    ReadGateCounts(path);
    ADD_FAILURE() << "accepted 9/8";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":2: column 'trials': not an integer >= successes"), std::string::npos)
        << e.what();
  }
  std::ofstream(path) << "key,successes,trials\npeg/est_N1,1.5,8\n";
  EXPECT_THROW(ReadGateCounts(path), std::runtime_error);
}

}  // namespace
}  // namespace rcap
