#include "planner/base/reference.h"

#include <gtest/gtest.h>

namespace rcap {
namespace {

constexpr double kDt = 0.005;

Vector7 Q(double a, double b, double c, double d, double e, double f, double g) {
  Vector7 q;
  q << a, b, c, d, e, f, g;
  return q;
}

TEST(ReferenceTest, SegmentEndsAtTargetAtRestAndRespectsLimits) {
  JointMotionLimits limits;
  limits.velocity_rad_per_s = Vector7::Constant(0.4);
  limits.acceleration_rad_per_s2 = Vector7::Constant(2.0);
  const Vector7 from = Q(0, 0.5, 0, -1.6, 0, 1.0, 0);
  const Vector7 to = Q(0.3, 0.4, -0.2, -1.2, 0.05, 1.3, -0.6);
  const Reference ref = MakeSegment(from, to, 0.1, limits, kDt);

  // Duration extended to the slowest joint: joint 7 moves 0.6 rad at 0.4 rad/s, 2 rad/s^2.
  const double expected = 0.6 / 0.4 + 0.4 / 2.0;
  EXPECT_NEAR(ref.duration_s(), expected, kDt + 1e-12);
  EXPECT_GE(ref.duration_s(), expected - 1e-12);

  EXPECT_EQ(ref.points.back().q, to);
  EXPECT_TRUE(ref.points.back().qd.isZero());
  Vector7 prev_q = from, prev_qd = Vector7::Zero();
  for (const ReferencePoint& p : ref.points) {
    EXPECT_LE(p.qd.cwiseAbs().maxCoeff(), 0.4 + 1e-9);
    EXPECT_LE(p.qdd.cwiseAbs().maxCoeff(), 2.0 + 1e-9);
    // Finite differences agree with the analytic derivatives (trapezoid: within a*dt).
    EXPECT_LE(((p.q - prev_q) / kDt - 0.5 * (p.qd + prev_qd)).cwiseAbs().maxCoeff(), 2.0 * kDt);
    EXPECT_LE(((p.qd - prev_qd) / kDt).cwiseAbs().maxCoeff(), 2.0 + 1e-6);
    prev_q = p.q;
    prev_qd = p.qd;
  }
}

TEST(ReferenceTest, JointsAreSynchronizedAndMonotone) {
  const Vector7 from = Vector7::Zero();
  const Vector7 to = Q(0.1, -0.2, 0.05, 0, 0.3, -0.01, 0.2);
  const Reference ref = MakeSegment(from, to, 2.0, JointMotionLimits{}, kDt);
  EXPECT_NEAR(ref.duration_s(), 2.0, 1e-12);  // the requested duration is feasible
  const size_t half = ref.points.size() / 2;
  for (int i = 0; i < kArmDof; ++i) {
    // Symmetric profile: halfway in time is halfway in space.
    EXPECT_NEAR(ref.points[half - 1].q[i], 0.5 * to[i], 1e-9) << "joint " << i;
    double last = 0.0;
    for (const ReferencePoint& p : ref.points) {
      EXPECT_GE(p.q[i] * (to[i] < 0 ? -1 : 1), last - 1e-15);
      last = p.q[i] * (to[i] < 0 ? -1 : 1);
    }
  }
}

TEST(ReferenceTest, ZeroMotionAndHold) {
  const Vector7 q = Q(0.1, 0.2, 0.3, -0.4, 0.5, 0.6, 0.7);
  const Reference still = MakeSegment(q, q, 0.05, JointMotionLimits{}, kDt);
  EXPECT_EQ(still.points.size(), 10u);
  for (const ReferencePoint& p : still.points) {
    EXPECT_EQ(p.q, q);
    EXPECT_TRUE(p.qd.isZero());
  }
  const Reference hold = MakeHold(q, 1.0, kDt);
  EXPECT_EQ(hold.points.size(), 200u);
  Reference both = still;
  both.Append(hold);
  EXPECT_EQ(both.points.size(), 210u);
  EXPECT_NEAR(both.duration_s(), 1.05, 1e-12);
}

TEST(ReferenceTest, RejectsBadInput) {
  const Vector7 q = Vector7::Zero();
  JointMotionLimits bad;
  bad.acceleration_rad_per_s2[3] = 0.0;
  EXPECT_THROW(MakeSegment(q, q, 1.0, bad, kDt), std::invalid_argument);
  EXPECT_THROW(MakeSegment(q, q, 1.0, JointMotionLimits{}, 0.0), std::invalid_argument);
  EXPECT_THROW(MakeSegment(q, Vector7::Constant(NAN), 1.0, JointMotionLimits{}, kDt), std::invalid_argument);
  EXPECT_THROW(MakeHold(q, -1.0, kDt), std::invalid_argument);
}

}  // namespace
}  // namespace rcap
