#pragma once
// Joint-space reference trajectories (q_d, qd_d, qdd_d) sampled at the control rate.

#include <vector>

#include "planner/base/types.h"

namespace rcap {

struct ReferencePoint {
  Vector7 q = Vector7::Zero();    ///< rad
  Vector7 qd = Vector7::Zero();   ///< rad/s
  Vector7 qdd = Vector7::Zero();  ///< rad/s^2
};

struct JointMotionLimits {
  Vector7 velocity_rad_per_s = Vector7::Constant(0.5);
  Vector7 acceleration_rad_per_s2 = Vector7::Constant(1.0);
};

/// A reference at the control rate (one point per simulation step, 200 Hz at 5 ms).
/// points[k] is the setpoint commanded for the step that starts at t0 + k*dt, and equals the
/// profile evaluated at t0 + (k+1)*dt, so the last point is the segment's end (at rest).
struct Reference {
  double dt_s = 0.005;
  std::vector<ReferencePoint> points;

  double duration_s() const { return dt_s * static_cast<double>(points.size()); }
  /// Appends `other` (same dt) after this reference.
  void Append(const Reference& other);
};

/// Shortest rest-to-rest duration for the joint displacement `delta` under `limits` (s).
double MinimumDuration(const Vector7& delta_rad, const JointMotionLimits& limits);

/// Rest-to-rest, time-synchronized trapezoidal velocity profile from q_from to q_to. Every joint
/// starts and ends together; each joint uses its full acceleration limit and the cruise velocity
/// that makes it arrive at the common end time. `duration_s` is a lower bound: it is extended to
/// MinimumDuration() when the limits need longer and rounded up to whole control periods.
/// Throws std::invalid_argument on non-positive dt/limits or non-finite input.
Reference MakeSegment(const Vector7& q_from, const Vector7& q_to, double duration_s,
                      const JointMotionLimits& limits, double dt_s);

/// A constant reference that holds q for (at least) duration_s.
Reference MakeHold(const Vector7& q, double duration_s, double dt_s);

/// How a plan is executed: its reference followed by a hold of its last setpoint for hold_s (the
/// settle hold before success is judged; 0: none). Throws std::invalid_argument for an empty
/// reference with a hold.
Reference WithHold(const Reference& plan, double hold_s);

}  // namespace rcap
