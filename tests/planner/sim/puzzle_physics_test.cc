// PUZZLE: a T-shaped key that needs three consecutive joins (down entry A into a channel, 30 mm along
// it under an overhang, down hole B) with 1-2 mm clearances. Dimensions, clearance under 20 N pushes,
// the goal detector at every stage, and a hand-written three-join reference.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/support/peg_fixture.h"

namespace rcap {
namespace {

using testing::EndTip;
using testing::ParticleAt;
using testing::SitePosition;
using testing::TipAt;
using testing::TotalNormalForce;

class PuzzlePhysicsTest : public testing::MujocoTest {
 protected:
  Scenario scenario_ = LoadScenario("puzzle");
  double dt_ = scenario_.model().opt.timestep;
  JointMotionLimits limits_ = scenario_.config().joint_limits;
  Eigen::Vector3d entry_ = SitePosition(scenario_, "entry_top");    // A's centre on the top surface
  Eigen::Vector3d floor_a_ = SitePosition(scenario_, "channel_a");  // channel floor under A
  Eigen::Vector3d floor_b_ = SitePosition(scenario_, "channel_b");  // channel floor over B (B's mouth)
  Eigen::Vector3d goal_ = SitePosition(scenario_, "puzzle_goal");   // B's bottom

  static constexpr double kSpeed = 0.010;  // tip speed of the moves in contact range, m/s

  // Tip targets of the hand-written solution, in order: above A, in the channel under A (foot 1 mm
  // above the floor, its top 3 mm under the overhang), along the channel over B, down B (pressing
  // 3 mm below its bottom).
  std::vector<Eigen::Vector3d> Waypoints() const {
    return {entry_ + Eigen::Vector3d(0, 0, 0.003), floor_a_ + Eigen::Vector3d(0, 0, 0.001),
            floor_b_ + Eigen::Vector3d(0, 0, 0.001), goal_ - Eigen::Vector3d(0, 0, 0.003)};
  }

  // The reference through the first `n` waypoints (rest-to-rest segments), then a hold.
  Reference Solution(size_t n, double hold_s = 0.5) const {
    const std::vector<Eigen::Vector3d> w = Waypoints();
    Vector7 q = scenario_.config().initial_q_rad;
    Eigen::Vector3d tip = SitePosition(scenario_, "key_tip");
    Reference ref;
    ref.dt_s = dt_;
    for (size_t i = 0; i < n; ++i) {
      const Vector7 next = TipAt(scenario_, w[i]);
      ref.Append(MakeSegment(q, next, (w[i] - tip).norm() / kSpeed, limits_, dt_));
      q = next;
      tip = w[i];
    }
    ref.Append(MakeHold(q, hold_s, dt_));
    return ref;
  }

