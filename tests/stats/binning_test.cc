#include "stats/binning.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "planner/base/intervals.h"

namespace rcap {
namespace {

// ---------------------------------------------------------------------------------------------
// The log2 axis and its edge rule.

TEST(BinningAxisTest, PowerOfTwoEdgesAreExact) {
  const Log2BinAxis axis(1.0, 16.0, 4);
  EXPECT_EQ(axis.edges(), (std::vector<double>{1.0, 2.0, 4.0, 8.0, 16.0}));
  EXPECT_EQ(axis.num_bins(), 4);
  EXPECT_EQ(axis.lo(), 1.0);
  EXPECT_EQ(axis.hi(), 16.0);
}

TEST(BinningAxisTest, ValueOnAnInteriorEdgeGoesRight) {
  const Log2BinAxis axis(1.0, 16.0, 4);
  EXPECT_EQ(axis.BinOf(1.0), 0);
  EXPECT_EQ(axis.BinOf(std::nextafter(2.0, 0.0)), 0);
  EXPECT_EQ(axis.BinOf(2.0), 1);
  EXPECT_EQ(axis.BinOf(3.0), 1);
  EXPECT_EQ(axis.BinOf(4.0), 2);
  EXPECT_EQ(axis.BinOf(std::nextafter(8.0, 0.0)), 2);
  EXPECT_EQ(axis.BinOf(8.0), 3);
}

TEST(BinningAxisTest, HiGoesToTheLastBin) {
  const Log2BinAxis axis(1.0, 16.0, 4);
  EXPECT_EQ(axis.BinOf(16.0), 3);
  EXPECT_EQ(axis.BinOf(std::nextafter(16.0, 0.0)), 3);
  const Log2BinAxis odd(0.1, 37.0, 200);
  EXPECT_EQ(odd.BinOf(37.0), 199);
  EXPECT_EQ(odd.BinOf(0.1), 0);
}

TEST(BinningAxisTest, EdgeRuleHoldsForEveryComputedEdge) {
  // Non-power-of-two ends: interior edges are rounded doubles, and the rule must hold for them.
  const Log2BinAxis axis(0.1, 37.0, 200);
  const std::vector<double>& e = axis.edges();
  ASSERT_EQ(e.size(), 201u);
  EXPECT_EQ(e.front(), 0.1);
  EXPECT_EQ(e.back(), 37.0);
  const double log2_step = (std::log2(37.0) - std::log2(0.1)) / 200.0;
  for (int i = 1; i < 200; ++i) {
    const std::size_t u = static_cast<std::size_t>(i);
    EXPECT_GT(e[u], e[u - 1]);
    EXPECT_NEAR(std::log2(e[u] / e[u - 1]), log2_step, 1e-12) << i;
    EXPECT_EQ(axis.BinOf(e[u]), i) << "edge " << i;
    EXPECT_EQ(axis.BinOf(std::nextafter(e[u], 0.0)), i - 1) << "just below edge " << i;
    // The bin's geometric centre is inside it.
    EXPECT_EQ(axis.BinOf(std::sqrt(e[u] * e[u + 1])), i) << "centre " << i;
  }
}

TEST(BinningAxisTest, RejectsValuesOutsideTheRange) {
  const Log2BinAxis axis(1.0, 16.0, 4);
  for (const double bad : {0.5, 16.001, 0.0, -1.0, 1e300, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity(), 1.0 - 1e-9, 16.0 * (1.0 + 1e-9)}) {
    EXPECT_THROW(axis.BinOf(bad), std::invalid_argument) << bad;
  }
  try {
    axis.BinOf(20.0);
    ADD_FAILURE() << "20 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("outside the bin range [1, 16]"), std::string::npos)
        << e.what();
  }
}

TEST(BinningAxisTest, RoundingAtTheEndsIsAbsorbed) {
  // A log-uniform sampler's exp2(log2(hi)) can land an ulp or so outside [lo, hi].
  const Log2BinAxis axis(0.3, 7.0, 10);
  EXPECT_EQ(axis.BinOf(7.0 * (1.0 + 1e-14)), 9);
  EXPECT_EQ(axis.BinOf(std::nextafter(7.0, 8.0)), 9);
  EXPECT_EQ(axis.BinOf(0.3 * (1.0 - 1e-14)), 0);
  EXPECT_EQ(axis.BinOf(std::exp2(std::log2(7.0))), 9);
}

TEST(BinningAxisTest, RejectsInvalidAxes) {
  EXPECT_THROW(Log2BinAxis(0.0, 1.0, 4), std::invalid_argument);
  EXPECT_THROW(Log2BinAxis(-1.0, 1.0, 4), std::invalid_argument);
  EXPECT_THROW(Log2BinAxis(2.0, 2.0, 4), std::invalid_argument);
  EXPECT_THROW(Log2BinAxis(2.0, 1.0, 4), std::invalid_argument);
  EXPECT_THROW(Log2BinAxis(1.0, 2.0, 0), std::invalid_argument);
  EXPECT_THROW(Log2BinAxis(1.0, std::numeric_limits<double>::infinity(), 4), std::invalid_argument);
  EXPECT_THROW(Log2BinAxis(std::numeric_limits<double>::quiet_NaN(), 2.0, 4), std::invalid_argument);
  // Ten bins inside one ulp cannot have increasing edges.
  EXPECT_THROW(Log2BinAxis(1.0, std::nextafter(1.0, 2.0), 10), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// 1-D success curves.

SuccessCurveConfig SmallConfig(int resamples = 0) {
  SuccessCurveConfig c;
  c.lo = 1.0;
  c.hi = 16.0;
  c.num_bins = 4;
  c.bootstrap_resamples = resamples;
  return c;
}

bool IsNaN(double v) { return std::isnan(v); }

TEST(BinningTest, HandComputedSmallDataSet) {
  // Bins [1,2) [2,4) [4,8) [8,16].
  const std::vector<double> x = {1.0, 1.5, 2.0, 3.0, 3.9, 8.0, 16.0, 16.0};
  const std::vector<bool> s = {true, false, true, true, false, true, false, true};
  const std::vector<std::int64_t> c = {0, 1, 2, 3, 4, 5, 6, 7};
  const SuccessCurve curve = ComputeSuccessCurve(x, s, c, SmallConfig(), CounterRng(1, 0));
  ASSERT_EQ(curve.bins.size(), 4u);
  EXPECT_EQ(curve.num_executions, 8);
  EXPECT_EQ(curve.num_successes, 5);
  EXPECT_EQ(curve.num_clusters, 8);

  const std::vector<double> left = {1, 2, 4, 8};
  const std::vector<double> right = {2, 4, 8, 16};
  const std::vector<std::int64_t> count = {2, 3, 0, 3};
  const std::vector<std::int64_t> successes = {1, 2, 0, 2};
  for (std::size_t i = 0; i < 4; ++i) {
    const SuccessBin& b = curve.bins[i];
    EXPECT_EQ(b.left_edge, left[i]) << i;
    EXPECT_EQ(b.right_edge, right[i]) << i;
    EXPECT_EQ(b.count, count[i]) << i;
    EXPECT_EQ(b.successes, successes[i]) << i;
  }
  EXPECT_DOUBLE_EQ(curve.bins[0].rate, 0.5);
  EXPECT_DOUBLE_EQ(curve.bins[1].rate, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(curve.bins[3].rate, 2.0 / 3.0);
  const RateInterval w12 = WilsonInterval(1, 2);
  EXPECT_DOUBLE_EQ(curve.bins[0].wilson_lower, w12.lower);
  EXPECT_DOUBLE_EQ(curve.bins[0].wilson_upper, w12.upper);
  const RateInterval w23 = WilsonInterval(2, 3);
  EXPECT_DOUBLE_EQ(curve.bins[1].wilson_lower, w23.lower);
  EXPECT_DOUBLE_EQ(curve.bins[3].wilson_upper, w23.upper);
  // No bootstrap requested: bands stay NaN.
  EXPECT_TRUE(IsNaN(curve.bins[0].bootstrap_lower));
  EXPECT_EQ(curve.bins[0].bootstrap_nonempty_resamples, 0);
}

TEST(BinningTest, EmptyBinsHaveZeroCountsAndNaNRates) {
  const std::vector<double> x = {1.0, 1.5, 2.0, 3.0, 3.9, 8.0, 16.0, 16.0};
  const std::vector<bool> s = {true, false, true, true, false, true, false, true};
  const std::vector<std::int64_t> c = {0, 0, 0, 0, 1, 1, 1, 1};
  const SuccessCurve curve = ComputeSuccessCurve(x, s, c, SmallConfig(200), CounterRng(2, 0));
  const SuccessBin& empty = curve.bins[2];
  EXPECT_EQ(empty.count, 0);
  EXPECT_EQ(empty.successes, 0);
  EXPECT_TRUE(IsNaN(empty.rate));
  EXPECT_TRUE(IsNaN(empty.wilson_lower));
  EXPECT_TRUE(IsNaN(empty.wilson_upper));
  EXPECT_TRUE(IsNaN(empty.bootstrap_lower));
  EXPECT_TRUE(IsNaN(empty.bootstrap_upper));
  EXPECT_EQ(empty.bootstrap_nonempty_resamples, 0);
  // No data at all: every bin is empty.
  const SuccessCurve none = ComputeSuccessCurve({}, {}, {}, SmallConfig(10), CounterRng(2, 0));
  for (const SuccessBin& b : none.bins) {
    EXPECT_EQ(b.count, 0);
    EXPECT_TRUE(IsNaN(b.rate));
    EXPECT_TRUE(IsNaN(b.bootstrap_lower));
  }
  EXPECT_EQ(none.num_clusters, 0);
}

TEST(BinningTest, RejectsBadInput) {
  const CounterRng rng(1, 0);
  EXPECT_THROW(ComputeSuccessCurve({1.0, 2.0}, {true}, {0, 1}, SmallConfig(), rng),
               std::invalid_argument);
  EXPECT_THROW(ComputeSuccessCurve({1.0}, {true}, {0, 1}, SmallConfig(), rng), std::invalid_argument);
  try {
    ComputeSuccessCurve({1.0, 17.0}, {true, false}, {0, 1}, SmallConfig(), rng);
    ADD_FAILURE() << "17 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("execution 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ComputeSuccessCurve({0.5}, {true}, {0}, SmallConfig(), rng), std::invalid_argument);
  SuccessCurveConfig bad = SmallConfig(-1);
  EXPECT_THROW(ComputeSuccessCurve({1.0}, {true}, {0}, bad, rng), std::invalid_argument);
  bad = SmallConfig();
  bad.confidence = 1.0;
  EXPECT_THROW(ComputeSuccessCurve({1.0}, {true}, {0}, bad, rng), std::invalid_argument);
  // lo and hi have no usable default.
  EXPECT_THROW(ComputeSuccessCurve({1.0}, {true}, {0}, SuccessCurveConfig{}, rng),
               std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// The cluster bootstrap.

// A synthetic study: `clusters` trajectories of `per_cluster` executions, x log-uniform in
// [1, 16], success probability falling with x and shifted per cluster.
struct Study {
  std::vector<double> x;
  std::vector<bool> success;
  std::vector<std::int64_t> cluster;
};
Study MakeStudy(int clusters, int per_cluster, std::uint64_t seed) {
  const CounterRng rng(seed, 7);
  Study s;
  for (int c = 0; c < clusters; ++c) {
    const double shift = rng.Uniform(static_cast<std::uint64_t>(c), 0, -0.25, 0.25);
    for (int e = 0; e < per_cluster; ++e) {
      const std::uint64_t i = static_cast<std::uint64_t>(c * per_cluster + e);
      const double x = rng.LogUniform(i, 1, 1.0, 16.0);
      const double p = std::clamp(0.9 - 0.2 * std::log2(x) + shift, 0.02, 0.98);
      s.x.push_back(x);
      s.success.push_back(rng.Uniform01(i, 2) < p);
      s.cluster.push_back(1000 + 3 * c);  // arbitrary, non-dense ids
    }
  }
  return s;
}

SuccessCurve Curve(const Study& s, std::uint64_t seed, int resamples = 400) {
  return ComputeSuccessCurve(s.x, s.success, s.cluster, SmallConfig(resamples), CounterRng(seed, 3));
}

// An independent, naive implementation of the documented bootstrap contract.
std::vector<std::pair<double, double>> ReferenceBand(const Study& s, const CounterRng& rng, int resamples) {
  const Log2BinAxis axis(1.0, 16.0, 4);
  std::map<std::int64_t, std::size_t> dense;
  for (const std::int64_t id : s.cluster) dense[id] = 0;
  std::size_t next = 0;
  for (auto& [id, d] : dense) d = next++;
  const std::size_t num_clusters = dense.size();
  std::vector<std::vector<double>> rates(4);
  for (int b = 0; b < resamples; ++b) {
    std::vector<double> count(4, 0.0);
    std::vector<double> succ(4, 0.0);
    for (std::size_t j = 0; j < num_clusters; ++j) {
      const double u = rng.Uniform01(static_cast<std::uint64_t>(b), j);
      const std::size_t pick = std::min(num_clusters - 1, static_cast<std::size_t>(u * num_clusters));
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (dense[s.cluster[i]] != pick) continue;
        const std::size_t bin = static_cast<std::size_t>(axis.BinOf(s.x[i]));
        count[bin] += 1.0;
        succ[bin] += s.success[i] ? 1.0 : 0.0;
      }
    }
    for (std::size_t bin = 0; bin < 4; ++bin) {
      if (count[bin] > 0) rates[bin].push_back(succ[bin] / count[bin]);
    }
  }
  std::vector<std::pair<double, double>> band;
  for (std::vector<double>& r : rates) {
    std::sort(r.begin(), r.end());
    const auto q = [&](double p) {
      const double pos = p * (static_cast<double>(r.size()) - 1.0);
      const std::size_t lo = static_cast<std::size_t>(pos);
      const std::size_t hi = std::min(lo + 1, r.size() - 1);
      return r[lo] + (pos - static_cast<double>(lo)) * (r[hi] - r[lo]);
    };
    band.emplace_back(r.empty() ? std::nan("") : q(0.025), r.empty() ? std::nan("") : q(0.975));
  }
  return band;
}

TEST(BinningBootstrapTest, FollowsTheDocumentedResamplingScheme) {
  const Study s = MakeStudy(12, 9, 5);
  const CounterRng rng(77, 3);
  const SuccessCurve curve = ComputeSuccessCurve(s.x, s.success, s.cluster, SmallConfig(300), rng);
  const auto band = ReferenceBand(s, rng, 300);
  for (std::size_t bin = 0; bin < 4; ++bin) {
    EXPECT_NEAR(curve.bins[bin].bootstrap_lower, band[bin].first, 1e-12) << bin;
    EXPECT_NEAR(curve.bins[bin].bootstrap_upper, band[bin].second, 1e-12) << bin;
    EXPECT_EQ(curve.bins[bin].bootstrap_nonempty_resamples, 300) << bin;
  }
}

TEST(BinningBootstrapTest, SameSeedSameBandOtherSeedOtherBand) {
  const Study s = MakeStudy(30, 20, 11);
  const SuccessCurve a = Curve(s, 42);
  const SuccessCurve b = Curve(s, 42);
  const SuccessCurve other = Curve(s, 43);
  bool any_difference = false;
  for (std::size_t i = 0; i < a.bins.size(); ++i) {
    EXPECT_EQ(a.bins[i].bootstrap_lower, b.bins[i].bootstrap_lower) << i;
    EXPECT_EQ(a.bins[i].bootstrap_upper, b.bins[i].bootstrap_upper) << i;
    any_difference |= a.bins[i].bootstrap_lower != other.bins[i].bootstrap_lower ||
                      a.bins[i].bootstrap_upper != other.bins[i].bootstrap_upper;
  }
  EXPECT_TRUE(any_difference) << "the seed does not reach the bootstrap";
}

TEST(BinningBootstrapTest, IndependentOfThreadCountAndExecutionOrder) {
  const Study s = MakeStudy(25, 16, 3);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const SuccessCurve one = Curve(s, 9);
  omp_set_num_threads(4);
  const SuccessCurve four = Curve(s, 9);
  omp_set_num_threads(saved);
  // The same executions in reverse order.
  Study reversed = s;
  std::reverse(reversed.x.begin(), reversed.x.end());
  std::reverse(reversed.success.begin(), reversed.success.end());
  std::reverse(reversed.cluster.begin(), reversed.cluster.end());
  const SuccessCurve rev = Curve(reversed, 9);
  for (std::size_t i = 0; i < one.bins.size(); ++i) {
    EXPECT_EQ(one.bins[i].bootstrap_lower, four.bins[i].bootstrap_lower) << i;
    EXPECT_EQ(one.bins[i].bootstrap_upper, four.bins[i].bootstrap_upper) << i;
    EXPECT_EQ(one.bins[i].bootstrap_lower, rev.bins[i].bootstrap_lower) << i;
    EXPECT_EQ(one.bins[i].bootstrap_upper, rev.bins[i].bootstrap_upper) << i;
  }
}

TEST(BinningBootstrapTest, BandContainsThePooledRate) {
  const Study s = MakeStudy(40, 25, 21);
  const SuccessCurve curve = Curve(s, 5, 1000);
  for (const SuccessBin& b : curve.bins) {
    ASSERT_GT(b.count, 100);
    EXPECT_EQ(b.bootstrap_nonempty_resamples, 1000);
    EXPECT_LE(b.bootstrap_lower, b.rate);
    EXPECT_GE(b.bootstrap_upper, b.rate);
    EXPECT_LT(b.bootstrap_lower, b.bootstrap_upper);
    EXPECT_GE(b.bootstrap_lower, 0.0);
    EXPECT_LE(b.bootstrap_upper, 1.0);
  }
}

TEST(BinningBootstrapTest, ClusteredBandIsWider) {
  // 200 executions in one bin, 100 successes: 70 of the first 100, 30 of the last 100.
  std::vector<double> x(200, 3.0);
  std::vector<bool> s(200);
  std::vector<std::int64_t> per_execution(200);
  std::vector<std::int64_t> two(200);
  for (int i = 0; i < 200; ++i) {
    const std::size_t u = static_cast<std::size_t>(i);
    s[u] = i < 100 ? (i < 70) : (i < 130);
    per_execution[u] = i;
    two[u] = i < 100 ? 0 : 1;
  }
  SuccessCurveConfig config = SmallConfig(1000);
  const SuccessBin independent =
      ComputeSuccessCurve(x, s, per_execution, config, CounterRng(8, 0)).bins[1];
  const SuccessBin clustered = ComputeSuccessCurve(x, s, two, config, CounterRng(8, 0)).bins[1];
  ASSERT_EQ(independent.count, 200);
  ASSERT_DOUBLE_EQ(independent.rate, 0.5);
  ASSERT_DOUBLE_EQ(clustered.rate, 0.5);
  const double independent_width = independent.bootstrap_upper - independent.bootstrap_lower;
  const double clustered_width = clustered.bootstrap_upper - clustered.bootstrap_lower;
  EXPECT_GT(clustered_width, 2.0 * independent_width);
  // Two clusters: a resample pools {0,0} (0.7), {0,1} (0.5) or {1,1} (0.3), each pure pair with
  // probability 1/4, so the 2.5 % and 97.5 % percentiles are exactly 0.3 and 0.7.
  EXPECT_DOUBLE_EQ(clustered.bootstrap_lower, 0.3);
  EXPECT_DOUBLE_EQ(clustered.bootstrap_upper, 0.7);
  // With independent executions the band is close to the binomial one (Wilson half-width 0.069).
  const double wilson_width = independent.wilson_upper - independent.wilson_lower;
  EXPECT_GT(independent_width, 0.8 * wilson_width);
  EXPECT_LT(independent_width, 1.2 * wilson_width);
}

TEST(BinningBootstrapTest, SingleClusterGivesADegenerateBand) {
  const std::vector<double> x = {1.0, 1.2, 1.4, 1.6};
  const std::vector<bool> s = {true, false, true, true};
  const SuccessBin b =
      ComputeSuccessCurve(x, s, {5, 5, 5, 5}, SmallConfig(50), CounterRng(1, 1)).bins[0];
  EXPECT_DOUBLE_EQ(b.bootstrap_lower, 0.75);
  EXPECT_DOUBLE_EQ(b.bootstrap_upper, 0.75);
  EXPECT_EQ(b.bootstrap_nonempty_resamples, 50);
}

TEST(BinningBootstrapTest, SparseBinUsesOnlyResamplesThatReachIt) {
  // Bin 3 holds only cluster 2's execution; it is in a resample iff cluster 2 is drawn.
  const std::vector<double> x = {1.0, 1.1, 2.5, 3.0, 10.0};
  const std::vector<bool> s = {true, false, true, false, true};
  const std::vector<std::int64_t> c = {0, 0, 1, 1, 2};
  const CounterRng rng(4, 4);
  const int resamples = 500;
  const SuccessCurve curve = ComputeSuccessCurve(x, s, c, SmallConfig(resamples), rng);
  int expected_nonempty = 0;
  for (int b = 0; b < resamples; ++b) {
    bool drawn = false;
    for (std::uint64_t j = 0; j < 3; ++j) {
      drawn |= std::min<std::size_t>(2, static_cast<std::size_t>(3.0 * rng.Uniform01(b, j))) == 2;
    }
    expected_nonempty += drawn ? 1 : 0;
  }
  EXPECT_EQ(curve.bins[3].bootstrap_nonempty_resamples, expected_nonempty);
  EXPECT_LT(expected_nonempty, resamples);  // 1 - (2/3)^3 = 70 % of resamples
  EXPECT_GT(expected_nonempty, 0);
  EXPECT_DOUBLE_EQ(curve.bins[3].bootstrap_lower, 1.0);
  EXPECT_DOUBLE_EQ(curve.bins[3].bootstrap_upper, 1.0);
}

// ---------------------------------------------------------------------------------------------
// 2-D grids.

SuccessGridConfig GridConfig() {
  SuccessGridConfig g;
  g.x_lo = 1.0;
  g.x_hi = 8.0;
  g.num_x_bins = 3;  // [1,2) [2,4) [4,8]
  g.y_lo = 1.0;
  g.y_hi = 4.0;
  g.num_y_bins = 2;  // [1,2) [2,4]
  return g;
}

TEST(Binning2dTest, HandComputedGrid) {
  const std::vector<double> x = {1.0, 2.0, 3.9, 8.0, 1.5, 4.0};
  const std::vector<double> y = {1.0, 1.0, 3.9, 4.0, 2.0, 1.9};
  const std::vector<bool> s = {true, false, true, true, false, false};
  const SuccessGrid g = ComputeSuccessGrid(x, y, s, GridConfig());
  EXPECT_EQ(g.num_x_bins, 3);
  EXPECT_EQ(g.num_y_bins, 2);
  EXPECT_EQ(g.x_edges, (std::vector<double>{1, 2, 4, 8}));
  EXPECT_EQ(g.y_edges, (std::vector<double>{1, 2, 4}));
  ASSERT_EQ(g.count.size(), 6u);
  EXPECT_EQ(g.index(2, 1), 5u);
  EXPECT_EQ(g.index(1, 0), 1u);
  // Cells: (0,0) <- (1,1) s; (1,0) <- (2,1) f; (1,1) <- (3.9,3.9) s; (2,1) <- (8,4) s;
  //        (0,1) <- (1.5,2) f; (2,0) <- (4,1.9) f.
  const std::vector<std::int64_t> count = {1, 1, 1, 1, 1, 1};
  const std::vector<std::int64_t> successes = {1, 0, 0, 0, 1, 1};
  EXPECT_EQ(g.count, count);
  EXPECT_EQ(g.successes, successes);
  EXPECT_DOUBLE_EQ(g.rate[g.index(0, 0)], 1.0);
  EXPECT_DOUBLE_EQ(g.rate[g.index(0, 1)], 0.0);
}

TEST(Binning2dTest, EmptyCellsAndOutOfRange) {
  const SuccessGrid g = ComputeSuccessGrid({3.0, 3.5}, {1.0, 1.5}, {true, false}, GridConfig());
  EXPECT_EQ(g.count[g.index(1, 0)], 2);
  EXPECT_DOUBLE_EQ(g.rate[g.index(1, 0)], 0.5);
  for (int ix = 0; ix < 3; ++ix) {
    for (int iy = 0; iy < 2; ++iy) {
      if (ix == 1 && iy == 0) continue;
      EXPECT_EQ(g.count[g.index(ix, iy)], 0);
      EXPECT_EQ(g.successes[g.index(ix, iy)], 0);
      EXPECT_TRUE(IsNaN(g.rate[g.index(ix, iy)]));
    }
  }
  EXPECT_THROW(ComputeSuccessGrid({3.0}, {5.0}, {true}, GridConfig()), std::invalid_argument);
  EXPECT_THROW(ComputeSuccessGrid({9.0}, {2.0}, {true}, GridConfig()), std::invalid_argument);
  EXPECT_THROW(ComputeSuccessGrid({3.0}, {2.0, 2.0}, {true}, GridConfig()), std::invalid_argument);
  EXPECT_THROW(ComputeSuccessGrid({3.0}, {2.0}, {true}, SuccessGridConfig{}), std::invalid_argument);
}

TEST(Binning2dTest, MarginalsMatchTheOneDimensionalCurve) {
  const Study s = MakeStudy(20, 30, 13);
  std::vector<double> y(s.x.size());
  const CounterRng rng(99, 0);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = rng.LogUniform(i, 0, 0.01, 1.0);
  SuccessGridConfig gc;
  gc.x_lo = 1.0;
  gc.x_hi = 16.0;
  gc.num_x_bins = 4;
  gc.y_lo = 0.01;
  gc.y_hi = 1.0;
  gc.num_y_bins = 7;
  const SuccessGrid g = ComputeSuccessGrid(s.x, y, s.success, gc);
  const SuccessCurve curve = Curve(s, 1, 0);
  std::int64_t total = 0;
  for (int ix = 0; ix < 4; ++ix) {
    std::int64_t count = 0;
    std::int64_t successes = 0;
    for (int iy = 0; iy < 7; ++iy) {
      count += g.count[g.index(ix, iy)];
      successes += g.successes[g.index(ix, iy)];
    }
    EXPECT_EQ(count, curve.bins[static_cast<std::size_t>(ix)].count) << ix;
    EXPECT_EQ(successes, curve.bins[static_cast<std::size_t>(ix)].successes) << ix;
    total += count;
  }
  EXPECT_EQ(total, 600);
}

}  // namespace
}  // namespace rcap
