#include "planner/sim/ik.h"

#include <gtest/gtest.h>

#include "planner/base/random.h"
#include "tests/support/peg_fixture.h"

namespace rcap {
namespace {

class IkTest : public testing::MujocoTest {
 protected:
  Scenario scenario_ = LoadScenario("peg");
};

TEST_F(IkTest, RoundTripsForwardKinematicsNearTheStartPose) {
  IkSolver ik(scenario_.model(), scenario_.tip_site());
  const Vector7 q0 = scenario_.config().initial_q_rad;
  const CounterRng rng(17, 0);
  for (int trial = 0; trial < 20; ++trial) {
    Vector7 q = q0;
    for (int i = 0; i < kArmDof; ++i) q[i] += rng.Uniform(trial, i, -0.15, 0.15);
    const Pose target = ik.Forward(q);
    const IkResult r = ik.Solve(target, q0);
    ASSERT_TRUE(r.converged) << "trial " << trial << " error " << r.position_error_m;
    const Pose reached = ik.Forward(r.q);
    EXPECT_LT((reached.position_m - target.position_m).norm(), 1e-5);
    EXPECT_LT(RotationError(target.rotation, reached.rotation).norm(), 1e-4);
  }
}

TEST_F(IkTest, CartesianMoveOfTheTip) {
  IkSolver ik(scenario_.model(), scenario_.tip_site());
  const Vector7 q0 = scenario_.config().initial_q_rad;
  Pose target = ik.Forward(q0);
  // The start pose points the tip straight down.
  EXPECT_NEAR(target.rotation(2, 2), -1.0, 1e-4);
  target.position_m += Eigen::Vector3d(0.01, -0.02, -0.03);
  const IkResult r = ik.Solve(target, q0);
  ASSERT_TRUE(r.converged);
  EXPECT_LT((ik.Forward(r.q).position_m - target.position_m).norm(), 1e-5);
}

TEST_F(IkTest, UnreachableTargetStaysWithinJointLimits) {
  IkSolver ik(scenario_.model(), scenario_.tip_site());
  const Vector7 q0 = scenario_.config().initial_q_rad;
  Pose target = ik.Forward(q0);
  target.position_m = Eigen::Vector3d(3.0, 0.0, 0.5);  // 3 m away: out of reach
  const IkResult r = ik.Solve(target, q0);
  EXPECT_FALSE(r.converged);
  const mjModel& m = scenario_.model();
  for (int i = 0; i < kArmDof; ++i) {
    EXPECT_GE(r.q[i], m.jnt_range[2 * i]);
    EXPECT_LE(r.q[i], m.jnt_range[2 * i + 1]);
  }
  EXPECT_GT(r.position_error_m, 1.5);
}

}  // namespace
}  // namespace rcap