  // A particle at rest with the nominal tip at `tip`, an external force on the key, held 2 s.
  PropagationResult Push(const Eigen::Vector3d& tip, const Eigen::Vector3d& force_N, ParticleSimulator* sim) const {
    const Vector7 q = TipAt(scenario_, tip);
    Particle p = ParticleAt(scenario_, q, scenario_.NominalParams());
    testing::SetExternalForce(scenario_.model(), scenario_.part_body(), force_N, &p);
    return sim->Simulate(p, MakeHold(q, 2.0, dt_));
  }
};

TEST_F(PuzzlePhysicsTest, RigidKeyMakesAFourteenDimensionalState) {
  EXPECT_FALSE(scenario_.elastic());
  EXPECT_EQ(scenario_.robot_dof(), 7);
  EXPECT_EQ(scenario_.object_dof(), 0);
  EXPECT_EQ(scenario_.actuation_dim(), 7);
  EXPECT_EQ(scenario_.state_dim(), 14);
  EXPECT_EQ(scenario_.model().nv, 7);
  // The layout the docs state: channel floor 16 mm down, B 30 mm along +y and 10 mm deep, its centre
  // 0.5 mm toward -x (flush with the channel's -x wall).
  EXPECT_NEAR((floor_a_ - entry_ - Eigen::Vector3d(0, 0, -0.016)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((floor_b_ - floor_a_ - Eigen::Vector3d(0, 0.030, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((goal_ - floor_b_ - Eigen::Vector3d(-0.0005, 0, -0.010)).norm(), 0.0, 1e-9);  // B: x -8..7 mm
  // Start: the foot 20 mm above A's centre.
  EXPECT_NEAR((SitePosition(scenario_, "key_tip") - entry_ - Eigen::Vector3d(0, 0, 0.020)).norm(), 0.0, 1e-5);
  // Every waypoint of the solution lies in the planners' task box (goal-site frame).
  const SamplerConfig& c = scenario_.config().sampler;
  for (const Eigen::Vector3d& w : Waypoints()) {
    const Eigen::Vector3d local = w - goal_;  // the goal site has the world's axes
    EXPECT_TRUE((local.array() >= c.task_box_min_m.array() - 1e-9).all() &&
                (local.array() <= c.task_box_max_m.array() + 1e-9).all())
        << local.transpose();
  }
}

TEST_F(PuzzlePhysicsTest, ThreeJoinReferenceReachesTheGoal) {
  const Reference ref = Solution(4);
  // As shipped (goal-held, since 2026-12-22) the execution ends at the confirmed insertion, before
  // the reference's end; open loop the reference brings the foot to B's bottom.
  {
    ParticleSimulator held(scenario_);
    ASSERT_TRUE(scenario_.config().goal.hold);
    const PropagationResult r = held.Simulate(Particle{InitialState(scenario_), scenario_.NominalParams()}, ref);
    ASSERT_TRUE(r.stable());
    EXPECT_LT(r.goal_distance_m, scenario_.config().goal.threshold_m);
    EXPECT_GT(r.ended_steps, 0);
  }
  const Scenario open_loop = LoadScenario("puzzle", Execution::kOpenLoop);
  ParticleSimulator sim(open_loop);
  const PropagationResult r = sim.Simulate(Particle{InitialState(open_loop), open_loop.NominalParams()}, ref);
  ASSERT_TRUE(r.stable());
  EXPECT_LT(r.goal_distance_m, scenario_.config().goal.threshold_m);
  EXPECT_LT(r.max_penetration_m, 1e-4);
  EXPECT_LT(r.peak_torque_ratio, scenario_.config().validity.torque_ratio_max);
  const Eigen::Vector3d tip = EndTip(scenario_, r, scenario_.NominalParams());
  EXPECT_LT((tip - goal_).norm(), 0.001);
  std::printf("puzzle three-join reference (%.2f s): goal distance %.4f mm, tip %.3f mm from B's bottom centre, "
              "peak torque ratio %.3f, max penetration %.4f mm, peak contact force %.2f N\n",
              ref.duration_s(), 1e3 * r.goal_distance_m, 1e3 * (tip - goal_).norm(), r.peak_torque_ratio,
              1e3 * r.max_penetration_m, r.peak_contact_force_N);
}

TEST_F(PuzzlePhysicsTest, PushedOntoTheBottomOfBWith20N) {
  // The foot 0.2 mm above B's bottom, centred; an external 20 N pushes the key down.
  ParticleSimulator sim(scenario_);
  const PropagationResult r = Push(goal_ + Eigen::Vector3d(0, 0, 0.0002), Eigen::Vector3d(0, 0, -20.0), &sim);
  ASSERT_TRUE(r.stable());
  EXPECT_LT(r.max_penetration_m, 1e-4);
  EXPECT_NEAR(TotalNormalForce(scenario_.model(), sim.data()), 20.0 + 0.1 * 9.81, 1.5);
  EXPECT_LT(EndTip(scenario_, r, scenario_.NominalParams()).z() - goal_.z(), 1e-4);
  EXPECT_LT(r.goal_distance_m, scenario_.config().goal.threshold_m);
  std::printf("puzzle bottom push: max penetration %.4f mm, total normal force %.2f N\n", 1e3 * r.max_penetration_m,
              TotalNormalForce(scenario_.model(), sim.data()));
}

TEST_F(PuzzlePhysicsTest, TheOverhangHoldsTheFootUnder20NUpward) {
  // The foot in the channel halfway from A to B (under the overhang), 1 mm above the floor; 20 N
  // pulls the key up: the foot's top closes its 2 mm gap and rests against the overhang's underside.
  ParticleSimulator sim(scenario_);
  const Eigen::Vector3d mid = floor_a_ + Eigen::Vector3d(0, 0.015, 0.001);
  const PropagationResult r = Push(mid, Eigen::Vector3d(0, 0, 20.0), &sim);
  ASSERT_TRUE(r.stable());
  EXPECT_LT(r.max_penetration_m, 1e-4);
  const Eigen::Vector3d tip = EndTip(scenario_, r, scenario_.NominalParams());
  EXPECT_NEAR(tip.z() - floor_a_.z(), 0.002, 1e-4) << "the foot's top (8 mm) against the 10 mm channel's ceiling";
  EXPECT_GT(TotalNormalForce(scenario_.model(), sim.data()), 15.0);
  std::printf("puzzle overhang pull: max penetration %.4f mm, foot %.3f mm above the floor, normal force %.2f N\n",
              1e3 * r.max_penetration_m, 1e3 * (tip.z() - floor_a_.z()), TotalNormalForce(scenario_.model(), sim.data()));
}

TEST_F(PuzzlePhysicsTest, GoalOnlyAfterAllThreeJoins) {
  ParticleSimulator sim(scenario_);
  const ModelParams nominal = scenario_.NominalParams();
  // Start: 46 mm above B's bottom and 30 mm beside it.
  const PropagationResult start = sim.Simulate(Particle{InitialState(scenario_), nominal}, Solution(0, 0.2));
  EXPECT_NEAR(start.goal_distance_m, std::hypot(0.046, 0.030 - 0.002), 1e-3);
  EXPECT_TRUE(std::isnan(start.first_goal_time_s));
  // After join 1: the foot in the channel under A.
  const PropagationResult join1 = sim.Simulate(Particle{InitialState(scenario_), nominal}, Solution(2));
  ASSERT_TRUE(join1.stable());
  const Eigen::Vector3d tip1 = EndTip(scenario_, join1, nominal);
  EXPECT_NEAR((tip1 - floor_a_ - Eigen::Vector3d(0, 0, 0.001)).norm(), 0.0, 5e-4);
  EXPECT_GT(join1.goal_distance_m, 0.025);
  EXPECT_TRUE(std::isnan(join1.first_goal_time_s));
  // After join 2: the foot over B, held in the channel 1 mm above B's mouth.
  const PropagationResult join2 = sim.Simulate(Particle{InitialState(scenario_), nominal}, Solution(3));
  ASSERT_TRUE(join2.stable());
  const Eigen::Vector3d tip2 = EndTip(scenario_, join2, nominal);
  EXPECT_NEAR((tip2 - floor_b_ - Eigen::Vector3d(0, 0, 0.001)).norm(), 0.0, 5e-4);
  EXPECT_GT(join2.goal_distance_m, 0.010);
  EXPECT_TRUE(std::isnan(join2.first_goal_time_s));
  EXPECT_LT(join1.max_penetration_m, 1e-4);
  EXPECT_LT(join2.max_penetration_m, 1e-4);
  // Straight down onto B from above: the foot (14 mm) lands on the slit's (10 mm) edges and stays on
  // the top surface, pressed toward 10 mm below it (about 7 N).
  const Vector7 q0 = scenario_.config().initial_q_rad;
  const Eigen::Vector3d over_b = entry_ + Eigen::Vector3d(0, 0.030, 0);
  const Vector7 q_above = TipAt(scenario_, over_b + Eigen::Vector3d(0, 0, 0.003));
  const Vector7 q_press = TipAt(scenario_, over_b - Eigen::Vector3d(0, 0, 0.010));
  Reference ref = MakeSegment(q0, q_above, 3.5, limits_, dt_);
  ref.Append(MakeSegment(q_above, q_press, 1.3, limits_, dt_));
  ref.Append(MakeHold(q_press, 1.0, dt_));
  const PropagationResult from_above = sim.Simulate(Particle{InitialState(scenario_), nominal}, ref);
  ASSERT_TRUE(from_above.stable());
  EXPECT_NEAR(EndTip(scenario_, from_above, nominal).z(), entry_.z(), 1e-3) << "the foot should rest on the top";
  EXPECT_GT(TotalNormalForce(scenario_.model(), sim.data()), 4.0);
  EXPECT_GT(from_above.goal_distance_m, 0.024);
  EXPECT_TRUE(std::isnan(from_above.first_goal_time_s));
  EXPECT_LT(from_above.max_penetration_m, 1e-4);
  // Straight down at A with a deep press: the foot stops on the channel floor (join 1 only).
  const Vector7 q_a_above = TipAt(scenario_, entry_ + Eigen::Vector3d(0, 0, 0.003));
  const Vector7 q_a_press = TipAt(scenario_, floor_a_ - Eigen::Vector3d(0, 0, 0.010));
  Reference ref_a = MakeSegment(q0, q_a_above, 1.2, limits_, dt_);
  ref_a.Append(MakeSegment(q_a_above, q_a_press, 2.9, limits_, dt_));
  ref_a.Append(MakeHold(q_a_press, 1.0, dt_));
  const PropagationResult floor_a = sim.Simulate(Particle{InitialState(scenario_), nominal}, ref_a);
  ASSERT_TRUE(floor_a.stable());
  EXPECT_NEAR(EndTip(scenario_, floor_a, nominal).z(), floor_a_.z(), 1e-3) << "the foot should rest on the floor";
  EXPECT_GT(floor_a.goal_distance_m, 0.025);
  EXPECT_TRUE(std::isnan(floor_a.first_goal_time_s));
  // Beside the fixture at B's bottom depth (foot 8 mm clear of the block's +x face): deep enough, but
  // not in B.
  const Eigen::Vector3d beside = goal_ + Eigen::Vector3d(0.035, 0, 0);
  const Vector7 q_beside = TipAt(scenario_, beside);
  const PropagationResult outside = sim.Simulate(ParticleAt(scenario_, q_beside, nominal), MakeHold(q_beside, 0.5, dt_));
  ASSERT_TRUE(outside.stable());
  EXPECT_NEAR(EndTip(scenario_, outside, nominal).z(), beside.z(), 1e-3);
  EXPECT_EQ(outside.peak_contact_force_N, 0.0);
  EXPECT_GT(outside.goal_distance_m, 0.030);
  EXPECT_TRUE(std::isnan(outside.first_goal_time_s));
  std::printf("puzzle goal distances: start %.2f mm, after join 1 %.2f mm, after join 2 %.2f mm, onto B from above "
              "%.2f mm, pressed down at A %.2f mm, beside %.2f mm\n",
              1e3 * start.goal_distance_m, 1e3 * join1.goal_distance_m, 1e3 * join2.goal_distance_m,
              1e3 * from_above.goal_distance_m, 1e3 * floor_a.goal_distance_m, 1e3 * outside.goal_distance_m);
}

}  // namespace
}  // namespace rcap
