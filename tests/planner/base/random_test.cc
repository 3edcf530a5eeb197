#include "planner/base/random.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace rcap {
namespace {

TEST(RandomTest, DrawsArePureFunctionsOfTheirKey) {
  const CounterRng a(42, 7), b(42, 7), other_seed(43, 7), other_stream(42, 8);
  for (std::uint64_t i = 0; i < 100; ++i) {
    EXPECT_EQ(a.Bits(i, 0), b.Bits(i, 0));
    EXPECT_NE(a.Bits(i, 0), other_seed.Bits(i, 0));
    EXPECT_NE(a.Bits(i, 0), other_stream.Bits(i, 0));
    EXPECT_NE(a.Bits(i, 0), a.Bits(i, 1));
    EXPECT_NE(a.Bits(i, 3), a.Bits(i, 4));  // slots past one Philox block
  }
  // Order of evaluation does not matter.
  const double late = a.Uniform01(1000, 2);
  (void)a.Uniform01(5, 0);
  EXPECT_EQ(late, b.Uniform01(1000, 2));
}

TEST(RandomTest, UniformMomentsAndOpenInterval) {
  const CounterRng rng(1, 0);
  const int n = 200000;
  double sum = 0, sum2 = 0, lo = 1, hi = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform01(i, 0);
    sum += u;
    sum2 += u * u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_GT(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_NEAR(sum / n, 0.5, 4 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(sum2 / n - (sum / n) * (sum / n), 1.0 / 12, 2e-3);
}

TEST(RandomTest, LogUniformQuantiles) {
  const CounterRng rng(9, 3);
  const int n = 100000;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = rng.LogUniform(i, 0, 0.125, 8.0);
  std::sort(x.begin(), x.end());
  EXPECT_GE(x.front(), 0.125);
  EXPECT_LE(x.back(), 8.0);
  // log2 x is uniform on [-3, 3]: the p-quantile is 2^(-3 + 6p).
  for (double p : {0.1, 0.25, 0.5, 0.75, 0.9}) {
    EXPECT_NEAR(std::log2(x[static_cast<int>(p * n)]), -3.0 + 6.0 * p, 0.03) << "quantile " << p;
  }
  EXPECT_THROW(rng.LogUniform(0, 0, 0.0, 1.0), std::invalid_argument);
}

TEST(RandomTest, StreamIndexIsUniformAndForkable) {
  RandomStream s(5, 1);
  std::vector<int> counts(4, 0);
  for (int i = 0; i < 40000; ++i) ++counts[s.Index(4)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
  RandomStream fork = s;
  EXPECT_EQ(fork.Uniform01(), s.Uniform01());
  EXPECT_EQ(s.draws(), 40001u);
}

}  // namespace
}  // namespace rcap
