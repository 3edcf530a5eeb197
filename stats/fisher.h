#pragma once
// Fisher's exact test on a 2x2 table of successes and failures, computed in log space.

#include <cstdint>
#include <string>

namespace rcap {

/// A success count: `successes` out of `trials` executions, 0 <= successes <= trials.
struct SuccessCount {
  std::int64_t successes = 0;
  std::int64_t trials = 0;

  std::int64_t failures() const { return trials - successes; }
};

/// Parses "23/30" (successes/trials) into a SuccessCount. The text must be two non-negative decimal
/// integers separated by one '/', with nothing else (no spaces, signs or exponents), and
/// 0 <= successes <= trials, trials > 0. Throws std::invalid_argument quoting `text` and naming the
/// problem otherwise ("23/", "31/30", "-1/5", "a/b", "0/0").
SuccessCount ParseSuccessCount(const std::string& text);

/// The result of Fisher's exact test on the table [[a, b], [c, d]] (rows = method A, method B;
/// columns = successes, failures). The test conditions on all margins; the statistic is `a`, the
/// number of A's successes, which is hypergeometric under the null of equal success rates.
///
/// Each p value comes with its base-10 logarithm, computed in log space: for counts in the
/// thousands a p value can be below the smallest double, in which case `p_*` is 0 while
/// `log10_p_*` is still finite and accurate. p values are clamped to at most 1 (log10 to <= 0).
struct FisherExactResult {
  /// Two-sided (R's fisher.test rule): the sum of the probabilities f(x) of all tables with
  /// f(x) <= f(a) * (1 + 1e-7), i.e. tables at most as likely as the observed one.
  double p_two_sided = 1.0;
  /// One-sided, alternative "A worse than B" (R's alternative = "less", odds ratio < 1):
  /// P(X <= a).
  double p_less = 1.0;
  /// One-sided, alternative "A better than B" (R's alternative = "greater", odds ratio > 1):
  /// P(X >= a).
  double p_greater = 1.0;
  double log10_p_two_sided = 0.0;  ///< log10 of p_two_sided
  double log10_p_less = 0.0;       ///< log10 of p_less
  double log10_p_greater = 0.0;    ///< log10 of p_greater
};

/// Relative tolerance of the two-sided rule (R's fisher.test uses 1 + 1e-7): tables whose
/// probability exceeds the observed one by less than this fraction count as "as extreme".
inline constexpr double kFisherTwoSidedRelativeTolerance = 1e-7;

/// Fisher's exact test on [[a, b], [c, d]] (rows = A, B; columns = successes, failures). All
/// counts must be >= 0 (throws std::invalid_argument otherwise); empty rows or columns are fine
/// (every p value is then 1). The hypergeometric log-probabilities use std::lgamma and are summed
/// with log-sum-exp over the whole support, so the cost is O(min(a + b, a + c)) and any counts that
/// fit in a double's integer range give finite log10 p values.
FisherExactResult FisherExactTest(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d);

/// Fisher's exact test of method A against method B: the table
/// [[A.successes, A.failures()], [B.successes, B.failures()]]. Throws std::invalid_argument if a
/// count is negative or successes > trials.
FisherExactResult FisherExactTest(const SuccessCount& method_a, const SuccessCount& method_b);

}  // namespace rcap
