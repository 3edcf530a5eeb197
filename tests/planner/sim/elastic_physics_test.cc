// ELASTIC: a wire of eight capsules with 2-DoF joints (46-D state) into a round hole with 2 mm
// clearance. Dimensions, stability over the whole (k, d) box, clearance, goal and nominal insertion.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "tests/support/shell.h"

#include "planner/sim/nominal_insertion.h"
#include "tests/support/peg_fixture.h"

namespace rcap {
namespace {

using testing::EndTip;
using testing::ParticleAt;
using testing::SitePosition;
using testing::TipAt;
using testing::TotalNormalForce;

class ElasticPhysicsTest : public testing::MujocoTest {
 protected:
  Scenario scenario_ = LoadScenario("elastic");
  double dt_ = scenario_.model().opt.timestep;
  Eigen::Vector3d top_ = SitePosition(scenario_, "hole_top");
};

TEST_F(ElasticPhysicsTest, EightTwoDofJointsMakeA46DimensionalState) {
  const mjModel& m = scenario_.model();
  EXPECT_TRUE(scenario_.elastic());
  EXPECT_EQ(scenario_.part_joints().size(), 16u);
  EXPECT_EQ(m.nv, 23);
  EXPECT_EQ(2 * (m.nq + m.nv) / 2, 46);
  for (int j : scenario_.part_joints()) EXPECT_EQ(m.jnt_type[j], mjJNT_HINGE);
  // The scenario's whole (k, d) box satisfies the Euler bound d > k dt / 2.
  const ScenarioConfig& c = scenario_.config();
  EXPECT_GT(c.damping_Nms_per_rad->eval_min, c.stiffness_Nm_per_rad->eval_max * dt_ / 2);
  // Parameters reach the model: every wire hinge gets the particle's k and d.
  ModelParams p = scenario_.NominalParams();
  p.stiffness_Nm_per_rad = 3.0;
  p.damping_Nms_per_rad = 0.5;
  UniqueMjModel copy = CopyModel(m);
  scenario_.ApplyParams(p, copy.get());
  for (int j : scenario_.part_joints()) {
    EXPECT_EQ(copy->jnt_stiffness[j], 3.0);
    EXPECT_EQ(copy->dof_damping[copy->jnt_dofadr[j]], 0.5);
  }
}

TEST_F(ElasticPhysicsTest, NominalInsertionReachesTheGoal) {
  ParticleSimulator sim(scenario_);
  const PropagationResult r =
      sim.Simulate(Particle{InitialState(scenario_), scenario_.NominalParams()}, MakeNominalInsertion(scenario_, 0.02));
  ASSERT_TRUE(r.stable());
  EXPECT_LT(r.goal_distance_m, scenario_.config().goal.threshold_m);
  EXPECT_LT(r.max_penetration_m, 1e-4);
  EXPECT_LT(r.peak_torque_ratio, scenario_.config().validity.torque_ratio_max);
}

TEST_F(ElasticPhysicsTest, TheWireSelfAlignsWithinTheClearance) {
  // The straight-down insertion succeeds with offsets of 1.5 mm (beyond the 1 mm radial clearance):
  // the round capsule end above the nose acts as a chamfer and the compliant wire follows the hole.
  ParticleSimulator sim(scenario_);
  const Reference ref = MakeNominalInsertion(scenario_, 0.02);
  for (double offset : {0.0015, -0.0015}) {
    ModelParams p = scenario_.NominalParams();
    p.offset_x_m = offset;
    p.offset_y_m = 0.5 * offset;
    const PropagationResult r = sim.Simulate(Particle{InitialState(scenario_), p}, ref);
    ASSERT_TRUE(r.stable());
    EXPECT_LT(r.goal_distance_m, scenario_.config().goal.threshold_m) << "offset " << offset;
  }
}

TEST_F(ElasticPhysicsTest, StableAtEveryCornerOfTheParameterBoxAndBoundChecked) {
  const ScenarioConfig& c = scenario_.config();
  const Reference ref = MakeNominalInsertion(scenario_, 0.02);
  ParticleSimulator sim(scenario_);
  for (double k : {c.stiffness_Nm_per_rad->eval_min, c.stiffness_Nm_per_rad->eval_max}) {
    for (double d : {c.damping_Nms_per_rad->eval_min, c.damping_Nms_per_rad->eval_max}) {
      for (double mu : {c.friction.eval_min, c.friction.eval_max}) {
        ModelParams p = scenario_.NominalParams();
        p.stiffness_Nm_per_rad = k;
        p.damping_Nms_per_rad = d;
        p.friction = mu;
        p.offset_x_m = 0.0015;
        const PropagationResult r = sim.Simulate(Particle{InitialState(scenario_), p}, ref);
        EXPECT_TRUE(r.stable()) << "k " << k << " d " << d << " mu " << mu;
        EXPECT_LT(r.max_penetration_m, 5e-4) << "k " << k << " d " << d << " mu " << mu;
      }
    }
  }
  // The loader refuses a damping interval that reaches below the Euler bound k dt / 2 at the largest
  // stiffness (the massless-chain bound; docs/SCENARIOS.md): k up to 8 needs d > 0.02 at 5 ms.
  std::ifstream in(scenario_.config().ini_path);
  std::string ini((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ini.replace(ini.find("mjcf = elastic.xml"), 18, "mjcf = " + scenario_.config().mjcf_path);
  ini.replace(ini.find("nominal = 0.25"), 14, "nominal = 0.1");  // eval_min 0.0125 < 0.02
  const std::string path = testing::TempPath("elastic_physics_test", "unstable.ini");
  std::ofstream(path) << ini;
  try {
    LoadScenario(path);
    ADD_FAILURE() << "an unstable damping interval was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'damping.plan_min': unstable at dt: needs damping > stiffness*dt/2 = 0.02"),
              std::string::npos) << e.what();
  }
}

TEST_F(ElasticPhysicsTest, PushedOntoTheHoleBottomWith20N) {
  // Tip 0.2 mm above the bottom plate, centred; an external 20 N pushes the last segment down.
  const Eigen::Vector3d bottom = top_ - Eigen::Vector3d(0, 0, 0.030);
  const Vector7 q = TipAt(scenario_, bottom + Eigen::Vector3d(0, 0, 0.0002));
  Particle p = ParticleAt(scenario_, q, scenario_.NominalParams());
  const mjModel& m = scenario_.model();
  const int last = mj_name2id(&m, mjOBJ_BODY, "wire_8");
  ASSERT_GE(last, 0);
  testing::SetExternalForce(m, last, Eigen::Vector3d(0, 0, -20.0), &p);
  ParticleSimulator sim(scenario_);
  const PropagationResult r = sim.Simulate(p, MakeHold(q, 2.0, dt_));
  ASSERT_TRUE(r.stable());
  EXPECT_LT(r.max_penetration_m, 1e-4);
  // The fixture carries the push (bottom, and walls where the compressed wire bends against them).
  EXPECT_NEAR(TotalNormalForce(scenario_.model(), sim.data()), 20.0, 1.5);
  EXPECT_LT(EndTip(scenario_, r, p.params).z() - bottom.z(), 5e-4);
  std::printf("elastic bottom push: max penetration %.4f mm, total normal force %.2f N\n", 1e3 * r.max_penetration_m,
              TotalNormalForce(scenario_.model(), sim.data()));
}

TEST_F(ElasticPhysicsTest, GoalOnlyWhenTheWireIsInTheHole) {
  ParticleSimulator sim(scenario_);
  const Vector7 q0 = scenario_.config().initial_q_rad;
  const JointMotionLimits& limits = scenario_.config().joint_limits;
  // At the start the tip is 20 mm above the surface: 40 mm from the goal.
  const PropagationResult start =
      sim.Simulate(Particle{InitialState(scenario_), scenario_.NominalParams()}, MakeHold(q0, 0.2, dt_));
  EXPECT_NEAR(start.goal_distance_m, 0.040, 1e-3);
  // 8 mm off the axis the wire lands on the wall ring (radii 4 to 14 mm) and stays out, however deep
  // the target. (Within 3 mm its round tip slides into the hole: the floppy wire self-aligns.)
  ModelParams off = scenario_.NominalParams();
  off.offset_x_m = 0.008;
  const Vector7 q_deep = TipAt(scenario_, top_ - Eigen::Vector3d(0, 0, 0.020));
  Reference ref = MakeSegment(q0, TipAt(scenario_, top_ + Eigen::Vector3d(0, 0, 0.003)), 1.2, limits, dt_);
  ref.Append(MakeSegment(ref.points.back().q, q_deep, 1.5, limits, dt_));
  ref.Append(MakeHold(q_deep, 1.0, dt_));
  const PropagationResult blocked = sim.Simulate(Particle{InitialState(scenario_), off}, ref);
  ASSERT_TRUE(blocked.stable());
  EXPECT_GT(blocked.goal_distance_m, 0.015);
  EXPECT_TRUE(std::isnan(blocked.first_goal_time_s));
  // Beside the fixture, 30 mm off the axis and 20 mm below its top: deep enough, but not in the hole.
  const Eigen::Vector3d beside = top_ + Eigen::Vector3d(0.030, 0, -0.020);
  const Vector7 q_beside = TipAt(scenario_, beside);
  const PropagationResult outside =
      sim.Simulate(ParticleAt(scenario_, q_beside, scenario_.NominalParams()), MakeHold(q_beside, 0.5, dt_));
  ASSERT_TRUE(outside.stable());
  EXPECT_NEAR(EndTip(scenario_, outside, scenario_.NominalParams()).z(), beside.z(), 2e-3);
  EXPECT_GT(outside.goal_distance_m, 0.020);
  EXPECT_TRUE(std::isnan(outside.first_goal_time_s));
}

}  // namespace
}  // namespace rcap
