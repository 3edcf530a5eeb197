#pragma once
// Confidence intervals for a binomial success rate k/n.

#include <cstdint>

namespace rcap {

/// A closed interval [lower, upper] for a success rate, 0 <= lower <= upper <= 1.
struct RateInterval {
  double lower = 0.0;
  double upper = 1.0;
};

/// Wilson score interval for the success rate k/n at two-sided `confidence` (0 < confidence < 1),
/// with z the standard normal (1 + confidence) / 2 quantile:
///   centre = (k + z^2/2) / (n + z^2),  half = z / (n + z^2) * sqrt(k (n - k) / n + z^2 / 4).
/// k = 0 gives lower = 0 exactly and k = n gives upper = 1 exactly. Throws std::invalid_argument
/// unless 0 <= k <= n, n > 0 and 0 < confidence < 1.
RateInterval WilsonInterval(std::int64_t k, std::int64_t n, double confidence = 0.95);

/// Clopper-Pearson ("exact") interval for k/n at two-sided `confidence`, as R's binom.test:
/// lower = Beta(k, n - k + 1) quantile at alpha/2 (0 when k = 0), upper = Beta(k + 1, n - k)
/// quantile at 1 - alpha/2 (1 when k = n), alpha = 1 - confidence. Throws std::invalid_argument
/// unless 0 <= k <= n, n > 0 and 0 < confidence < 1.
RateInterval ClopperPearsonInterval(std::int64_t k, std::int64_t n, double confidence = 0.95);

/// The standard normal quantile z with P(|Z| <= z) = confidence, e.g. 1.959964 for 0.95. Throws
/// std::invalid_argument unless 0 < confidence < 1.
double TwoSidedNormalQuantile(double confidence);

}  // namespace rcap
