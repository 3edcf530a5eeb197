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

TEST(BootstrapTest, PairedResamplesPlanIndicesForBothMethodsTogether) {
  // Two trajectories, each planned both ways: A beats B by 10 points on the first and 20 on the
  // second. A paired resample takes plan indices {0,0}, {0,1}, {1,0} or {1,1} (1/4 each), so its
  // differences are 0.10, 0.15 and 0.20, and the 95 % interval is [0.10, 0.20] exactly. Unpaired, A's
  // {1,1} (rate 0.2) meets B's {0,0} (0.5) in 1/16 of the resamples: its interval reaches -0.3.
  const std::vector<PlanCount> a = {{60, 100}, {20, 100}}, b = {{50, 100}, {0, 100}};
  const RateDifference paired = BootstrapPairedRateDifference(a, b, 4000, CounterRng(9, 1));
  EXPECT_NEAR(paired.difference, 0.15, 1e-15);
  EXPECT_NEAR(paired.lower, 0.10, 1e-12);
  EXPECT_NEAR(paired.upper, 0.20, 1e-12);
  EXPECT_EQ(paired.resamples, 4000);
  const RateDifference unpaired = BootstrapRateDifference(a, b, 4000, CounterRng(9, 1));
  EXPECT_NEAR(unpaired.difference, 0.15, 1e-15);
  EXPECT_NEAR(unpaired.lower, -0.3, 1e-12);
  EXPECT_NEAR(unpaired.upper, 0.6, 1e-12);
  // What the plans share cancels: the same 5-point gain on plans of 10 to 90 % gives a point interval.
  const std::vector<PlanCount> hard_easy = {{900, 1000}, {100, 1000}, {500, 1000}, {800, 1000}},
                               gained = {{950, 1000}, {150, 1000}, {550, 1000}, {850, 1000}};
  const RateDifference cancel = BootstrapPairedRateDifference(gained, hard_easy, 2000, CounterRng(9, 2));
  EXPECT_NEAR(cancel.lower, 0.05, 1e-12);
  EXPECT_NEAR(cancel.upper, 0.05, 1e-12);
  EXPECT_LT(BootstrapRateDifference(gained, hard_easy, 2000, CounterRng(9, 2)).lower, -0.2);
  // A pure function of the counts and the key.
  const std::vector<PlanCount> c = {{9, 10}, {2, 13}, {5, 17}, {10, 11}, {30, 37}, {41, 53}, {88, 91}},
                               e = {{7, 10}, {3, 13}, {5, 17}, {6, 11}, {20, 37}, {45, 53}, {70, 91}};
  const RateDifference once = BootstrapPairedRateDifference(c, e, 999, CounterRng(5, 1));
  const RateDifference again = BootstrapPairedRateDifference(c, e, 999, CounterRng(5, 1));
  EXPECT_EQ(once.lower, again.lower);
  EXPECT_EQ(once.upper, again.upper);
  EXPECT_NE(BootstrapPairedRateDifference(c, e, 999, CounterRng(6, 1)).lower, once.lower) << "another key";
}

TEST(BootstrapTest, RejectsBadInput) {
  const std::vector<PlanCount> ok = {{1, 2}};
  EXPECT_THROW(BootstrapRateDifference({}, ok, 10, CounterRng(1, 1)), std::invalid_argument);
  EXPECT_THROW(BootstrapRateDifference(ok, {{3, 2}}, 10, CounterRng(1, 1)), std::invalid_argument);
  EXPECT_THROW(BootstrapRateDifference(ok, {{0, 0}}, 10, CounterRng(1, 1)), std::invalid_argument);
  EXPECT_THROW(BootstrapRateDifference(ok, ok, 0, CounterRng(1, 1)), std::invalid_argument);
  EXPECT_THROW(BootstrapRateDifference(ok, ok, 10, CounterRng(1, 1), 1.0), std::invalid_argument);
  EXPECT_THROW(BootstrapPairedRateDifference(ok, {{1, 2}, {1, 2}}, 10, CounterRng(1, 1)), std::invalid_argument);
  EXPECT_THROW(BootstrapPairedRateDifference(ok, {{0, 0}}, 10, CounterRng(1, 1)), std::invalid_argument);
  EXPECT_THROW(BootstrapPairedRateDifference(ok, ok, 0, CounterRng(1, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace rcap
