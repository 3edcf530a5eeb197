#include "stats/binning.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "planner/base/intervals.h"

namespace rcap {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// The q-quantile (0 <= q <= 1) of sorted, non-empty `v`, interpolating linearly between order
// statistics (position q * (m - 1), Hyndman & Fan type 7).
double SortedQuantile(const std::vector<double>& v, double q) {
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(pos));
  if (below + 1 >= v.size()) return v.back();
  const double frac = pos - static_cast<double>(below);
  return v[below] + frac * (v[below + 1] - v[below]);
}

// One cluster's executions in one bin.
struct ClusterBinCount {
  int bin;
  std::int64_t count;
  std::int64_t successes;
};

}  // namespace

Log2BinAxis::Log2BinAxis(double lo, double hi, int num_bins) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && lo > 0.0 && hi > lo)) {
    throw std::invalid_argument("Log2BinAxis: need finite 0 < lo < hi, got lo = " + Num(lo) +
                                ", hi = " + Num(hi));
  }
  if (num_bins < 1) {
    throw std::invalid_argument("Log2BinAxis: need num_bins >= 1, got " +
                                std::to_string(num_bins));
  }
  log2_lo_ = std::log2(lo);
  const double log2_width = std::log2(hi) - log2_lo_;
  bins_per_log2_unit_ = num_bins / log2_width;
  edges_.resize(static_cast<std::size_t>(num_bins) + 1);
  edges_.front() = lo;
  edges_.back() = hi;
  for (int i = 1; i < num_bins; ++i) {
    edges_[static_cast<std::size_t>(i)] = std::exp2(log2_lo_ + log2_width * i / num_bins);
  }
  for (std::size_t i = 1; i < edges_.size(); ++i) {
    if (!(edges_[i] > edges_[i - 1])) {
      throw std::invalid_argument("Log2BinAxis: " + std::to_string(num_bins) +
                                  " bins between " + Num(lo) + " and " + Num(hi) +
                                  " are narrower than double precision");
    }
  }
}

int Log2BinAxis::BinOf(double x) const {
  const int n = num_bins();
  const auto out_of_range = [&]() {
    return std::invalid_argument("value " + Num(x) + " is outside the bin range [" + Num(lo()) +
                                 ", " + Num(hi()) + "]");
  };
  if (!std::isfinite(x) || x <= 0.0) throw out_of_range();
  if (x < lo()) {
    if (x >= lo() * (1.0 - kBinEndRelativeTolerance)) return 0;
    throw out_of_range();
  }
  if (x > hi()) {
    if (x <= hi() * (1.0 + kBinEndRelativeTolerance)) return n - 1;
    throw out_of_range();
  }
  // A guess from the log, then exact comparisons against the stored edges, so that the edge rule
  // holds for the very doubles reported in edges().
  const double guess = std::floor((std::log2(x) - log2_lo_) * bins_per_log2_unit_);
  int bin = static_cast<int>(std::clamp(guess, 0.0, static_cast<double>(n - 1)));
  while (bin > 0 && x < edges_[static_cast<std::size_t>(bin)]) --bin;
  while (bin < n - 1 && x >= edges_[static_cast<std::size_t>(bin) + 1]) ++bin;
  return bin;
}

SuccessCurve ComputeSuccessCurve(const std::vector<double>& x, const std::vector<bool>& success,
                                 const std::vector<std::int64_t>& cluster,
                                 const SuccessCurveConfig& config, const CounterRng& rng) {
  if (x.size() != success.size() || x.size() != cluster.size()) {
    throw std::invalid_argument("ComputeSuccessCurve: x, success and cluster differ in length (" +
                                std::to_string(x.size()) + ", " + std::to_string(success.size()) +
                                ", " + std::to_string(cluster.size()) + ")");
  }
  if (config.bootstrap_resamples < 0) {
    throw std::invalid_argument("ComputeSuccessCurve: bootstrap_resamples must be >= 0, got " +
                                std::to_string(config.bootstrap_resamples));
  }
  if (!(config.confidence > 0.0 && config.confidence < 1.0)) {
    throw std::invalid_argument("ComputeSuccessCurve: confidence must be in (0, 1), got " +
                                Num(config.confidence));
  }
  const Log2BinAxis axis(config.lo, config.hi, config.num_bins);
  const int num_bins = axis.num_bins();
  const std::size_t n = x.size();

  // Bin every execution (this also validates every x) and count per bin.
  std::vector<int> bin_of(n);
  SuccessCurve curve;
  curve.bins.resize(static_cast<std::size_t>(num_bins));
  for (std::size_t i = 0; i < n; ++i) {
    try {
      bin_of[i] = axis.BinOf(x[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("ComputeSuccessCurve: execution " + std::to_string(i) + ": " +
                                  e.what());
    }
    SuccessBin& bin = curve.bins[static_cast<std::size_t>(bin_of[i])];
    ++bin.count;
    if (success[i]) ++bin.successes;
  }
  curve.num_executions = static_cast<std::int64_t>(n);
  for (int i = 0; i < num_bins; ++i) {
    SuccessBin& bin = curve.bins[static_cast<std::size_t>(i)];
    bin.left_edge = axis.edges()[static_cast<std::size_t>(i)];
    bin.right_edge = axis.edges()[static_cast<std::size_t>(i) + 1];
    curve.num_successes += bin.successes;
    if (bin.count == 0) continue;
    bin.rate = static_cast<double>(bin.successes) / static_cast<double>(bin.count);
    const RateInterval wilson = WilsonInterval(bin.successes, bin.count, config.confidence);
    bin.wilson_lower = wilson.lower;
    bin.wilson_upper = wilson.upper;
  }

  // Dense cluster numbers: rank of the id among the sorted distinct ids.
  std::vector<std::int64_t> ids(cluster);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  const std::size_t num_clusters = ids.size();
  curve.num_clusters = static_cast<std::int64_t>(num_clusters);
  const int num_resamples = config.bootstrap_resamples;
  if (num_resamples == 0 || num_clusters == 0) return curve;

  // Per-cluster bin counts in compressed rows: cluster c owns cells [offset[c], offset[c + 1]).
  std::vector<std::size_t> dense(n);
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) {
    dense[i] = static_cast<std::size_t>(
        std::lower_bound(ids.begin(), ids.end(), cluster[i]) - ids.begin());
    order[i] = i;
  }
  std::sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) {
    return dense[p] != dense[q] ? dense[p] < dense[q] : bin_of[p] < bin_of[q];
  });
  // Every cluster has at least one execution, so each offset is set in the loop.
  std::vector<ClusterBinCount> cells;
  std::vector<std::size_t> offset(num_clusters + 1, 0);
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t i = order[r];
    const bool new_cluster = r == 0 || dense[i] != dense[order[r - 1]];
    if (new_cluster) offset[dense[i]] = cells.size();
    if (new_cluster || cells.back().bin != bin_of[i]) cells.push_back({bin_of[i], 0, 0});
    ++cells.back().count;
    if (success[i]) ++cells.back().successes;
  }
  offset[num_clusters] = cells.size();

  // rates[b * num_bins + bin]: the bin's rate in resample b, NaN if the resample left it empty.
  std::vector<double> rates(static_cast<std::size_t>(num_resamples) *
                            static_cast<std::size_t>(num_bins));
  const double num_clusters_d = static_cast<double>(num_clusters);
