// GEAR: a gear with a 21 mm square opening placed onto a 20 mm square shaft (1 mm clearance), seated
// 15 mm deep. Dimensions, clearance under a 20 N push, the goal detector, the nominal placement.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "planner/sim/nominal_insertion.h"
#include "tests/support/peg_fixture.h"

namespace rcap {
namespace {

using testing::EndTip;
using testing::ParticleAt;
using testing::SitePosition;
using testing::TipAt;
using testing::TotalNormalForce;

class GearPhysicsTest : public testing::MujocoTest {
 protected:
  Scenario scenario_ = LoadScenario("gear");
  double dt_ = scenario_.model().opt.timestep;
  Eigen::Vector3d top_ = SitePosition(scenario_, "shaft_top");
  Eigen::Vector3d base_ = SitePosition(scenario_, "base_top");
  JointMotionLimits limits_ = scenario_.config().joint_limits;
};

TEST_F(GearPhysicsTest, RigidGearMakesAFourteenDimensionalState) {
  const mjModel& m = scenario_.model();
  EXPECT_FALSE(scenario_.elastic());
  EXPECT_EQ(scenario_.robot_dof(), 7);
  EXPECT_EQ(scenario_.object_dof(), 0);
  EXPECT_EQ(scenario_.actuation_dim(), 7);
  EXPECT_EQ(scenario_.state_dim(), 14);
  EXPECT_EQ(m.nv, 7);
  // The geometry the docs state: 1 mm clearance, shaft 20 mm above the seat, goal 15 mm down.
  const int shaft = mj_name2id(&m, mjOBJ_GEOM, "shaft");
  const int plate = mj_name2id(&m, mjOBJ_GEOM, "plate_px");
  ASSERT_GE(shaft, 0);
  ASSERT_GE(plate, 0);
  const double opening = 2 * (m.geom_pos[3 * plate] - m.geom_size[3 * plate]);
  EXPECT_NEAR(opening - 2 * m.geom_size[3 * shaft], 0.001, 1e-9);
  EXPECT_NEAR(top_.z() - base_.z(), 0.020, 1e-9);
  EXPECT_NEAR(top_.z() - SitePosition(scenario_, "gear_goal").z(), 0.015, 1e-9);
  // The start pose holds the gear's bottom face 20 mm above the shaft top, on its axis.
  const Eigen::Vector3d tip = SitePosition(scenario_, "gear_tip");
  EXPECT_NEAR((tip - (top_ + Eigen::Vector3d(0, 0, 0.020))).norm(), 0.0, 1e-5);
}

TEST_F(GearPhysicsTest, NominalPlacementReachesTheGoal) {
  ParticleSimulator sim(scenario_);
  // Entry surface (the shaft top) 15 mm above the goal site.
  const PropagationResult r =
      sim.Simulate(Particle{InitialState(scenario_), scenario_.NominalParams()}, MakeNominalInsertion(scenario_, 0.015));
  ASSERT_TRUE(r.stable());
  EXPECT_LT(r.goal_distance_m, scenario_.config().goal.threshold_m);
  EXPECT_LT(r.max_penetration_m, 1e-4);
  EXPECT_LT(r.peak_torque_ratio, scenario_.config().validity.torque_ratio_max);
  const Eigen::Vector3d tip = EndTip(scenario_, r, scenario_.NominalParams());
  std::printf("gear nominal: goal distance %.4f mm, depth %.2f mm down the shaft, lateral %.3f mm, peak torque "
              "ratio %.3f, max penetration %.4f mm\n",
              1e3 * r.goal_distance_m, 1e3 * (top_.z() - tip.z()), 1e3 * (tip - top_).head<2>().norm(),
              r.peak_torque_ratio, 1e3 * r.max_penetration_m);
}

TEST_F(GearPhysicsTest, PushedOntoTheSeatWith20N) {
  // The gear on the shaft, its bottom face 0.2 mm above the base plate, centred; the controller holds
  // there while an external 20 N pushes the gear down. The seat carries the push without sinking in.
  const Vector7 q = TipAt(scenario_, base_ + Eigen::Vector3d(0, 0, 0.0002));
  Particle p = ParticleAt(scenario_, q, scenario_.NominalParams());
  const mjModel& m = scenario_.model();
  testing::SetExternalForce(m, scenario_.part_body(), Eigen::Vector3d(0, 0, -20.0), &p);
  ParticleSimulator sim(scenario_);
  const PropagationResult r = sim.Simulate(p, MakeHold(q, 2.0, dt_));
  ASSERT_TRUE(r.stable());
  EXPECT_LT(r.max_penetration_m, 1e-4);
  const double gear_mass = m.body_subtreemass[scenario_.part_body()];
  // The controller's gravity compensation carries the gear's weight; its spring pulls back by the
  // 0.2 mm it is compressed. The seat carries the 20 N push.
  EXPECT_NEAR(TotalNormalForce(scenario_.model(), sim.data()), 20.0, 1.0);
  EXPECT_LT(EndTip(scenario_, r, p.params).z() - base_.z(), 1e-4);
  EXPECT_LT(r.goal_distance_m, scenario_.config().goal.threshold_m);
  std::printf("gear seat push: max penetration %.4f mm, total normal force %.2f N (gear %.3f kg)\n",
              1e3 * r.max_penetration_m, TotalNormalForce(scenario_.model(), sim.data()), gear_mass);
}

TEST_F(GearPhysicsTest, PushedSidewaysAgainstTheShaftWith20N) {
  // The gear 10 mm down the shaft, 0.3 mm off its axis in world +x (0.2 mm from touching, as the seat
  // push); 20 N along world +x presses the opening's wall onto the shaft's side: the gap closes, the
  // shaft does not sink into the gear. (From the centred pose the 0.5 mm run-up makes an impact:
  // 0.29 mm transient penetration, 0.01 mm at rest.)
  const Vector7 q = TipAt(scenario_, top_ + Eigen::Vector3d(0.0003, 0, -0.010));
  Particle p = ParticleAt(scenario_, q, scenario_.NominalParams());
  const mjModel& m = scenario_.model();
  testing::SetExternalForce(m, scenario_.part_body(), Eigen::Vector3d(20.0, 0, 0), &p);
  ParticleSimulator sim(scenario_);
  const PropagationResult r = sim.Simulate(p, MakeHold(q, 2.0, dt_));
  ASSERT_TRUE(r.stable());
  EXPECT_LT(r.max_penetration_m, 1e-4);
  const Eigen::Vector3d tip = EndTip(scenario_, r, p.params);
  EXPECT_NEAR(tip.x() - top_.x(), 0.0005, 1e-4) << "the opening's -x wall rests on the shaft";
  std::printf("gear side push: max penetration %.4f mm, gear centre %.3f mm off the axis\n", 1e3 * r.max_penetration_m,
              1e3 * (tip.x() - top_.x()));
}

TEST_F(GearPhysicsTest, GoalOnlyWhenTheGearIsOnTheShaft) {
  ParticleSimulator sim(scenario_);
  const Vector7 q0 = scenario_.config().initial_q_rad;
  // At the start the bottom face is 20 mm above the shaft top: 35 mm from the goal.
  const PropagationResult start =
      sim.Simulate(Particle{InitialState(scenario_), scenario_.NominalParams()}, MakeHold(q0, 0.2, dt_));
  EXPECT_NEAR(start.goal_distance_m, 0.035, 1e-3);
  EXPECT_TRUE(std::isnan(start.first_goal_time_s));
  // 4 mm off (beyond the 0.5 mm half clearance) the gear lands on the shaft top and stays there,
  // pressed toward 10 mm below it (about 7 N through the arm's compliance).
  const Vector7 q_above = TipAt(scenario_, top_ + Eigen::Vector3d(0, 0, 0.003));
  const Vector7 q_press = TipAt(scenario_, top_ - Eigen::Vector3d(0, 0, 0.010));
  Reference ref = MakeSegment(q0, q_above, 1.2, limits_, dt_);
  ref.Append(MakeSegment(q_above, q_press, 1.3, limits_, dt_));
  ref.Append(MakeHold(q_press, 1.0, dt_));
  ModelParams off = scenario_.NominalParams();
  off.offset_x_m = 0.004;
  const PropagationResult blocked = sim.Simulate(Particle{InitialState(scenario_), off}, ref);
  ASSERT_TRUE(blocked.stable());
  EXPECT_NEAR(EndTip(scenario_, blocked, off).z(), top_.z(), 1e-3) << "the gear should rest on the shaft top";
  EXPECT_GT(TotalNormalForce(scenario_.model(), sim.data()), 4.0) << "it is pressed onto the shaft";
  EXPECT_GT(blocked.goal_distance_m, 0.013);
  EXPECT_TRUE(std::isnan(blocked.first_goal_time_s));
  EXPECT_LT(blocked.max_penetration_m, 1e-4);
  // The same reference without the offset slides the gear down the shaft: the offset is what blocks it.
  const PropagationResult centred = sim.Simulate(Particle{InitialState(scenario_), scenario_.NominalParams()}, ref);
  EXPECT_NEAR(top_.z() - EndTip(scenario_, centred, scenario_.NominalParams()).z(), 0.010, 5e-4);
  // Beside the shaft, 50 mm off its axis at the goal depth (the teeth clear the shaft, the bottom face
  // is 5 mm above the base plate): deep enough, but not on the shaft.
  const Eigen::Vector3d beside = top_ + Eigen::Vector3d(0.050, 0, -0.015);
  const Vector7 q_beside = TipAt(scenario_, beside);
  const PropagationResult outside =
      sim.Simulate(ParticleAt(scenario_, q_beside, scenario_.NominalParams()), MakeHold(q_beside, 0.5, dt_));
  ASSERT_TRUE(outside.stable());
  EXPECT_NEAR(EndTip(scenario_, outside, scenario_.NominalParams()).z(), beside.z(), 1e-3);
  EXPECT_EQ(outside.peak_contact_force_N, 0.0);
  EXPECT_GT(outside.goal_distance_m, 0.045);
  EXPECT_TRUE(std::isnan(outside.first_goal_time_s));
  std::printf("gear goal distances: start %.2f mm, 4 mm offset on the shaft top %.2f mm, beside %.2f mm\n",
              1e3 * start.goal_distance_m, 1e3 * blocked.goal_distance_m, 1e3 * outside.goal_distance_m);
}

}  // namespace
}  // namespace rcap
