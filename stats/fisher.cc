#include "stats/fisher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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

// log(exp(x) + exp(y)) without overflow; -inf + -inf = -inf.
double LogAddExp(double x, double y) {
  if (x == -std::numeric_limits<double>::infinity()) return y;
  if (y == -std::numeric_limits<double>::infinity()) return x;
  const double hi = std::max(x, y), lo = std::min(x, y);
  return hi + std::log1p(std::exp(lo - hi));
}

// Terms more than this many natural-log units below the largest term of a sum change it by less than
// e^-700 relative: far below double precision, so a walk along a decreasing tail stops there.
constexpr double kNegligibleLog = 700.0;

// The hypergeometric log-probabilities of A's successes x given the margins (up to a constant that
// cancels), and sums over ranges of x. The distribution is unimodal, so every sum is a walk from its
// largest term along a decreasing run that stops once the terms are negligible: memory is constant and
// time grows with the distribution's width (about its standard deviation), not with the counts.
class Hypergeometric {
 public:
  Hypergeometric(std::int64_t n_a, std::int64_t k, std::int64_t n) : n_a_(n_a), k_(k), n_(n) {
    x_min_ = std::max<std::int64_t>(0, k - (n - n_a));
    x_max_ = std::min(n_a, k);
    // The mode, floor((k + 1)(n_a + 1) / (n + 2)), in long double to avoid overflow, then checked.
    const long double m = std::floor(static_cast<long double>(k + 1) * static_cast<long double>(n_a + 1) /
                                     static_cast<long double>(n + 2));
    mode_ = std::clamp(static_cast<std::int64_t>(m), x_min_, x_max_);
    while (mode_ < x_max_ && LogF(mode_ + 1) > LogF(mode_)) ++mode_;
    while (mode_ > x_min_ && LogF(mode_ - 1) > LogF(mode_)) --mode_;
  }
  std::int64_t x_min() const { return x_min_; }
  std::int64_t x_max() const { return x_max_; }
  std::int64_t mode() const { return mode_; }

  double LogF(std::int64_t x) const {
    return LogChoose(static_cast<double>(k_), static_cast<double>(x)) +
           LogChoose(static_cast<double>(n_ - k_), static_cast<double>(n_a_ - x));
  }

  /// log of the sum of f(x) for x = from, from + step, ... up to `to` (inclusive; empty if `from` lies
  /// beyond `to`), where f decreases along the walk (it starts at or beyond the mode).
  double Walk(std::int64_t from, int step, std::int64_t to) const {
    if ((step > 0 && from > to) || (step < 0 && from < to)) return -std::numeric_limits<double>::infinity();
    const double first = LogF(from);
    double sum = 0.0;  // relative to exp(first)
    for (std::int64_t x = from;; x += step) {
      const double v = LogF(x) - first;
      if (v < -kNegligibleLog) break;
      sum += std::exp(v);
      if (x == to) break;
    }
    return first + std::log(sum);
  }

  /// log of the sum of f(x) over x <= a (`upper` false) or x >= a (`upper` true).
  double Tail(std::int64_t a, bool upper) const {
    if (!upper) {
      return a < mode_ ? Walk(a, -1, x_min_) : LogAddExp(Walk(mode_, -1, x_min_), Walk(mode_ + 1, +1, a));
    }
    return a > mode_ ? Walk(a, +1, x_max_) : LogAddExp(Walk(mode_, +1, x_max_), Walk(mode_ - 1, -1, a));
  }

  double LogTotal() const { return LogAddExp(Walk(mode_, -1, x_min_), Walk(mode_ + 1, +1, x_max_)); }

  /// log of the sum of f(x) over every x with log f(x) <= threshold: the two tails beyond the points
  /// where the unimodal f falls to the threshold (found by bisection on each monotone side).
  double AtMost(double threshold) const {
    if (LogF(mode_) <= threshold) return LogTotal();
    double sum = -std::numeric_limits<double>::infinity();
    if (LogF(x_min_) <= threshold) {  // largest x in [x_min, mode) with f(x) <= threshold
      std::int64_t lo = x_min_, hi = mode_;
      while (hi - lo > 1) {
        const std::int64_t mid = lo + (hi - lo) / 2;
        (LogF(mid) <= threshold ? lo : hi) = mid;
      }
      sum = LogAddExp(sum, Walk(lo, -1, x_min_));
    }
    if (LogF(x_max_) <= threshold) {  // smallest x in (mode, x_max] with f(x) <= threshold
      std::int64_t lo = mode_, hi = x_max_;
      while (hi - lo > 1) {
        const std::int64_t mid = lo + (hi - lo) / 2;
        (LogF(mid) <= threshold ? hi : lo) = mid;
      }
      sum = LogAddExp(sum, Walk(hi, +1, x_max_));
    }
    return sum;
  }

 private:
  std::int64_t n_a_, k_, n_;
  std::int64_t x_min_ = 0, x_max_ = 0, mode_ = 0;
};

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
  const Hypergeometric h(n_a, k, n);
  const double log_total = h.LogTotal();
  const double log_less = h.Tail(a, /*upper=*/false);
  const double log_greater = h.Tail(a, /*upper=*/true);
  // Two-sided: every table at most (1 + 1e-7) times as likely as the observed one (f(a) included).
  const double log_two_sided = h.AtMost(h.LogF(a) + std::log1p(kFisherTwoSidedRelativeTolerance));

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
