#include "planner/base/intervals.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/special_functions/beta.hpp>

namespace rcap {
namespace {

void CheckRateArguments(const char* who, std::int64_t k, std::int64_t n, double confidence) {
  if (n <= 0) {
    throw std::invalid_argument(std::string(who) + ": need n > 0 trials, got n = " +
                                std::to_string(n));
  }
  if (k < 0 || k > n) {
    throw std::invalid_argument(std::string(who) + ": need 0 <= k <= n, got k = " +
                                std::to_string(k) + ", n = " + std::to_string(n));
  }
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument(std::string(who) + ": confidence must be in (0, 1), got " +
                                std::to_string(confidence));
  }
}

}  // namespace

double TwoSidedNormalQuantile(double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("TwoSidedNormalQuantile: confidence must be in (0, 1), got " +
                                std::to_string(confidence));
  }
  const boost::math::normal_distribution<double> standard_normal(0.0, 1.0);
  return boost::math::quantile(standard_normal, 0.5 + 0.5 * confidence);
}

RateInterval WilsonInterval(std::int64_t k, std::int64_t n, double confidence) {
  CheckRateArguments("WilsonInterval", k, n, confidence);
  const double z = TwoSidedNormalQuantile(confidence);
  const double z2 = z * z;
  const double kd = static_cast<double>(k);
  const double nd = static_cast<double>(n);
  const double centre = (kd + 0.5 * z2) / (nd + z2);
  const double half = z / (nd + z2) * std::sqrt(kd * (nd - kd) / nd + 0.25 * z2);
  RateInterval r;
  r.lower = k == 0 ? 0.0 : std::clamp(centre - half, 0.0, 1.0);
  r.upper = k == n ? 1.0 : std::clamp(centre + half, 0.0, 1.0);
  return r;
}

RateInterval ClopperPearsonInterval(std::int64_t k, std::int64_t n, double confidence) {
  CheckRateArguments("ClopperPearsonInterval", k, n, confidence);
  const double alpha = 1.0 - confidence;
  const double kd = static_cast<double>(k);
  const double nd = static_cast<double>(n);
  RateInterval r;
  r.lower = k == 0 ? 0.0 : boost::math::ibeta_inv(kd, nd - kd + 1.0, 0.5 * alpha);
  r.upper = k == n ? 1.0 : boost::math::ibeta_inv(kd + 1.0, nd - kd, 1.0 - 0.5 * alpha);
  return r;
}

}  // namespace rcap
