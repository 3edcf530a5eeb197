#pragma once
// Plan (cluster) bootstrap of the difference between two methods' pooled success rates.

#include <cstdint>
#include <vector>

#include "planner/base/random.h"

namespace rcap {

/// One plan's executions.
struct PlanCount {
  std::int64_t successes = 0;
  std::int64_t trials = 0;
};

/// The pooled rate difference rate(A) - rate(B) and its percentile interval over a bootstrap that
/// resamples whole plans of each method (executions of one plan are correlated).
struct RateDifference {
  double difference = 0.0;
  double lower = 0.0;
  double upper = 0.0;
  int resamples = 0;
};

/// Resample r (0 <= r < resamples) draws |A| plans of A and |B| plans of B with replacement: draw j
/// of A picks plan floor(|A| Uniform01(r, j)) of key (seed, stream) `rng`, draw j of B plan
/// floor(|B| Uniform01(r, |A| + j)). The interval is the (1 -/+ confidence) / 2 percentiles of the
/// resampled differences (linear interpolation). A pure function of the counts and the key.
/// Throws std::invalid_argument for an empty method, a plan without trials, resamples < 1 or a
/// confidence outside (0, 1).
RateDifference BootstrapRateDifference(const std::vector<PlanCount>& a, const std::vector<PlanCount>& b,
                                       int resamples, const CounterRng& rng, double confidence = 0.95);

/// The paired bootstrap, for two runs whose plan j is the same trajectory (planned from the same
/// streams, e.g. two settings of one planner) replayed on the same draws: resample r draws n = |A| =
/// |B| plan indices with replacement, draw j index floor(n Uniform01(r, j)), and both rates are pooled
/// over the same resampled indices, so what the plans share (how hard their trajectory's streams
/// are) cancels: with equal trials per plan each resample is the mean of its per-plan differences.
/// Throws as
/// BootstrapRateDifference, and std::invalid_argument when |A| != |B|.
RateDifference BootstrapPairedRateDifference(const std::vector<PlanCount>& a, const std::vector<PlanCount>& b,
                                             int resamples, const CounterRng& rng, double confidence = 0.95);

}  // namespace rcap
