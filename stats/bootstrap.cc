#include "stats/bootstrap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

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

void CheckInputs(const char* what, const std::vector<PlanCount>& a, const std::vector<PlanCount>& b, int resamples,
                 double confidence) {
  const std::string name(what);
  if (a.empty() || b.empty()) throw std::invalid_argument(name + ": each method needs a plan");
  for (const auto* set : {&a, &b}) {
    for (const PlanCount& p : *set) {
      if (p.trials <= 0 || p.successes < 0 || p.successes > p.trials) {
        throw std::invalid_argument(name + ": every plan needs 0 <= successes <= trials, trials > 0");
      }
    }
  }
  if (resamples < 1) throw std::invalid_argument(name + ": resamples must be >= 1");
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument(name + ": confidence in (0, 1)");
}

RateDifference Summarize(const std::vector<PlanCount>& a, const std::vector<PlanCount>& b, std::vector<double> diffs,
                         double confidence) {
  RateDifference out;
  out.difference = Rate(a) - Rate(b);
  out.resamples = static_cast<int>(diffs.size());
  std::sort(diffs.begin(), diffs.end());
  out.lower = Percentile(diffs, 0.5 * (1.0 - confidence));
  out.upper = Percentile(diffs, 0.5 * (1.0 + confidence));
  return out;
}

}  // namespace

RateDifference BootstrapRateDifference(const std::vector<PlanCount>& a, const std::vector<PlanCount>& b,
                                       int resamples, const CounterRng& rng, double confidence) {
  CheckInputs("BootstrapRateDifference", a, b, resamples, confidence);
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
  return Summarize(a, b, std::move(diffs), confidence);
}

RateDifference BootstrapPairedRateDifference(const std::vector<PlanCount>& a, const std::vector<PlanCount>& b,
                                             int resamples, const CounterRng& rng, double confidence) {
  CheckInputs("BootstrapPairedRateDifference", a, b, resamples, confidence);
  if (a.size() != b.size()) {
    throw std::invalid_argument("BootstrapPairedRateDifference: paired methods need as many plans (" +
                                std::to_string(a.size()) + " against " + std::to_string(b.size()) + ")");
  }
  std::vector<double> diffs(resamples);
  const auto n = static_cast<double>(a.size());
  for (int r = 0; r < resamples; ++r) {
    std::int64_t ka = 0, ta = 0, kb = 0, tb = 0;
    for (std::size_t j = 0; j < a.size(); ++j) {
      const std::size_t k = std::min(a.size() - 1, static_cast<std::size_t>(n * rng.Uniform01(r, j)));
      ka += a[k].successes;
      ta += a[k].trials;
      kb += b[k].successes;
      tb += b[k].trials;
    }
    diffs[r] = static_cast<double>(ka) / static_cast<double>(ta) - static_cast<double>(kb) / static_cast<double>(tb);
  }
  return Summarize(a, b, std::move(diffs), confidence);
}

}  // namespace rcap
