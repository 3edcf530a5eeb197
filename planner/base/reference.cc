#include "planner/base/reference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rcap {
namespace {

int StepsFor(double duration_s, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) throw std::invalid_argument("dt_s must be positive");
  if (!(duration_s >= 0.0) || !std::isfinite(duration_s)) {
    throw std::invalid_argument("duration_s must be finite and non-negative");
  }
  return std::max(1, static_cast<int>(std::ceil(duration_s / dt_s - 1e-9)));
}

void CheckLimits(const JointMotionLimits& limits) {
  if (!(limits.velocity_rad_per_s.array() > 0.0).all() ||
      !(limits.acceleration_rad_per_s2.array() > 0.0).all() ||
      !limits.velocity_rad_per_s.allFinite() || !limits.acceleration_rad_per_s2.allFinite()) {
    throw std::invalid_argument("joint velocity and acceleration limits must be positive and finite");
  }
}

// Shortest rest-to-rest time of one joint moving `dist` >= 0.
double JointMinimumTime(double dist, double v_max, double a_max) {
  if (dist * a_max >= v_max * v_max) return dist / v_max + v_max / a_max;  // trapezoid
  return 2.0 * std::sqrt(dist / a_max);                                   // triangle
}

}  // namespace

void Reference::Append(const Reference& other) {
  if (!points.empty() && other.dt_s != dt_s) throw std::invalid_argument("Append: dt mismatch");
  if (points.empty()) dt_s = other.dt_s;
  points.insert(points.end(), other.points.begin(), other.points.end());
}

double MinimumDuration(const Vector7& delta_rad, const JointMotionLimits& limits) {
  CheckLimits(limits);
  double t = 0.0;
  for (int i = 0; i < kArmDof; ++i) {
    t = std::max(t, JointMinimumTime(std::abs(delta_rad[i]), limits.velocity_rad_per_s[i],
                                     limits.acceleration_rad_per_s2[i]));
  }
  return t;
}

Reference MakeSegment(const Vector7& q_from, const Vector7& q_to, double duration_s,
                      const JointMotionLimits& limits, double dt_s) {
  if (!q_from.allFinite() || !q_to.allFinite()) throw std::invalid_argument("non-finite joint target");
  const Vector7 delta = q_to - q_from;
  const int n = StepsFor(std::max(duration_s, MinimumDuration(delta, limits)), dt_s);
  const double T = n * dt_s;

  // Per joint: acceleration a, cruise velocity v with dist = v (T - v/a), acceleration time v/a.
  Vector7 accel, cruise, sign;
  for (int i = 0; i < kArmDof; ++i) {
    const double dist = std::abs(delta[i]);
    const double a = limits.acceleration_rad_per_s2[i];
    const double disc = std::max(0.0, a * a * T * T - 4.0 * a * dist);
    accel[i] = a;
    cruise[i] = 0.5 * (a * T - std::sqrt(disc));
    sign[i] = delta[i] < 0.0 ? -1.0 : 1.0;
  }

  Reference ref;
  ref.dt_s = dt_s;
  ref.points.resize(n);
  for (int k = 0; k < n; ++k) {
    const double t = (k + 1) * dt_s;
    ReferencePoint& p = ref.points[k];
    for (int i = 0; i < kArmDof; ++i) {
      const double a = accel[i], v = cruise[i], ta = v / a;
      double s, sd, sdd;
      if (v <= 0.0) {
        s = sd = sdd = 0.0;
      } else if (t < ta) {
        s = 0.5 * a * t * t, sd = a * t, sdd = a;
      } else if (t <= T - ta) {
        s = 0.5 * a * ta * ta + v * (t - ta), sd = v, sdd = 0.0;
      } else {
        const double r = std::max(0.0, T - t);
        s = std::abs(delta[i]) - 0.5 * a * r * r, sd = a * r, sdd = -a;
      }
      p.q[i] = q_from[i] + sign[i] * s;
      p.qd[i] = sign[i] * sd;
      p.qdd[i] = sign[i] * sdd;
    }
  }
  // The end point is exact and at rest.
  ref.points.back().q = q_to;
  ref.points.back().qd.setZero();
  ref.points.back().qdd.setZero();
  return ref;
}

Reference MakeHold(const Vector7& q, double duration_s, double dt_s) {
  if (!q.allFinite()) throw std::invalid_argument("non-finite joint target");
  Reference ref;
  ref.dt_s = dt_s;
  ReferencePoint p;
  p.q = q;
  ref.points.assign(StepsFor(duration_s, dt_s), p);
  return ref;
}

Reference WithHold(const Reference& plan, double hold_s) {
  Reference ref = plan;
  if (hold_s > 0.0) {
    if (ref.points.empty()) throw std::invalid_argument("a plan with an empty reference cannot be executed");
    ref.Append(MakeHold(ref.points.back().q, hold_s, ref.dt_s));
  }
  return ref;
}

}  // namespace rcap
