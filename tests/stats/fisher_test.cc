#include "stats/fisher.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <boost/math/distributions/hypergeometric.hpp>
#include <gtest/gtest.h>

namespace rcap {
namespace {

// |actual - expected| <= rel * |expected|.
void ExpectRelNear(double actual, double expected, double rel, const std::string& what) {
  EXPECT_NEAR(actual, expected, rel * std::fabs(expected)) << what;
}

struct Table {
  std::int64_t a, b, c, d;
};

// /work/shared/STATS_REFERENCE.md (R 4.2.2 fisher.test, SciPy 1.10.1).
struct ReferenceRow {
  Table t;
  double two_sided, less, greater;
};
const std::vector<ReferenceRow>& ReferenceRows() {
  static const std::vector<ReferenceRow> rows = {
      {{23, 7, 29, 1}, 0.05231484386, 0.02615742193, 0.9977124688},
      {{21, 9, 28, 2}, 0.04190011891, 0.02095005945, 0.997210454},
      {{94, 26, 113, 7}, 5.642504575e-4, 2.821252287e-4, 0.9999424159},
      {{0, 30, 0, 30}, 1.0, 1.0, 1.0},
  };
  return rows;
}

TEST(FisherTest, MatchesReferenceTable) {
  for (const ReferenceRow& row : ReferenceRows()) {
    const std::string name = "[[" + std::to_string(row.t.a) + "," + std::to_string(row.t.b) +
                             "],[" + std::to_string(row.t.c) + "," + std::to_string(row.t.d) + "]]";
    const FisherExactResult r = FisherExactTest(row.t.a, row.t.b, row.t.c, row.t.d);
    ExpectRelNear(r.p_two_sided, row.two_sided, 1e-9, name + " two-sided");
    ExpectRelNear(r.p_less, row.less, 1e-9, name + " less");
    ExpectRelNear(r.p_greater, row.greater, 1e-9, name + " greater");
    EXPECT_NEAR(r.log10_p_two_sided, std::log10(row.two_sided), 1e-9) << name;
    EXPECT_NEAR(r.log10_p_less, std::log10(row.less), 1e-9) << name;
    EXPECT_NEAR(r.log10_p_greater, std::log10(row.greater), 1e-9) << name;
  }
}

TEST(FisherTest, SuccessCountOverloadBuildsTheTable) {
  const FisherExactResult r = FisherExactTest(SuccessCount{23, 30}, SuccessCount{29, 30});
  ExpectRelNear(r.p_less, 0.02615742193, 1e-9, "23/30 vs 29/30 less");
  ExpectRelNear(r.p_greater, 0.9977124688, 1e-9, "23/30 vs 29/30 greater");
  ExpectRelNear(r.p_two_sided, 0.05231484386, 1e-9, "23/30 vs 29/30 two-sided");
}

// The seed paper's Table I uses the one-sided test; 27/30 vs 27/30 is not significant.
TEST(FisherTest, PaperTableOneSided) {
  EXPECT_NEAR(FisherExactTest({23, 30}, {29, 30}).p_less, 0.026, 0.0005);
  EXPECT_NEAR(FisherExactTest({21, 30}, {28, 30}).p_less, 0.021, 0.0005);
  EXPECT_NEAR(FisherExactTest({94, 120}, {113, 120}).p_less, 0.00028, 0.000005);
  const FisherExactResult equal = FisherExactTest({27, 30}, {27, 30});
  EXPECT_GT(equal.p_less, 0.10);
  // Exact value: sum of C(54,x) C(6,30-x) for x <= 27 over C(60,30), by integer arithmetic.
  ExpectRelNear(equal.p_less, 0.6646257400049, 1e-9, "27/30 vs 27/30 less");
  EXPECT_DOUBLE_EQ(equal.p_less, equal.p_greater);
  EXPECT_EQ(equal.p_two_sided, 1.0);
}

TEST(FisherTest, SwappingRowsSwapsLessAndGreater) {
  const std::vector<Table> tables = {
      {23, 7, 29, 1}, {21, 9, 28, 2}, {94, 26, 113, 7}, {5, 0, 1, 7}, {0, 3, 2, 1}, {300, 100, 250, 150}};
  for (const Table& t : tables) {
    const FisherExactResult ab = FisherExactTest(t.a, t.b, t.c, t.d);
    const FisherExactResult ba = FisherExactTest(t.c, t.d, t.a, t.b);
    ExpectRelNear(ba.p_less, ab.p_greater, 1e-12, "rows swapped: less <- greater");
    ExpectRelNear(ba.p_greater, ab.p_less, 1e-12, "rows swapped: greater <- less");
    ExpectRelNear(ba.p_two_sided, ab.p_two_sided, 1e-12, "rows swapped: two-sided");
    // Swapping the columns (successes <-> failures) also reverses the direction.
    const FisherExactResult cols = FisherExactTest(t.b, t.a, t.d, t.c);
    ExpectRelNear(cols.p_less, ab.p_greater, 1e-12, "columns swapped: less <- greater");
    ExpectRelNear(cols.p_greater, ab.p_less, 1e-12, "columns swapped: greater <- less");
  }
}

TEST(FisherTest, OneSidedTailsShareTheObservedTable) {
  // P(X <= a) + P(X >= a) = 1 + P(X = a); the two-sided sum contains the whole tail on a's side
  // of the mode (the distribution is unimodal), so it is at least min(less, greater).
  const FisherExactResult r = FisherExactTest(94, 26, 113, 7);
  const boost::math::hypergeometric_distribution<double> h(207, 120, 240);
  ExpectRelNear(r.p_less + r.p_greater, 1.0 + boost::math::pdf(h, 94u), 1e-12, "tails overlap");
  EXPECT_GE(r.p_two_sided, std::min(r.p_less, r.p_greater));
}

TEST(FisherTest, AgreesWithBoostHypergeometric) {
  // An independent implementation of the one-sided tails: Boost.Math's hypergeometric CDF.
  const std::vector<Table> tables = {{300, 100, 250, 150}, {40, 60, 55, 45}, {7, 3, 2, 9}};
  for (const Table& t : tables) {
    const unsigned successes = static_cast<unsigned>(t.a + t.c);
    const unsigned row_a = static_cast<unsigned>(t.a + t.b);
    const unsigned total = static_cast<unsigned>(t.a + t.b + t.c + t.d);
    const boost::math::hypergeometric_distribution<double> h(successes, row_a, total);
    const FisherExactResult r = FisherExactTest(t.a, t.b, t.c, t.d);
    const unsigned a = static_cast<unsigned>(t.a);
    ExpectRelNear(r.p_less, boost::math::cdf(h, a), 1e-9, "less vs Boost");
    ExpectRelNear(r.p_greater, boost::math::cdf(boost::math::complement(h, a - 1)), 1e-9,
                  "greater vs Boost");
  }
}

TEST(FisherTest, ModerateCountsMatchExactArithmetic) {
  // Exact rational values (Python math.comb, integer sums) for 300/400 vs 250/400.
  const FisherExactResult r = FisherExactTest(300, 100, 250, 150);
  ExpectRelNear(r.p_two_sided, 1.796512414764e-04, 1e-9, "two-sided");
  ExpectRelNear(r.p_greater, 8.982562073820e-05, 1e-9, "greater");
  ExpectRelNear(r.p_less, 9.999518512655e-01, 1e-9, "less");
}

TEST(FisherTest, LargeCountsAreFiniteInLog10) {
  // 3900/4000 vs 3000/4000: C(6900, 3900) alone overflows a double; log space does not.
  const FisherExactResult r = FisherExactTest({3900, 4000}, {3000, 4000});
  ASSERT_TRUE(std::isfinite(r.log10_p_greater));
  ASSERT_TRUE(std::isfinite(r.log10_p_two_sided));
  // Exact values by integer arithmetic (Python math.comb): log10 p.
  ExpectRelNear(r.log10_p_greater, -212.473249855014, 1e-9, "log10 greater");
  ExpectRelNear(r.log10_p_two_sided, -212.172219859350, 1e-9, "log10 two-sided");
  ExpectRelNear(r.p_greater, 3.363180257658e-213, 1e-8, "greater");
  EXPECT_EQ(r.p_less, 1.0);
  EXPECT_EQ(r.log10_p_less, 0.0);
  EXPECT_NEAR(r.log10_p_greater, std::log10(r.p_greater), 1e-9);

  // Sanity bound from the normal approximation of the pooled two-proportion z test
  // (z = 29.2, one-sided tail 10^-187.3): the exact tail is in the same range of exponents.
  const double p_pool = 6900.0 / 8000.0;
  const double z = (0.975 - 0.75) / std::sqrt(p_pool * (1.0 - p_pool) * (2.0 / 4000.0));
  const double log10_normal_tail = std::log10(0.5 * std::erfc(z / std::sqrt(2.0)));
  ASSERT_TRUE(std::isfinite(log10_normal_tail));
  EXPECT_GT(r.log10_p_greater / log10_normal_tail, 0.8);
  EXPECT_LT(r.log10_p_greater / log10_normal_tail, 1.25);
}

// Counts of 10^9 run in constant memory (the sums walk from the mode and stop where the terms are
// negligible). Reference: the earlier implementation that summed all 10^9 tables (15 GB, 6.7 min).
TEST(FisherTest, BillionsOfTrialsNeedNoMemoryForTheTables) {
  const FisherExactResult r = FisherExactTest({1000000000, 2000000000}, {999999000, 2000000000});
  ExpectRelNear(r.p_two_sided, 0.974798, 1e-5, "two-sided");
  ExpectRelNear(r.p_less, 0.512626, 1e-5, "less");
  ExpectRelNear(r.p_greater, 0.487399, 1e-5, "greater");
  // Far in the tail (z ~ 44 by the normal approximation, log10 p ~ -424): finite, and within the
  // normal approximation's range of exponents.
  const FisherExactResult t = FisherExactTest({1000000000, 2000000000}, {998600000, 2000000000});
  ASSERT_TRUE(std::isfinite(t.log10_p_greater));
  const double z = 0.0007 / std::sqrt(0.25 * 2.0 / 2e9);
  const double log10_normal = (-z * z / 2 - std::log(z * std::sqrt(2 * M_PI))) / std::log(10.0);
  EXPECT_GT(t.log10_p_greater / log10_normal, 0.95) << t.log10_p_greater << " vs " << log10_normal;
  EXPECT_LT(t.log10_p_greater / log10_normal, 1.05) << t.log10_p_greater << " vs " << log10_normal;
  EXPECT_NEAR(t.log10_p_two_sided, t.log10_p_greater + std::log10(2.0), 1e-3);
}

TEST(FisherTest, UnderflowedPValueKeepsItsLog10) {
  // 9900/10000 vs 7000/10000: p ~ 5e-852 is below the smallest double.
  const FisherExactResult r = FisherExactTest({9900, 10000}, {7000, 10000});
  EXPECT_EQ(r.p_greater, 0.0);
  EXPECT_EQ(r.p_two_sided, 0.0);
  ASSERT_TRUE(std::isfinite(r.log10_p_greater));
  ExpectRelNear(r.log10_p_greater, -851.270745501139, 1e-9, "log10 greater");
  ExpectRelNear(r.log10_p_two_sided, -850.969715505476, 1e-9, "log10 two-sided");
  // Reversed roles: the same tail is now "less".
  const FisherExactResult rev = FisherExactTest({7000, 10000}, {9900, 10000});
  ExpectRelNear(rev.log10_p_less, -851.270745501139, 1e-9, "reversed log10 less");
}

TEST(FisherTest, TwoSidedCountsTiesWithinRelativeTolerance) {
  // [[2,1],[4,10]]: f(x) = C(6,x) C(11,3-x) / 680 = (165, 330, 165, 20) / 680 for x = 0..3. The
  // tables x = 0 and x = 2 tie exactly, but lgamma rounding puts log f(0) a few ulps above
  // log f(2); R's 1e-7 tolerance counts it: p = (165 + 165 + 20) / 680 (not 185 / 680).
  const FisherExactResult tie = FisherExactTest(2, 1, 4, 10);
  EXPECT_NEAR(tie.p_two_sided, 350.0 / 680.0, 1e-12);
  EXPECT_NEAR(tie.p_greater, 185.0 / 680.0, 1e-12);
  EXPECT_NEAR(tie.p_less, 660.0 / 680.0, 1e-12);
  // [[1,1],[2,6]]: f = (21, 21, 3) / 45; a = 1 ties with x = 0, so two-sided p = 1.
  EXPECT_DOUBLE_EQ(FisherExactTest(1, 1, 2, 6).p_two_sided, 1.0);
  // [[20,0],[0,20]]: both extreme tables have probability 1 / C(40,20).
  const FisherExactResult r = FisherExactTest(20, 0, 0, 20);
  ExpectRelNear(r.p_greater, 7.254444551925e-12, 1e-9, "greater");
  ExpectRelNear(r.p_two_sided, 2.0 * r.p_greater, 1e-9, "two-sided = both extreme tables");
  // [[1,0],[0,1]]: both tables have probability 1/2, so two-sided p = 1.
  const FisherExactResult tiny = FisherExactTest(1, 0, 0, 1);
  EXPECT_DOUBLE_EQ(tiny.p_greater, 0.5);
  EXPECT_DOUBLE_EQ(tiny.p_less, 1.0);
  EXPECT_DOUBLE_EQ(tiny.p_two_sided, 1.0);
  // [[0,3],[2,1]]: support x in {0, 1, 2} with f = (0.2, 0.6, 0.2); two-sided = 0.4.
  const FisherExactResult small = FisherExactTest(0, 3, 2, 1);
  EXPECT_NEAR(small.p_two_sided, 0.4, 1e-12);
  EXPECT_NEAR(small.p_less, 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(small.p_greater, 1.0);
}

TEST(FisherTest, DegenerateTablesGiveOne) {
  for (const Table& t : std::vector<Table>{{0, 0, 0, 0}, {5, 0, 0, 0}, {0, 0, 3, 4}, {4, 0, 6, 0}}) {
    const FisherExactResult r = FisherExactTest(t.a, t.b, t.c, t.d);
    EXPECT_EQ(r.p_two_sided, 1.0);
    EXPECT_EQ(r.p_less, 1.0);
    EXPECT_EQ(r.p_greater, 1.0);
    EXPECT_EQ(r.log10_p_two_sided, 0.0);
  }
}

TEST(FisherTest, RejectsInvalidCounts) {
  EXPECT_THROW(FisherExactTest(-1, 2, 3, 4), std::invalid_argument);
  EXPECT_THROW(FisherExactTest(1, 2, 3, -4), std::invalid_argument);
  EXPECT_THROW(FisherExactTest(SuccessCount{31, 30}, SuccessCount{1, 2}), std::invalid_argument);
  EXPECT_THROW(FisherExactTest(SuccessCount{1, 2}, SuccessCount{-1, 2}), std::invalid_argument);
  EXPECT_THROW(FisherExactTest(std::int64_t{1} << 54, 0, 0, 0), std::invalid_argument);
}

TEST(FisherParseTest, ParsesSuccessesOverTrials) {
  const SuccessCount s = ParseSuccessCount("23/30");
  EXPECT_EQ(s.successes, 23);
  EXPECT_EQ(s.trials, 30);
  EXPECT_EQ(s.failures(), 7);
  EXPECT_EQ(ParseSuccessCount("0/1").successes, 0);
  EXPECT_EQ(ParseSuccessCount("30/30").successes, 30);
  EXPECT_EQ(ParseSuccessCount("3900/4000").trials, 4000);
  EXPECT_EQ(ParseSuccessCount("007/010").successes, 7);
}

// Throws std::invalid_argument whose message quotes `text` and contains `why`.
void ExpectParseError(const std::string& text, const std::string& why) {
  try {
    ParseSuccessCount(text);
    ADD_FAILURE() << "'" << text << "' was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'" + text + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(why), std::string::npos) << "'" << text << "': " << message;
  }
}

TEST(FisherParseTest, RejectsMalformedText) {
  ExpectParseError("23/", "missing trials");
  ExpectParseError("/30", "missing successes");
  ExpectParseError("31/30", "exceed trials");
  ExpectParseError("-1/5", "not a non-negative integer");
  ExpectParseError("a/b", "not a non-negative integer");
  ExpectParseError("23", "no '/'");
  ExpectParseError("", "no '/'");
  ExpectParseError("1/2/3", "more than one '/'");
  ExpectParseError(" 1/2", "not a non-negative integer");
  ExpectParseError("1/2 ", "not a non-negative integer");
  ExpectParseError("+1/2", "not a non-negative integer");
  ExpectParseError("1e3/2000", "not a non-negative integer");
  ExpectParseError("1.5/3", "not a non-negative integer");
  ExpectParseError("0/0", "trials must be positive");
  ExpectParseError("1/1234567890123456789", "too large");
}

}  // namespace
}  // namespace rcap
