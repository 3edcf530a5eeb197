#include "planner/base/intervals.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace rcap {
namespace {

struct ReferenceRow {
  std::int64_t k, n;
  double wilson_lower, wilson_upper, cp_lower, cp_upper;
};

// /work/shared/STATS_REFERENCE.md (R binom.test / SciPy), 6 decimals.
const std::vector<ReferenceRow> kReference = {
    {23, 30, 0.590717, 0.882076, 0.577163, 0.900662},
    {29, 30, 0.833296, 0.994091, 0.827831, 0.999156},
    {0, 30, 0.0, 0.113513, 0.0, 0.115703},
};

TEST(WilsonIntervalTest, MatchesReference) {
  for (const ReferenceRow& row : kReference) {
    const RateInterval w = WilsonInterval(row.k, row.n);
    EXPECT_NEAR(w.lower, row.wilson_lower, 1e-6) << row.k << "/" << row.n;
    EXPECT_NEAR(w.upper, row.wilson_upper, 1e-6) << row.k << "/" << row.n;
  }
}

TEST(WilsonIntervalTest, BoundsSolveTheScoreEquation) {
  // The Wilson bounds p solve (k/n - p)^2 = z^2 p (1 - p) / n.
  const double z = TwoSidedNormalQuantile(0.95);
  for (const auto& [k, n] : std::vector<std::pair<int, int>>{{23, 30}, {1, 7}, {500, 1000}}) {
    const RateInterval w = WilsonInterval(k, n);
    const double phat = static_cast<double>(k) / n;
    for (const double p : {w.lower, w.upper}) {
      EXPECT_NEAR((phat - p) * (phat - p), z * z * p * (1.0 - p) / n, 1e-14) << k << "/" << n;
    }
    EXPECT_LT(w.lower, phat);
    EXPECT_GT(w.upper, phat);
  }
}

TEST(WilsonIntervalTest, ExactEndsAndSymmetry) {
  EXPECT_EQ(WilsonInterval(0, 30).lower, 0.0);
  EXPECT_EQ(WilsonInterval(30, 30).upper, 1.0);
  // 0/n upper bound is z^2 / (n + z^2).
  const double z = TwoSidedNormalQuantile(0.95);
  EXPECT_NEAR(WilsonInterval(0, 30).upper, z * z / (30.0 + z * z), 1e-15);
  // Successes <-> failures mirrors the interval.
  for (int k = 0; k <= 12; ++k) {
    const RateInterval w = WilsonInterval(k, 12);
    const RateInterval m = WilsonInterval(12 - k, 12);
    EXPECT_NEAR(w.lower, 1.0 - m.upper, 1e-14) << k;
    EXPECT_NEAR(w.upper, 1.0 - m.lower, 1e-14) << k;
  }
}

TEST(ClopperPearsonIntervalTest, MatchesReference) {
  for (const ReferenceRow& row : kReference) {
    const RateInterval cp = ClopperPearsonInterval(row.k, row.n);
    EXPECT_NEAR(cp.lower, row.cp_lower, 1e-6) << row.k << "/" << row.n;
    EXPECT_NEAR(cp.upper, row.cp_upper, 1e-6) << row.k << "/" << row.n;
  }
}

TEST(ClopperPearsonIntervalTest, ClosedFormsAtTheEnds) {
  // k = 0: upper = 1 - (alpha/2)^(1/n); k = n: lower = (alpha/2)^(1/n).
  for (const int n : {1, 5, 30, 1000}) {
    const RateInterval zero = ClopperPearsonInterval(0, n);
    const RateInterval all = ClopperPearsonInterval(n, n);
    EXPECT_EQ(zero.lower, 0.0);
    EXPECT_EQ(all.upper, 1.0);
    EXPECT_NEAR(zero.upper, 1.0 - std::pow(0.025, 1.0 / n), 1e-12) << n;
    EXPECT_NEAR(all.lower, std::pow(0.025, 1.0 / n), 1e-12) << n;
  }
}

TEST(ClopperPearsonIntervalTest, TailProbabilitiesAtTheBounds) {
  // At the lower bound P(X >= k) = alpha/2; at the upper bound P(X <= k) = alpha/2 (X ~ Bin(n, p)).
  const int k = 23;
  const int n = 30;
  const RateInterval cp = ClopperPearsonInterval(k, n);
  const auto binom_pmf = [&](int x, double p) {
    return std::exp(std::lgamma(n + 1.0) - std::lgamma(x + 1.0) - std::lgamma(n - x + 1.0) +
                    x * std::log(p) + (n - x) * std::log1p(-p));
  };
  double upper_tail_at_lower = 0.0;
  double lower_tail_at_upper = 0.0;
  for (int x = 0; x <= n; ++x) {
    if (x >= k) upper_tail_at_lower += binom_pmf(x, cp.lower);
    if (x <= k) lower_tail_at_upper += binom_pmf(x, cp.upper);
  }
  EXPECT_NEAR(upper_tail_at_lower, 0.025, 1e-12);
  EXPECT_NEAR(lower_tail_at_upper, 0.025, 1e-12);
}

TEST(IntervalTest, HigherConfidenceIsWider) {
  for (const auto& f : {&WilsonInterval, &ClopperPearsonInterval}) {
    const RateInterval i95 = f(23, 30, 0.95);
    const RateInterval i99 = f(23, 30, 0.99);
    const RateInterval i80 = f(23, 30, 0.80);
    EXPECT_LT(i99.lower, i95.lower);
    EXPECT_GT(i99.upper, i95.upper);
    EXPECT_GT(i80.lower, i95.lower);
    EXPECT_LT(i80.upper, i95.upper);
  }
}

TEST(IntervalTest, NormalQuantile) {
  EXPECT_NEAR(TwoSidedNormalQuantile(0.95), 1.959963984540054, 1e-12);
  EXPECT_NEAR(TwoSidedNormalQuantile(0.99), 2.575829303548901, 1e-12);
  EXPECT_THROW(TwoSidedNormalQuantile(1.0), std::invalid_argument);
}

TEST(IntervalTest, RejectsInvalidArguments) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& f : {&WilsonInterval, &ClopperPearsonInterval}) {
    EXPECT_THROW(f(0, 0, 0.95), std::invalid_argument);
    EXPECT_THROW(f(-1, 10, 0.95), std::invalid_argument);
    EXPECT_THROW(f(11, 10, 0.95), std::invalid_argument);
    EXPECT_THROW(f(5, -10, 0.95), std::invalid_argument);
    EXPECT_THROW(f(5, 10, 0.0), std::invalid_argument);
    EXPECT_THROW(f(5, 10, 1.0), std::invalid_argument);
    EXPECT_THROW(f(5, 10, 95.0), std::invalid_argument);
    EXPECT_THROW(f(5, 10, nan), std::invalid_argument);
  }
}

}  // namespace
}  // namespace rcap