#pragma omp parallel
  {
    std::vector<std::int64_t> count(static_cast<std::size_t>(num_bins));
    std::vector<std::int64_t> succ(static_cast<std::size_t>(num_bins));
#pragma omp for schedule(static)
    for (int b = 0; b < num_resamples; ++b) {
      std::fill(count.begin(), count.end(), 0);
      std::fill(succ.begin(), succ.end(), 0);
      for (std::size_t j = 0; j < num_clusters; ++j) {
        const double u = rng.Uniform01(static_cast<std::uint64_t>(b), j);
        const std::size_t pick =
            std::min(num_clusters - 1, static_cast<std::size_t>(u * num_clusters_d));
        for (std::size_t k = offset[pick]; k < offset[pick + 1]; ++k) {
          count[static_cast<std::size_t>(cells[k].bin)] += cells[k].count;
          succ[static_cast<std::size_t>(cells[k].bin)] += cells[k].successes;
        }
      }
      double* row = rates.data() + static_cast<std::size_t>(b) * static_cast<std::size_t>(num_bins);
      for (std::size_t i = 0; i < count.size(); ++i) {
        row[i] = count[i] > 0 ? static_cast<double>(succ[i]) / static_cast<double>(count[i]) : kNaN;
      }
    }
  }

  const double q_lower = 0.5 * (1.0 - config.confidence);
  const double q_upper = 0.5 * (1.0 + config.confidence);
  std::vector<double> column;
  column.reserve(static_cast<std::size_t>(num_resamples));
  for (int i = 0; i < num_bins; ++i) {
    column.clear();
    for (int b = 0; b < num_resamples; ++b) {
      const double r = rates[static_cast<std::size_t>(b) * static_cast<std::size_t>(num_bins) +
                             static_cast<std::size_t>(i)];
      if (!std::isnan(r)) column.push_back(r);
    }
    SuccessBin& bin = curve.bins[static_cast<std::size_t>(i)];
    bin.bootstrap_nonempty_resamples = static_cast<int>(column.size());
    if (column.empty()) continue;
    std::sort(column.begin(), column.end());
    bin.bootstrap_lower = SortedQuantile(column, q_lower);
    bin.bootstrap_upper = SortedQuantile(column, q_upper);
  }
  return curve;
}

SuccessGrid ComputeSuccessGrid(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<bool>& success, const SuccessGridConfig& config) {
  if (x.size() != y.size() || x.size() != success.size()) {
    throw std::invalid_argument("ComputeSuccessGrid: x, y and success differ in length (" +
                                std::to_string(x.size()) + ", " + std::to_string(y.size()) +
                                ", " + std::to_string(success.size()) + ")");
  }
  const Log2BinAxis x_axis(config.x_lo, config.x_hi, config.num_x_bins);
  const Log2BinAxis y_axis(config.y_lo, config.y_hi, config.num_y_bins);
  SuccessGrid grid;
  grid.num_x_bins = x_axis.num_bins();
  grid.num_y_bins = y_axis.num_bins();
  grid.x_edges = x_axis.edges();
  grid.y_edges = y_axis.edges();
  const std::size_t cells =
      static_cast<std::size_t>(grid.num_x_bins) * static_cast<std::size_t>(grid.num_y_bins);
  grid.count.assign(cells, 0);
  grid.successes.assign(cells, 0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    int ix = 0;
    int iy = 0;
    try {
      ix = x_axis.BinOf(x[i]);
      iy = y_axis.BinOf(y[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("ComputeSuccessGrid: execution " + std::to_string(i) + ": " +
                                  e.what());
    }
    ++grid.count[grid.index(ix, iy)];
    if (success[i]) ++grid.successes[grid.index(ix, iy)];
  }
  grid.rate.assign(cells, kNaN);
  for (std::size_t c = 0; c < cells; ++c) {
    if (grid.count[c] > 0) {
      grid.rate[c] = static_cast<double>(grid.successes[c]) / static_cast<double>(grid.count[c]);
    }
  }
  return grid;
}

}  // namespace rcap
