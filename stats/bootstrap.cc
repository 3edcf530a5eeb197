#include "stats/bootstrap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rcap {
namespace {

double Rate(const std::vector<PlanCount>& plans) {
  std::int64_t k = 0, n = 0;
  for (const PlanCount& p : plans) {
    k += p.successes;
    n += p.trials;
  }
  return static_cast<double>(k) / static_cast<double>(n);
}

double Percentile(const std::vector<double>& sorted, double q) {
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(sorted.size() - 1, lo + 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

RateDifference BootstrapRateDifference(const std::vector<PlanCount>& a, const std::vector<PlanCount>& b,
                                       int resamples, const CounterRng& rng, double confidence) {
  if (a.empty() || b.empty()) throw std::invalid_argument("BootstrapRateDifference: each method needs a plan");
  for (const auto* set : {&a, &b}) {
    for (const PlanCount& p : *set) {
      if (p.trials <= 0 || p.successes < 0 || p.successes > p.trials) {
        throw std::invalid_argument("BootstrapRateDifference: every plan needs 0 <= successes <= trials, trials > 0");
      }
    }
  }
  if (resamples < 1) throw std::invalid_argument("BootstrapRateDifference: resamples must be >= 1");
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument("BootstrapRateDifference: confidence in (0, 1)");
  RateDifference out;
  out.difference = Rate(a) - Rate(b);
  out.resamples = resamples;
  std::vector<double> diffs(resamples);
  const auto na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  for (int r = 0; r < resamples; ++r) {
    std::int64_t ka = 0, ta = 0, kb = 0, tb = 0;
    for (std::size_t j = 0; j < a.size(); ++j) {
      const PlanCount& p = a[std::min(a.size() - 1, static_cast<std::size_t>(na * rng.Uniform01(r, j)))];
      ka += p.successes;
      ta += p.trials;
    }
    for (std::size_t j = 0; j < b.size(); ++j) {
      const PlanCount& p = b[std::min(b.size() - 1, static_cast<std::size_t>(nb * rng.Uniform01(r, a.size() + j)))];
      kb += p.successes;
      tb += p.trials;
    }
    diffs[r] = static_cast<double>(ka) / static_cast<double>(ta) - static_cast<double>(kb) / static_cast<double>(tb);
  }
  std::sort(diffs.begin(), diffs.end());
  out.lower = Percentile(diffs, 0.5 * (1.0 - confidence));
  out.upper = Percentile(diffs, 0.5 * (1.0 + confidence));
  return out;
}

}  // namespace rcap
