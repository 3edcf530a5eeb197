#pragma once
// Binned success curves on log2 axes: per-bin success rates with Wilson intervals and a cluster
// bootstrap band (1-D), and per-cell success rates for heat maps (2-D).
//
// Bin-edge rule (both variants): bin i of an axis covers [edges[i], edges[i+1]), so a value exactly
// on an interior edge belongs to the bin on its right; the last bin is closed, [edges[n-1], hi],
// so x == hi is in the last bin. Values outside [lo, hi] are rejected with std::invalid_argument,
// except that values within a relative kBinEndRelativeTolerance of an end are taken as that end
// (this absorbs the rounding of exp2(log2(x)) in log-uniform samplers, which can land one ulp
// outside their range).

#include <cstdint>
#include <limits>
#include <vector>

#include "planner/base/random.h"

namespace rcap {

/// Values in [lo * (1 - tol), lo) count as lo and values in (hi, hi * (1 + tol)] count as hi.
inline constexpr double kBinEndRelativeTolerance = 1e-12;

/// `num_bins` bins equally spaced in log2(x) between lo and hi (x units, 0 < lo < hi):
/// edges[i] = 2^(log2 lo + i (log2 hi - log2 lo) / num_bins), with edges[0] = lo and
/// edges[num_bins] = hi exactly.
class Log2BinAxis {
 public:
  /// Throws std::invalid_argument unless 0 < lo < hi are finite, num_bins >= 1, and the edges are
  /// strictly increasing in double precision.
  Log2BinAxis(double lo, double hi, int num_bins);

  /// The bin holding `x` by the rule in this file's header comment. Throws std::invalid_argument
  /// for NaN, infinite, non-positive or out-of-range x (the message names x and [lo, hi]).
  int BinOf(double x) const;

  int num_bins() const { return static_cast<int>(edges_.size()) - 1; }
  double lo() const { return edges_.front(); }
  double hi() const { return edges_.back(); }
  /// The num_bins + 1 bin edges in x units, strictly increasing.
  const std::vector<double>& edges() const { return edges_; }

 private:
  std::vector<double> edges_;
  double log2_lo_;
  double bins_per_log2_unit_;
};

/// Settings of ComputeSuccessCurve.
struct SuccessCurveConfig {
  double lo = 0.0;       ///< left end of the axis in x units (> 0; no default: must be set)
  double hi = 0.0;       ///< right end of the axis in x units (> lo; must be set)
  int num_bins = 200;    ///< bins, equally spaced in log2(x)
  /// Cluster bootstrap resamples B (>= 0; 0 skips the bootstrap and leaves the band NaN).
  int bootstrap_resamples = 1000;
  /// Two-sided level of the Wilson intervals and of the bootstrap percentile band: 0.95 gives
  /// the 2.5 % and 97.5 % percentiles.
  double confidence = 0.95;
};

/// One bin of a success curve. Rates and bounds are NaN where the bin has no executions.
struct SuccessBin {
  double left_edge = 0.0;   ///< x units
  double right_edge = 0.0;  ///< x units
  std::int64_t count = 0;       ///< executions in the bin
  std::int64_t successes = 0;   ///< successful executions in the bin
  double rate = std::numeric_limits<double>::quiet_NaN();          ///< successes / count
  double wilson_lower = std::numeric_limits<double>::quiet_NaN();  ///< Wilson interval
  double wilson_upper = std::numeric_limits<double>::quiet_NaN();
  /// Percentile band of the bin's rate over the cluster bootstrap resamples in which the bin had
  /// at least one execution (a resample can leave a sparsely populated bin empty).
  double bootstrap_lower = std::numeric_limits<double>::quiet_NaN();
  double bootstrap_upper = std::numeric_limits<double>::quiet_NaN();
  int bootstrap_nonempty_resamples = 0;  ///< resamples the band was computed from
};

/// A binned success curve.
struct SuccessCurve {
  std::vector<SuccessBin> bins;
  std::int64_t num_executions = 0;
  std::int64_t num_successes = 0;
  std::int64_t num_clusters = 0;  ///< distinct cluster ids
};

/// Bins executions by their parameter value x[i] (x units, > 0) on a log2 axis and computes each
/// bin's success rate, Wilson interval and cluster bootstrap band. `success[i]` is execution i's
/// outcome and `cluster[i]` its cluster id (the plan / trajectory it ran): outcomes of one cluster
/// are correlated, so the bootstrap resamples whole clusters.
///
/// Bootstrap: the distinct cluster ids, sorted ascending, are numbered 0..C-1 (so the result does
/// not depend on the order of the executions). Resample b (0 <= b < B) draws C clusters with
/// replacement, draw j picking cluster floor(C * rng.Uniform01(b, j)); each bin's rate in resample
/// b pools the picked clusters' executions in that bin. The band is the (1 -/+ confidence) / 2
/// percentiles (linear interpolation between order statistics) of those rates. Every draw is
/// addressed by (b, j) in the counter-based `rng`, so the result is a pure function of the inputs
/// and `rng`'s (seed, stream), whatever the number of OpenMP threads. Memory: B * num_bins doubles.
///
/// Throws std::invalid_argument if the three vectors differ in length, if a value is out of range
/// (see the file comment), or if `config` is invalid.
SuccessCurve ComputeSuccessCurve(const std::vector<double>& x, const std::vector<bool>& success,
                                 const std::vector<std::int64_t>& cluster,
                                 const SuccessCurveConfig& config, const CounterRng& rng);

/// Settings of ComputeSuccessGrid: two log2 axes (x and y in their own units).
struct SuccessGridConfig {
  double x_lo = 0.0;    ///< must be set, > 0
  double x_hi = 0.0;    ///< must be set, > x_lo
  int num_x_bins = 50;
  double y_lo = 0.0;    ///< must be set, > 0
  double y_hi = 0.0;    ///< must be set, > y_lo
  int num_y_bins = 50;
};

/// Success counts on an num_x_bins x num_y_bins grid of log2 cells, stored row-major by y:
/// cell (ix, iy) is at index(ix, iy) = iy * num_x_bins + ix.
struct SuccessGrid {
  int num_x_bins = 0;
  int num_y_bins = 0;
  std::vector<double> x_edges;  ///< num_x_bins + 1 edges in x units
  std::vector<double> y_edges;  ///< num_y_bins + 1 edges in y units
  std::vector<std::int64_t> count;      ///< executions per cell
  std::vector<std::int64_t> successes;  ///< successful executions per cell
  std::vector<double> rate;             ///< successes / count, NaN for empty cells

  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(num_x_bins) +
           static_cast<std::size_t>(ix);
  }
};

/// Bins executions by two parameters (x[i], y[i]) on log2 axes, each with the 1-D edge rule, and
/// counts executions and successes per cell. Throws std::invalid_argument if the vectors differ in
/// length, a value is out of range, or `config` is invalid.
SuccessGrid ComputeSuccessGrid(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<bool>& success, const SuccessGridConfig& config);

}  // namespace rcap
