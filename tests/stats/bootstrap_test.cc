// The plan bootstrap of a rate difference: the point estimate, determinism, and what it resamples.
#include "stats/bootstrap.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace rcap {
namespace {

TEST(BootstrapTest, PointEstimateIsThePooledDifference) {
  const std::vector<PlanCount> a = {{90, 100}, {80, 100}, {95, 100}};
  const std::vector<PlanCount> b = {{50, 100}, {70, 200}};
  const RateDifference d = BootstrapRateDifference(a, b, 500, CounterRng(1, 2));
  EXPECT_DOUBLE_EQ(d.difference, 265.0 / 300.0 - 120.0 / 300.0);
  EXPECT_LE(d.lower, d.difference);
  EXPECT_GE(d.upper, d.difference);
  EXPECT_GT(d.lower, 0.0) << "every resample of A beats every resample of B here";
  EXPECT_EQ(d.resamples, 500);
  // A pure function of the counts and the key.
  const RateDifference again = BootstrapRateDifference(a, b, 500, CounterRng(1, 2));
  EXPECT_EQ(again.lower, d.lower);
  EXPECT_EQ(again.upper, d.upper);
}

TEST(BootstrapTest, ResamplesWholePlans) {
  // Plans without spread: every resample gives the same difference, so the interval collapses.
  const std::vector<PlanCount> a = {{7, 10}, {7, 10}}, b = {{3, 10}, {3, 10}, {3, 10}};
  const RateDifference flat = BootstrapRateDifference(a, b, 200, CounterRng(3, 0));
  EXPECT_NEAR(flat.lower, 0.4, 1e-15);
  EXPECT_NEAR(flat.upper, 0.4, 1e-15);
  // One good and one bad plan against a middling method: the interval spans the plans' spread,
  // far wider than a binomial interval of 2000 executions would (about +-3 points).
  const std::vector<PlanCount> spread = {{1000, 1000}, {0, 1000}}, middle = {{500, 1000}, {500, 1000}};
  const RateDifference wide = BootstrapRateDifference(spread, middle, 4000, CounterRng(3, 1));
  EXPECT_NEAR(wide.difference, 0.0, 1e-15);
  EXPECT_LT(wide.lower, -0.4);
  EXPECT_GT(wide.upper, 0.4);
  const std::vector<PlanCount> many = {{9, 10}, {2, 10}, {5, 10}, {10, 10}, {0, 10}, {7, 10}, {3, 10}};
  const RateDifference one = BootstrapRateDifference(many, middle, 999, CounterRng(5, 1));
  const RateDifference other = BootstrapRateDifference(many, middle, 999, CounterRng(6, 1));
  EXPECT_NE(one.lower, other.lower) << "another key, other resamples";
}

TEST(BootstrapTest, RejectsBadInput) {
  const std::vector<PlanCount> ok = {{1, 2}};
  EXPECT_THROW(BootstrapRateDifference({}, ok, 10, CounterRng(1, 1)), std::invalid_argument);
  EXPECT_THROW(BootstrapRateDifference(ok, {{3, 2}}, 10, CounterRng(1, 1)), std::invalid_argument);
  EXPECT_THROW(BootstrapRateDifference(ok, {{0, 0}}, 10, CounterRng(1, 1)), std::invalid_argument);
  EXPECT_THROW(BootstrapRateDifference(ok, ok, 0, CounterRng(1, 1)), std::invalid_argument);
  EXPECT_THROW(BootstrapRateDifference(ok, ok, 10, CounterRng(1, 1), 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace rcap
