// PEG contact physics: the 0.5 mm clearance holds, offsets block, friction matters.
#include <gtest/gtest.h>

#include "planner/sim/nominal_insertion.h"
#include "tests/support/peg_fixture.h"

namespace rcap {
namespace {

using testing::EndTip;
using testing::ParticleAt;
using testing::SitePosition;
using testing::TipAt;
using testing::ValidGoalDistance;

class PegPhysicsTest : public testing::MujocoTest {
 protected:
  Scenario scenario_ = LoadScenario("peg");
  double dt_ = scenario_.model().opt.timestep;
  Eigen::Vector3d top_ = SitePosition(scenario_, "hole_top");
  JointMotionLimits limits_ = scenario_.config().joint_limits;
};

TEST_F(PegPhysicsTest, NominalInsertionReachesTheGoal) {
  ParticleSimulator sim(scenario_);
  const PropagationResult r =
      sim.Simulate(Particle{InitialState(scenario_), scenario_.NominalParams()}, MakeNominalInsertion(scenario_, 0.02));
  ASSERT_TRUE(r.stable());
  EXPECT_LT(r.goal_distance_m, scenario_.config().goal.threshold_m);
  EXPECT_LT(r.max_penetration_m, 1e-4);
  EXPECT_LT(r.peak_torque_ratio, scenario_.config().validity.torque_ratio_max);
}

TEST_F(PegPhysicsTest, PushedIntoTheHoleBottomWith20N) {
  // Tip 0.2 mm above the bottom plate, centred; the controller holds there while an external
  // 20 N pushes the peg down. The bottom carries the push without sinking in.
  const Eigen::Vector3d bottom = top_ - Eigen::Vector3d(0, 0, 0.030);
  const Vector7 q = TipAt(scenario_, bottom + Eigen::Vector3d(0, 0, 0.0002));
  Particle p = ParticleAt(scenario_, q, scenario_.NominalParams());
  testing::SetExternalForce(scenario_.model(), scenario_.part_body(), Eigen::Vector3d(0, 0, -20.0), &p);

  ParticleSimulator sim(scenario_);
  const PropagationResult r = sim.Simulate(p, MakeHold(q, 2.0, dt_));
  ASSERT_TRUE(r.stable());
  EXPECT_LT(r.max_penetration_m, 1e-4);
  // At rest the bottom's normal forces carry the push plus the peg's weight (the controller's
  // spring adds what it loses to the 0.2 mm it is compressed by).
  const double normal = testing::TotalNormalForce(scenario_.model(), sim.data());
  EXPECT_NEAR(normal, 20.0 + 0.1 * 9.81, 1.5);
  EXPECT_LT(EndTip(scenario_, r, p.params).z() - bottom.z(), 1e-4);
  std::printf("bottom push: max penetration %.4f mm, total normal force %.2f N\n", 1e3 * r.max_penetration_m, normal);
}

TEST_F(PegPhysicsTest, FourMillimetreOffsetRestsOnTheSurface) {
  // The nominal tip is driven 3 mm above the hole centre, then pressed toward 10 mm below the
  // surface (about 7 N through the arm's compliance) and held. The peg, really 4 mm off in x,
  // lands on the wall and stays on it.
  const Vector7 q0 = scenario_.config().initial_q_rad;
  const Vector7 q_above = TipAt(scenario_, top_ + Eigen::Vector3d(0, 0, 0.003));
  const Vector7 q_press = TipAt(scenario_, top_ - Eigen::Vector3d(0, 0, 0.010));
  Reference ref = MakeSegment(q0, q_above, 1.2, limits_, dt_);
  ref.Append(MakeSegment(q_above, q_press, 1.3, limits_, dt_));
  ref.Append(MakeHold(q_press, 1.0, dt_));

  ModelParams p = scenario_.NominalParams();
  p.offset_x_m = 0.004;
  ParticleSimulator sim(scenario_);
  const PropagationResult r = sim.Simulate(Particle{InitialState(scenario_), p}, ref);
  ASSERT_TRUE(r.stable());
  const Eigen::Vector3d tip = EndTip(scenario_, r, p);
  EXPECT_NEAR(tip.z(), top_.z(), 1e-3) << "the peg should rest on the fixture surface";
  // The offset is in the grasp (flange) frame, whose x is world -x at this pose. Off-centre by
  // more than the 0.25 mm half-clearance, an edge of the peg overlaps a wall's top face.
  EXPECT_LT(tip.x() - top_.x(), -0.00025 - 0.0005) << "the peg's edge must still be on the wall";
  EXPECT_GT(r.goal_distance_m, 0.018);
  EXPECT_TRUE(std::isnan(r.first_goal_time_s));
  EXPECT_LT(r.max_penetration_m, 1e-4);
  const double normal = testing::TotalNormalForce(scenario_.model(), sim.data());
  EXPECT_GT(normal, 4.0) << "it is pressed onto the surface";
  // The same reference without the offset inserts: the offset is what blocks it.
  const PropagationResult centred = sim.Simulate(Particle{InitialState(scenario_), scenario_.NominalParams()}, ref);
  EXPECT_NEAR(top_.z() - EndTip(scenario_, centred, scenario_.NominalParams()).z(), 0.010, 5e-4);
}

TEST_F(PegPhysicsTest, FrictionChangesASlideAlongTheSurface) {
  // Press the peg onto the +x wall's top face, then slide 20 mm along y while pressing.
  const double x = top_.x() + 0.024, z_press = top_.z() - 0.004;
  const Vector7 q_above = TipAt(scenario_, Eigen::Vector3d(x, -0.010, top_.z() + 0.002));
  const Vector7 q_press = TipAt(scenario_, Eigen::Vector3d(x, -0.010, z_press));
  const Vector7 q_slid = TipAt(scenario_, Eigen::Vector3d(x, 0.010, z_press));
  Reference ref = MakeSegment(q_above, q_press, 0.6, limits_, dt_);
  ref.Append(MakeSegment(q_press, q_slid, 1.5, limits_, dt_));
  ref.Append(MakeHold(q_slid, 0.3, dt_));

  Eigen::Vector3d ends[2];
  const double mu[2] = {0.05, 2.0};
  for (int i = 0; i < 2; ++i) {
    ModelParams p = scenario_.NominalParams();
    p.friction = mu[i];
    ParticleSimulator sim(scenario_);
    const PropagationResult r = sim.Simulate(ParticleAt(scenario_, q_above, p), ref);
    ASSERT_TRUE(r.stable()) << "mu " << mu[i];
    EXPECT_GT(r.peak_contact_force_N, 1.0);
    ends[i] = EndTip(scenario_, r, p);
    EXPECT_NEAR(ends[i].z(), top_.z(), 1e-3) << "the peg stays on the surface, mu " << mu[i];
  }
  // High friction holds the tip back along the slide; low friction lets it follow the reference.
  const double lag = ends[0].y() - ends[1].y();
  EXPECT_GT(lag, 0.002);
  std::printf("slide end y: mu 0.05 -> %.2f mm, mu 2.0 -> %.2f mm (target 10 mm)\n", 1e3 * ends[0].y(),
              1e3 * ends[1].y());
}

TEST_F(PegPhysicsTest, PressedWithAPureForceThePegStaysPutOnTheSurfaceAtEveryFriction) {
  // The peg, 4 mm off in x (so it lands on a wall), is brought over the hole and pressed onto the
  // surface. Pulling the flange 10 mm below the surface makes the joint impedance push sideways too:
  // at mu = 1/16 the peg slides millimetres, at mu = 4 it sticks. rcap::PressTarget's reference
  // presses with a pure 8 N: the peg stays where it touched down, whatever the friction.
  const Vector7 q0 = scenario_.config().initial_q_rad;
  const Vector7 q_above = TipAt(scenario_, top_ + Eigen::Vector3d(0, 0, 0.003));
  const Vector7 q_surface = TipAt(scenario_, top_);
  const Vector7 q_below = TipAt(scenario_, top_ - Eigen::Vector3d(0, 0, 0.010));
  IkSolver ik(scenario_.model(), scenario_.tip_site());
  const Vector7 q_press =
      PressTarget(ik, q_surface, Eigen::Vector3d(0, 0, -8.0), scenario_.config().controller.stiffness_Nm_per_rad);
  auto press = [&](const Vector7& q_target, double friction, double* normal) {
    Reference ref = MakeSegment(q0, q_above, 1.2, limits_, dt_);
    ref.Append(MakeSegment(q_above, q_target, 1.3, limits_, dt_));
    ref.Append(MakeHold(q_target, 1.5, dt_));
    ModelParams p = scenario_.NominalParams();
    p.offset_x_m = 0.004;
    p.friction = friction;
    ParticleSimulator sim(scenario_);
    const PropagationResult r = sim.Simulate(Particle{InitialState(scenario_), p}, ref);
    EXPECT_TRUE(r.stable());
    *normal = testing::TotalNormalForce(scenario_.model(), sim.data());
    return EndTip(scenario_, r, p);
  };
  double n_slip = 0, n_stick = 0, n_pulled = 0, n_pulled_stick = 0;
  const Eigen::Vector3d slippery = press(q_press, 0.0625, &n_slip);
  const Eigen::Vector3d sticky = press(q_press, 4.0, &n_stick);
  const Eigen::Vector3d pulled = press(q_below, 0.0625, &n_pulled);
  const Eigen::Vector3d pulled_sticky = press(q_below, 4.0, &n_pulled_stick);
  // Where the peg touches down: 4 mm off the axis in world -x (the grasp frame's x is world -x).
  const Eigen::Vector2d touch(top_.x() - 0.004, top_.y());
  EXPECT_NEAR(slippery.z(), top_.z(), 2e-4);
  EXPECT_NEAR(sticky.z(), top_.z(), 2e-4);
  // Within about a millimetre of where it touched down (the segment to the pressed reference is not a
  // straight Cartesian line, so a sticky peg keeps some of the approach's sideways motion).
  EXPECT_LT((slippery.head<2>() - touch).norm(), 1e-3) << "a pure press must not push the peg sideways";
  EXPECT_LT((sticky.head<2>() - touch).norm(), 1.5e-3);
  const double pressed_spread = (slippery.head<2>() - sticky.head<2>()).norm();
  const double pulled_spread = (pulled.head<2>() - pulled_sticky.head<2>()).norm();
  EXPECT_LT(pressed_spread, 1e-3) << "about the same result at mu = 1/16 and mu = 4";
  EXPECT_LT(pressed_spread, pulled_spread / 3) << "friction should matter far less when pressed";
  // The force is what was asked for, plus the peg's weight (about 1 N), minus what the orientation
  // spring takes as the flange tilts a little; pulling the flange below presses about as hard.
  EXPECT_NEAR(n_slip, 8.0 + 0.1 * 9.81, 2.0);
  EXPECT_NEAR(n_stick, 8.0 + 0.1 * 9.81, 2.0);
  // The negative control: pulled below the surface, the slippery peg slides away, the sticky one not.
  EXPECT_GT((pulled.head<2>() - touch).norm(), 3e-3) << "the pulled press should slide at mu = 1/16";
  EXPECT_LT((pulled_sticky.head<2>() - touch).norm(), 1.5e-3);
  std::printf("pressed: slide %.2f mm (mu 1/16), %.2f mm (mu 4), normal %.1f / %.1f N; pulled: slide %.2f / %.2f mm, "
              "normal %.1f / %.1f N\n",
              1e3 * (slippery.head<2>() - touch).norm(), 1e3 * (sticky.head<2>() - touch).norm(), n_slip, n_stick,
              1e3 * (pulled.head<2>() - touch).norm(), 1e3 * (pulled_sticky.head<2>() - touch).norm(), n_pulled,
              n_pulled_stick);
}

TEST_F(PegPhysicsTest, ASearchThenADescentInsertsAStickyPegThatAPlungeToTheAxisJams) {
  // The peg, really (-1.2, 2) mm off in the grasp frame, is brought over the opening by a search
  // target 1.5 mm below the surface at the aim that cancels its offset. From there a plunge to the
  // hole axis (28 mm below the surface) drags it sideways while it is in the opening: at mu = 4 and
  // mu = 1.5 it jams on the wall about 14 mm short of the goal, at mu = 1/16 it slides along and
  // goes in. A descent (the move type `descend`) goes straight down where the search left it and
  // inserts the peg at every friction.
  const Vector7 q0 = scenario_.config().initial_q_rad;
  const Eigen::Vector3d aim = top_ + Eigen::Vector3d(-0.0012, -0.002, 0.0);
  const Vector7 q_over = TipAt(scenario_, top_ + Eigen::Vector3d(0, 0, 0.005));
  const Vector7 q_aim_over = TipAt(scenario_, aim + Eigen::Vector3d(0, 0, 0.005));
  const Vector7 q_search = TipAt(scenario_, aim - Eigen::Vector3d(0, 0, 0.0015));
  const Vector7 q_plunge = TipAt(scenario_, top_ - Eigen::Vector3d(0, 0, 0.028));
  const Vector7 q_descend = TipAt(scenario_, aim - Eigen::Vector3d(0, 0, 0.028));
  auto insert = [&](const Vector7& q_last, double friction) {
    Reference ref = MakeSegment(q0, q_over, 1.0, limits_, dt_);
    ref.Append(MakeSegment(q_over, q_aim_over, 0.5, limits_, dt_));
    ref.Append(MakeSegment(q_aim_over, q_search, 1.0, limits_, dt_));
    ref.Append(MakeSegment(q_search, q_last, 2.0, limits_, dt_));
    ref.Append(MakeHold(q_last, 0.5, dt_));
    ModelParams p = scenario_.NominalParams();
    p.offset_x_m = -0.0012;
    p.offset_y_m = 0.002;
    p.friction = friction;
    return ValidGoalDistance(scenario_, ref, p);
  };
  const double d_star = scenario_.config().goal.threshold_m;
  for (double friction : {0.0625, 1.5, 4.0}) {
    const double descended = insert(q_descend, friction);
    EXPECT_LT(descended, d_star) << "the descent inserts the peg at mu = " << friction;
    const double plunged = insert(q_plunge, friction);
    if (friction > 1.0) {
      EXPECT_GT(plunged, 0.005) << "the plunge to the axis should jam at mu = " << friction;
    } else {
      EXPECT_LT(plunged, d_star) << "a slippery peg slides along with the plunge";
    }
    std::printf("mu %.4f: descent %.2f mm, plunge to the axis %.2f mm from the goal\n", friction, 1e3 * descended,
                1e3 * plunged);
  }
}

TEST_F(PegPhysicsTest, PressedWithAPureForceADescentInsertsAStickyPegAFractionOfTheClearanceOffTheAxis) {
  // A sticky peg (mu = 4) over the opening, its reference 0.15 or 0.2 mm off the axis (inside the
  // 0.25 mm half-clearance), goes 3 mm in and then straight down to 8 mm below the goal site. Pulled
  // there, the joint impedance also pushes sideways, so the peg presses on the wall and jams
  // 10-12 mm short. Pressed with a pure 5 N at the target (rcap::PressTarget, a descend move with
  // press_force_N), it goes in. 0.3 mm off (beyond the half-clearance) it stays on the rim either way.
  const Vector7 q0 = scenario_.config().initial_q_rad;
  IkSolver ik(scenario_.model(), scenario_.tip_site());
  const Vector7 K = scenario_.config().controller.stiffness_Nm_per_rad;
  auto descend = [&](double error_m, double press_N) {
    const Eigen::Vector3d aim = top_ + Eigen::Vector3d(error_m, 0, 0);
    const Vector7 q_over = TipAt(scenario_, aim + Eigen::Vector3d(0, 0, 0.003));
    const Vector7 q_in = TipAt(scenario_, aim - Eigen::Vector3d(0, 0, 0.003));
    Vector7 q_down = TipAt(scenario_, aim - Eigen::Vector3d(0, 0, 0.028));
    if (press_N > 0) q_down = PressTarget(ik, q_down, Eigen::Vector3d(0, 0, -press_N), K);
    Reference ref = MakeSegment(q0, q_over, 1.5, limits_, dt_);
    ref.Append(MakeSegment(q_over, q_in, 1.0, limits_, dt_));
    ref.Append(MakeSegment(q_in, q_down, 2.0, limits_, dt_));
    ref.Append(MakeHold(q_down, 0.5, dt_));
    ModelParams p = scenario_.NominalParams();
    p.friction = 4.0;
    return ValidGoalDistance(scenario_, ref, p);
  };
  const double d_star = scenario_.config().goal.threshold_m;
  for (double error_m : {0.00015, 0.0002}) {
    const double pulled = descend(error_m, 0.0), pressed = descend(error_m, 5.0);
    EXPECT_GT(pulled, 0.005) << "pulled straight down, the sticky peg should jam " << error_m << " m off the axis";
    EXPECT_LT(pressed, d_star) << "pressed, it should go in " << error_m << " m off the axis";
    std::printf("%.2f mm off the axis: pulled %.2f mm, pressed %.2f mm from the goal\n", 1e3 * error_m, 1e3 * pulled,
                1e3 * pressed);
  }
  EXPECT_GT(descend(0.0003, 5.0), 0.015) << "beyond the half-clearance the peg rests on the rim";
}

}  // namespace
}  // namespace rcap
