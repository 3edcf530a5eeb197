// The one verdict: precedence, the strict goal threshold, and a set's worst failure.
#include "planner/sim/assess.h"

#include <gtest/gtest.h>

namespace rcap {
namespace {

ValidityConfig Bounds() {
  ValidityConfig v;
  v.torque_ratio_max = 1.0;
  v.penetration_max_m = 0.001;
  v.contact_force_max_N = 150.0;
  return v;
}

GoalConfig Goal() {
  GoalConfig g;
  g.threshold_m = 0.002;
  return g;
}

PropagationResult Inserted() {
  PropagationResult r;
  r.goal_distance_m = 0.0005;
  r.peak_torque_ratio = 0.5;
  r.max_penetration_m = 1e-5;
  r.peak_contact_force_N = 20.0;
  return r;
}

TEST(AssessTest, PrecedenceIsInstabilityTorquePenetrationContactForceThenGoal) {
  PropagationResult r = Inserted();
  EXPECT_EQ(Assess(r, Bounds(), Goal()), Failure::kNone);
  EXPECT_TRUE(InGoal(r, Goal()));
  r.goal_distance_m = 0.002;  // d* is strict
  EXPECT_FALSE(InGoal(r, Goal()));
  EXPECT_EQ(Assess(r, Bounds(), Goal()), Failure::kNotInserted);
  r.peak_contact_force_N = 150.5;
  EXPECT_EQ(Assess(r, Bounds(), Goal()), Failure::kContactForce);
  EXPECT_EQ(CheckValidity(r, Bounds()), Failure::kContactForce);
  r.max_penetration_m = 0.0011;
  EXPECT_EQ(Assess(r, Bounds(), Goal()), Failure::kPenetration);
  r.peak_torque_ratio = 1.01;
  EXPECT_EQ(Assess(r, Bounds(), Goal()), Failure::kTorqueLimit);
  r.instability = kNonFinite;
  EXPECT_EQ(Assess(r, Bounds(), Goal()), Failure::kInstability);
  r = Inserted();
  r.instability = kContactFull;
  EXPECT_FALSE(InGoal(r, Goal())) << "an unstable particle is never in the goal";
  // Values exactly at a bound are valid (bounds are "beyond").
  r = Inserted();
  r.peak_torque_ratio = 1.0;
  r.max_penetration_m = 0.001;
  r.peak_contact_force_N = 150.0;
  EXPECT_EQ(CheckValidity(r, Bounds()), Failure::kNone);
}

TEST(AssessTest, ASetGetsItsHighestPrecedenceFailure) {
  std::vector<PropagationResult> set(4, Inserted());
  EXPECT_EQ(CheckValidity(set, Bounds()), Failure::kNone);
  set[0].peak_contact_force_N = 500.0;
  set[3].max_penetration_m = 0.01;
  EXPECT_EQ(CheckValidity(set, Bounds()), Failure::kPenetration) << "penetration precedes contact force";
  set[2].peak_torque_ratio = 3.0;
  EXPECT_EQ(CheckValidity(set, Bounds()), Failure::kTorqueLimit);
  set[1].instability = kBadAcceleration;
  EXPECT_EQ(CheckValidity(set, Bounds()), Failure::kInstability);
}

}  // namespace
}  // namespace rcap
