#include "stats/fisher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace rcap {
namespace {

// Counts must stay exactly representable in a double (lgamma works on doubles).
constexpr std::int64_t kMaxTotalCount = std::int64_t{1} << 53;

// The longest digit string accepted by ParseSuccessCount: 10^18 - 1 fits in an int64.
constexpr std::size_t kMaxDigits = 18;

// log of the binomial coefficient C(n, k), 0 <= k <= n.
double LogChoose(double n, double k) {
  return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
}

// log(sum(exp(v))) over the v in [first, last) with keep(v), shifted by their own maximum so that
// no term underflows before the logarithm; -inf if no v is kept.
template <typename Keep>
double LogSumExp(const double* first, const double* last, Keep keep) {
  double max_v = -std::numeric_limits<double>::infinity();
  for (const double* v = first; v != last; ++v) {
    if (keep(*v)) max_v = std::max(max_v, *v);
  }
  if (max_v == -std::numeric_limits<double>::infinity()) return max_v;
  double sum = 0.0;
  for (const double* v = first; v != last; ++v) {
    if (keep(*v)) sum += std::exp(*v - max_v);
  }
  return max_v + std::log(sum);
}

// Parses one side of "S/T": a non-empty string of decimal digits.
std::int64_t ParseCountField(const std::string& text, const std::string& field, const char* what) {
  const auto fail = [&](const std::string& why) {
    return std::invalid_argument("invalid success count '" + text + "': " + why +
                                 " (expected SUCCESSES/TRIALS, e.g. 23/30)");
  };
  if (field.empty()) throw fail(std::string("missing ") + what);
  if (!std::all_of(field.begin(), field.end(), [](char ch) { return ch >= '0' && ch <= '9'; })) {
    throw fail(std::string(what) + " '" + field + "' is not a non-negative integer");
  }
  if (field.size() > kMaxDigits) throw fail(std::string(what) + " '" + field + "' is too large");
  std::int64_t value = 0;
  for (const char ch : field) value = value * 10 + (ch - '0');
  return value;
}

}  // namespace

SuccessCount ParseSuccessCount(const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) {
    throw std::invalid_argument("invalid success count '" + text +
                                "': no '/' (expected SUCCESSES/TRIALS, e.g. 23/30)");
  }
  if (text.find('/', slash + 1) != std::string::npos) {
    throw std::invalid_argument("invalid success count '" + text +
                                "': more than one '/' (expected SUCCESSES/TRIALS, e.g. 23/30)");
  }
  SuccessCount count;
  count.successes = ParseCountField(text, text.substr(0, slash), "successes");
  count.trials = ParseCountField(text, text.substr(slash + 1), "trials");
  if (count.trials == 0) {
    throw std::invalid_argument("invalid success count '" + text + "': trials must be positive");
  }
  if (count.successes > count.trials) {
    throw std::invalid_argument("invalid success count '" + text + "': successes (" +
                                std::to_string(count.successes) + ") exceed trials (" +
                                std::to_string(count.trials) + ")");
  }
  return count;
}

FisherExactResult FisherExactTest(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d) {
  if (a < 0 || b < 0 || c < 0 || d < 0) {
    throw std::invalid_argument("FisherExactTest: counts must be non-negative, got [[" +
                                std::to_string(a) + ", " + std::to_string(b) + "], [" +
                                std::to_string(c) + ", " + std::to_string(d) + "]]");
  }
  if (a > kMaxTotalCount || b > kMaxTotalCount || c > kMaxTotalCount || d > kMaxTotalCount ||
      a + b + c + d > kMaxTotalCount) {
    throw std::invalid_argument("FisherExactTest: total count exceeds 2^53");
  }
  // Margins: row A has n_a trials, column "success" has k successes, out of n in total.
  const std::int64_t n_a = a + b;
  const std::int64_t n_b = c + d;
  const std::int64_t k = a + c;
  const std::int64_t n = n_a + n_b;
  // Support of X = A's successes given the margins.
  const std::int64_t x_min = std::max<std::int64_t>(0, k - n_b);
  const std::int64_t x_max = std::min(n_a, k);

  // log f(x) up to the constant -log C(n, n_a), which cancels on normalising by the total.
  std::vector<double> log_f(static_cast<std::size_t>(x_max - x_min + 1));
  for (std::int64_t x = x_min; x <= x_max; ++x) {
    log_f[static_cast<std::size_t>(x - x_min)] =
        LogChoose(static_cast<double>(k), static_cast<double>(x)) +
        LogChoose(static_cast<double>(n - k), static_cast<double>(n_a - x));
  }
  const double* begin = log_f.data();
  const double* end = begin + log_f.size();
  const double* at_a = begin + (a - x_min);
  const auto all = [](double) { return true; };
  const double log_total = LogSumExp(begin, end, all);
  const double log_less = LogSumExp(begin, at_a + 1, all);
  const double log_greater = LogSumExp(at_a, end, all);
  // Two-sided: every table at most (1 + 1e-7) times as likely as the observed one (f(a) included).
  const double log_threshold = *at_a + std::log1p(kFisherTwoSidedRelativeTolerance);
  const double log_two_sided =
      LogSumExp(begin, end, [log_threshold](double v) { return v <= log_threshold; });

  // Natural log of each p value relative to the total, clamped to p <= 1.
  const auto ln_p = [&](double log_sum) { return std::min(0.0, log_sum - log_total); };
  const double ln10 = std::log(10.0);
  FisherExactResult r;
  r.log10_p_two_sided = ln_p(log_two_sided) / ln10;
  r.log10_p_less = ln_p(log_less) / ln10;
  r.log10_p_greater = ln_p(log_greater) / ln10;
  r.p_two_sided = std::exp(ln_p(log_two_sided));
  r.p_less = std::exp(ln_p(log_less));
  r.p_greater = std::exp(ln_p(log_greater));
  return r;
}

FisherExactResult FisherExactTest(const SuccessCount& method_a, const SuccessCount& method_b) {
  for (const SuccessCount* s : {&method_a, &method_b}) {
    if (s->successes < 0 || s->trials < 0 || s->successes > s->trials) {
      throw std::invalid_argument("FisherExactTest: need 0 <= successes <= trials, got " +
                                  std::to_string(s->successes) + "/" + std::to_string(s->trials));
    }
  }
  return FisherExactTest(method_a.successes, method_a.failures(), method_b.successes,
                         method_b.failures());
}

}  // namespace rcap
