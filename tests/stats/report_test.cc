#include "stats/report.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace rcap {
namespace {

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(StatsReportTest, FormatsProbabilities) {
  EXPECT_EQ(FormatProbability(0.05231484386, std::log10(0.05231484386)), "0.0523148");
  EXPECT_EQ(FormatProbability(1.0, 0.0), "1");
  EXPECT_EQ(FormatProbability(2.821252287e-4, std::log10(2.821252287e-4)), "0.000282125");
  EXPECT_EQ(FormatProbability(3.363180257658e-213, -212.473249855014), "3.36318e-213");
  // Underflowed: the text comes from log10 p.
  EXPECT_EQ(FormatProbability(0.0, -851.270745501139), "5.36111e-852");
  EXPECT_EQ(FormatProbability(0.0, -400.0), "1e-400");
  EXPECT_EQ(FormatProbability(0.0, -399.0000000001), "1e-399");  // mantissa 9.9999999998 rounds up
  EXPECT_EQ(FormatProbability(0.0, -std::numeric_limits<double>::infinity()), "0");
}

TEST(StatsReportTest, FisherReportNamesTheSidedness) {
  const std::string r = FormatFisherReport({23, 30}, {29, 30});
  EXPECT_TRUE(Contains(r, "A = 23/30 (first argument), B = 29/30 (second argument)")) << r;
  EXPECT_TRUE(Contains(r, "one-sided less (A worse than B):")) << r;
  EXPECT_TRUE(Contains(r, "one-sided greater (A better than B):")) << r;
  EXPECT_TRUE(Contains(r, "two-sided (A != B):")) << r;
  EXPECT_TRUE(Contains(r, "[0.590717, 0.882076]")) << r;
  EXPECT_TRUE(Contains(r, "[0.833296, 0.994091]")) << r;
  EXPECT_TRUE(Contains(r, "p = 0.0261574  (log10 p = -1.582405)")) << r;
}

// Counts of 10^9 and more keep their columns apart (the table widens with the largest count).
TEST(StatsReportTest, FisherReportColumnsStayApartForHugeCounts) {
  const std::string r = FormatFisherReport({1000000000, 2000000000}, {999999000, 2000000000});
  EXPECT_TRUE(Contains(r, "  A    1000000000  1000000000  2000000000  0.500000")) << r;
  EXPECT_TRUE(Contains(r, "  B     999999000  1000001000  2000000000  0.499999")) << r;
  const std::string small = FormatFisherReport({23, 30}, {29, 30});
  EXPECT_TRUE(Contains(small, "     successes  failures    trials      rate")) << small;
  EXPECT_TRUE(Contains(small, "  A          23         7        30  0.766667")) << small;
}

TEST(StatsReportTest, RateReportHasBothIntervals) {
  const std::string r = FormatRateReport({0, 30});
  EXPECT_TRUE(Contains(r, "Wilson 95% interval:          [0.000000, 0.113513]")) << r;
  EXPECT_TRUE(Contains(r, "Clopper-Pearson 95% interval: [0.000000, 0.115703]")) << r;
  EXPECT_THROW(FormatRateReport({1, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace rcap
