#include "stats/report.h"

#include <cmath>
#include <limits>
#include <map>
#include <vector>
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

// The machine-readable records carry the same numbers as the text, round-trip exact (reference
// values: ../shared/STATS_REFERENCE.md, R's fisher.test and binom.test).
TEST(StatsReportTest, FisherRecordAsCsvAndJsonCarriesEveryNumber) {
  const std::string csv = FisherRecord({23, 30}, {29, 30}, ReportFormat::kCsv);
  const std::size_t nl = csv.find('\n');
  ASSERT_NE(nl, std::string::npos) << csv;
  const std::string header = csv.substr(0, nl);
  EXPECT_EQ(header,
            "confidence,a_successes,a_trials,a_rate,a_wilson_lower,a_wilson_upper,b_successes,b_trials,b_rate,"
            "b_wilson_lower,b_wilson_upper,p_two_sided,p_less,p_greater,log10_p_two_sided,log10_p_less,log10_p_greater");
  // The value line, field by field.
  std::vector<std::string> names, values;
  for (const auto& [text, out] : {std::make_pair(header, &names), std::make_pair(csv.substr(nl + 1), &values)}) {
    std::string field;
    for (char c : text) {
      if (c == ',' || c == '\n') {
        out->push_back(field);
        field.clear();
      } else {
        field += c;
      }
    }
    if (!field.empty()) out->push_back(field);
  }
  ASSERT_EQ(names.size(), values.size()) << csv;
  std::map<std::string, std::string> f;
  for (std::size_t i = 0; i < names.size(); ++i) f[names[i]] = values[i];
  EXPECT_EQ(f["a_successes"], "23");
  EXPECT_EQ(f["b_trials"], "30");
  EXPECT_NEAR(std::stod(f["p_two_sided"]), 0.05231484386, 1e-10);
  EXPECT_NEAR(std::stod(f["p_less"]), 0.02615742193, 1e-10);
  EXPECT_NEAR(std::stod(f["p_greater"]), 0.9977124688, 1e-10);
  EXPECT_NEAR(std::stod(f["a_wilson_lower"]), 0.590717, 1e-6);
  EXPECT_NEAR(std::stod(f["b_wilson_upper"]), 0.994091, 1e-6);
  // Round-trip exact: the printed p is the computed double.
  EXPECT_EQ(std::stod(f["p_less"]), FisherExactTest({23, 30}, {29, 30}).p_less);
  const std::string json = FisherRecord({23, 30}, {29, 30}, ReportFormat::kJson);
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.substr(json.size() - 2), "}\n");
  EXPECT_TRUE(Contains(json, "\"a_successes\": 23, \"a_trials\": 30, ")) << json;
  EXPECT_TRUE(Contains(json, "\"p_less\": " + f["p_less"] + ", ")) << json;
  // Where p underflows a double, log10 p keeps its size.
  const std::string tiny = FisherRecord({0, 1000000}, {1000000, 1000000}, ReportFormat::kJson);
  EXPECT_TRUE(Contains(tiny, "\"p_less\": 0, ")) << tiny;
  EXPECT_TRUE(Contains(tiny, "\"log10_p_less\": -602056.")) << tiny;
  EXPECT_EQ(FisherRecord({23, 30}, {29, 30}, ReportFormat::kText), FormatFisherReport({23, 30}, {29, 30}));
  EXPECT_THROW(FisherRecord({31, 30}, {1, 2}, ReportFormat::kCsv), std::invalid_argument);
}

TEST(StatsReportTest, RateRecordAndFormatNames) {
  const std::string csv = RateRecord({0, 30}, ReportFormat::kCsv);
  EXPECT_EQ(csv.rfind("successes,trials,rate,confidence,wilson_lower,wilson_upper,clopper_pearson_lower,"
                      "clopper_pearson_upper\n0,30,0,0.9",
                      0),
            0u)
      << csv;
  const std::string json = RateRecord({23, 30}, ReportFormat::kJson);
  EXPECT_TRUE(Contains(json, "\"wilson_lower\": 0.59071673")) << json;
  EXPECT_TRUE(Contains(json, "\"clopper_pearson_upper\": 0.90066")) << json;
  EXPECT_EQ(ParseReportFormat("csv"), ReportFormat::kCsv);
  EXPECT_EQ(ParseReportFormat("json"), ReportFormat::kJson);
  EXPECT_EQ(ParseReportFormat("text"), ReportFormat::kText);
  EXPECT_THROW(ParseReportFormat("xml"), std::invalid_argument);
  // Strings are quoted where they must be.
  Record r;
  r.Add("label", std::string("mbest,\"N10\"")).Add("n", 3LL);
  EXPECT_EQ(r.Format(ReportFormat::kCsv), "label,n\n\"mbest,\"\"N10\"\"\",3\n");
  EXPECT_EQ(r.Format(ReportFormat::kJson), "{\"label\": \"mbest,\\\"N10\\\"\", \"n\": 3}\n");
}

}  // namespace
}  // namespace rcap
