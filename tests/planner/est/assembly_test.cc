// The assembly scenario's control sampler as move primitives: moves are picked by weight and draw
// from their own streams; search moves land in the scenario's search boxes, each box about equally
// often, with the start orientation; tilted search moves; aligned moves aim at a particle not in the
// goal; the same stream gives the same controls.
#include "planner/est/assembly.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "tests/support/ini_edit.h"
#include "tests/support/peg_fixture.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;

// A copy of a shipped scenario INI with its MJCF path made absolute, lines starting with `drop`
// removed, and the first `from` outside its comments replaced by its `to`.
std::string Variant(const std::string& name, const std::vector<std::pair<std::string, std::string>>& edits,
                    const std::string& drop = "") {
  const std::string dir = std::string(RCAP_TEST_DATA_DIR) + "/scenarios/" + name;
  std::ifstream in(dir + "/" + name + ".ini");
  std::string text, line;
  while (std::getline(in, line)) {
    if (drop.empty() || line.rfind(drop, 0) != 0) text += line + "\n";
  }
  testing::ReplaceFirstInIni(text, "mjcf = " + name + ".xml", "mjcf = " + dir + "/" + name + ".xml", name + ".ini");
  for (const auto& [from, to] : edits) testing::ReplaceFirstInIni(text, from, to, name + ".ini");
  const fs::path out = testing::TempPath("assembly_test", name + ".ini");
  std::ofstream(out) << text;
  return out.string();
}

// The index of a move by name (the test fails if it is missing).
std::size_t MoveIndex(const Scenario& s, const std::string& name) {
  const std::vector<MoveConfig>& moves = s.config().sampler.moves;
  for (std::size_t i = 0; i < moves.size(); ++i) {
    if (moves[i].name == name) return i;
  }
  ADD_FAILURE() << "no move '" << name << "'";
  return 0;
}

// puzzle.ini with every move a search move (in the search boxes).
std::string SearchOnlyPuzzle() {
  return Variant("puzzle", {{"[move.uniform]\nweight = 0.4", "[move.uniform]\nweight = 0"},
                            {"[move.plunge]\nweight = 0.1", "[move.plunge]\nweight = 0"},
                            {"[move.descend]\nweight = 0.15", "[move.descend]\nweight = 0"}});
}

class AssemblySamplerTest : public testing::MujocoTest {};

TEST_F(AssemblySamplerTest, SearchMovesLandInTheSearchBoxesEquallyOften) {
  const Scenario s = LoadScenario(SearchOnlyPuzzle());
  const std::vector<GoalFrameBox>& boxes = s.config().sampler.moves[MoveIndex(s, "search")].boxes_m;
  ASSERT_EQ(boxes.size(), 5u);
  const BeliefNode root = MakeRootNode(s, {ModelParams{}});
  const Pose goal = SitePoseAt(s.model(), s.goal_site(), s.config().initial_q_rad);
  CartesianControlSampler sampler(s), again(s);
  RandomStream rng(11, 1), rng_again(11, 1);
  std::vector<int> hits(boxes.size(), 0);
  int sampled = 0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    Control u, v;
    const bool ok = sampler.Sample(root, rng, &u);
    ASSERT_EQ(ok, again.Sample(root, rng_again, &v));
    if (!ok) continue;
    ++sampled;
    EXPECT_EQ(u.target_position_m, v.target_position_m);
    EXPECT_EQ(u.q_target_rad, v.q_target_rad);
    EXPECT_FALSE(u.goal_biased);
    EXPECT_EQ(u.target_rotation_vector, Eigen::Vector3d::Zero());
    const Eigen::Vector3d local = goal.rotation.transpose() * (u.target_position_m - goal.position_m);
    int in = -1;
    for (size_t b = 0; b < boxes.size(); ++b) {
      const bool inside = (local.array() >= boxes[b].min_m.array() - 1e-12).all() &&
                          (local.array() <= boxes[b].max_m.array() + 1e-12).all();
      if (inside) {
        EXPECT_EQ(in, -1) << "the shipped boxes do not overlap";
        in = static_cast<int>(b);
      }
    }
    ASSERT_GE(in, 0) << "target " << local.transpose() << " is in no search box";
    ++hits[in];
  }
  EXPECT_GT(sampled, n * 9 / 10) << "IK solves the puzzle's search targets from b0";
  // Uniform over 5 boxes: 0.2 each, binomial sd ~0.009 at n = 2000.
  for (size_t b = 0; b < boxes.size(); ++b) {
    EXPECT_NEAR(static_cast<double>(hits[b]) / sampled, 0.2, 0.04) << "box " << b + 1;
  }
}

TEST_F(AssemblySamplerTest, TiltedSearchMovesTurnThePartAboutTheGoalFramesHorizontalAxes) {
  const double tilt = 0.08;
  const Scenario s = LoadScenario(Variant("peg", {{"[move.uniform]\nweight = 0.6", "[move.uniform]\nweight = 0"},
                                                {"[move.plunge]\nweight = 0.1", "[move.plunge]\nweight = 0"},
                                                {"[move.align]\nweight = 0.15", "[move.align]\nweight = 0"},
                                                {"[move.descend]\nweight = 0.15", "[move.descend]\nweight = 0"},
                                                {"tilt_rad = 0.06", "tilt_rad = 0.08"}}));
  const MoveConfig& c = s.config().sampler.moves[MoveIndex(s, "search")];
  ASSERT_EQ(c.tilt_rad, tilt);
  const BeliefNode root = MakeRootNode(s, {ModelParams{}});
  const Pose goal = SitePoseAt(s.model(), s.goal_site(), s.config().initial_q_rad);
  IkSolver ik(s.model(), s.tip_site());
  const Eigen::Matrix3d start = ik.Forward(s.config().initial_q_rad).rotation;
  CartesianControlSampler sampler(s);
  RandomStream rng(5, 1);
  Eigen::Vector2d largest = Eigen::Vector2d::Zero();
  int sampled = 0;
  for (int k = 0; k < 500; ++k) {
    Control u;
    if (!sampler.Sample(root, rng, &u)) continue;
    ++sampled;
    const Eigen::Vector3d local = goal.rotation.transpose() * (u.target_position_m - goal.position_m);
    EXPECT_NEAR(local.z(), c.height_m, 1e-12);
    const Eigen::Vector3d about_goal_axes = goal.rotation.transpose() * u.target_rotation_vector;
    EXPECT_LE(about_goal_axes.head<2>().cwiseAbs().maxCoeff(), tilt + 1e-12);
    EXPECT_NEAR(about_goal_axes.z(), 0.0, 1e-12);
    largest = largest.cwiseMax(about_goal_axes.head<2>().cwiseAbs());
    // The joint target holds the tilted orientation (IK converged to it).
    const double angle = u.target_rotation_vector.norm();
    const Eigen::Matrix3d wanted = Eigen::AngleAxisd(angle, u.target_rotation_vector / angle).toRotationMatrix() * start;
    EXPECT_LT(RotationError(wanted, ik.Forward(u.q_target_rad).rotation).norm(), 1e-4);
  }
  EXPECT_GT(sampled, 450);
  EXPECT_GT(largest.minCoeff(), 0.9 * tilt) << "tilts spread over the whole range about both axes";
}

// peg.ini with every move an aimed move (at endgame nodes: at most two particles outside the goal),
// jitter `jitter_m`.
std::string AlignOnlyPeg(const std::string& jitter_m) {
  return Variant("peg", {{"[move.uniform]\nweight = 0.6", "[move.uniform]\nweight = 0"},
                         {"[move.plunge]\nweight = 0.1", "[move.plunge]\nweight = 0"},
                         {"[move.search]\nweight = 0.15", "[move.search]\nweight = 0"},
                         {"[move.descend]\nweight = 0.15", "[move.descend]\nweight = 0"},
                         {"max_outside = 1", "max_outside = 2"},
                         {"jitter_m = 0.0005", "jitter_m = " + jitter_m}});
}

TEST_F(AssemblySamplerTest, AlignedMovesBringAParticleNotInTheGoalOverTheOpening) {
  const Scenario s = LoadScenario(AlignOnlyPeg("0"));
  const SamplerConfig& sc = s.config().sampler;
  const MoveConfig& c = sc.moves[MoveIndex(s, "align")];
  ASSERT_EQ(c.weight, 0.15);
  ASSERT_EQ(c.max_outside, 2);
  ASSERT_EQ(c.jitter_m, 0.0);
  const Pose goal = SitePoseAt(s.model(), s.goal_site(), s.config().initial_q_rad);
  IkSolver ik(s.model(), s.tip_site());
  const Eigen::Vector3d here = goal.rotation.transpose() * (ik.Forward(s.config().initial_q_rad).position_m - goal.position_m);
  // Three particles: the first in the goal, the others on the rim 1.5 mm off the axis in x and
  // 1 mm off in -y, 0.6 mm in +y.
  BeliefNode node = MakeRootNode(s, {ModelParams{}, ModelParams{}, ModelParams{}});
  const double d_star = s.config().goal.threshold_m;
  const std::vector<Eigen::Vector3d> tips_local = {
      {0.0, 0.0, 0.001}, {0.0015, -0.001, 0.0201}, {-0.0015, 0.0006, 0.0201}};
  node.goal_distances_m = {0.5 * d_star, 0.0199, 0.0199};
  for (size_t i = 0; i < 3; ++i) node.tips_m[i] = goal.position_m + goal.rotation * tips_local[i];
  CartesianControlSampler sampler(s);
  RandomStream rng(3, 1);
  std::vector<int> aimed(3, 0);
  const int n = 400;
  for (int k = 0; k < n; ++k) {
    Control u;
    ASSERT_TRUE(sampler.Sample(node, rng, &u));
    const Eigen::Vector3d local = goal.rotation.transpose() * (u.target_position_m - goal.position_m);
    EXPECT_NEAR(local.z(), c.height_m, 1e-12);
    int which = -1;
    for (int i = 0; i < 3; ++i) {
      if ((local.head<2>() - (here.head<2>() - tips_local[i].head<2>())).norm() < 1e-12) which = i;
    }
    ASSERT_GE(which, 0) << "target " << local.transpose() << " aligns no particle with the axis";
    ++aimed[which];
    const Eigen::Vector3d about_goal_axes = goal.rotation.transpose() * u.target_rotation_vector;
    EXPECT_LE(about_goal_axes.head<2>().cwiseAbs().maxCoeff(), c.tilt_rad + 1e-12) << "tilted as search moves";
  }
  EXPECT_EQ(aimed[0], 0) << "the particle in the goal is never aimed at";
  // Uniform over the two others: binomial sd 0.025 at n = 400.
  EXPECT_NEAR(static_cast<double>(aimed[1]) / n, 0.5, 0.1);

  // Far off the axis, the target is clamped to the task box.
  node.tips_m[1] = goal.position_m + goal.rotation * Eigen::Vector3d(-0.02, 0.03, 0.0201);
  node.goal_distances_m[2] = 0.5 * d_star;
  Control far;
  ASSERT_TRUE(sampler.Sample(node, rng, &far));
  const Eigen::Vector3d far_local = goal.rotation.transpose() * (far.target_position_m - goal.position_m);
  EXPECT_NEAR(far_local.x(), sc.task_box_max_m.x(), 1e-12);
  EXPECT_NEAR(far_local.y(), sc.task_box_min_m.y(), 1e-12);

  // Every particle in the goal, or more than align_max_outside outside it: ordinary search moves,
  // uniform over the task box's lateral extent at the search height.
  for (const std::vector<double>& distances : {std::vector<double>(3, 0.5 * d_star), std::vector<double>(3, 0.0199)}) {
    node.goal_distances_m = distances;
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(1.0), hi = Eigen::Vector2d::Constant(-1.0);
    for (int k = 0; k < 100; ++k) {
      Control u;
      if (!sampler.Sample(node, rng, &u)) continue;
      const Eigen::Vector3d local = goal.rotation.transpose() * (u.target_position_m - goal.position_m);
      EXPECT_NEAR(local.z(), c.height_m, 1e-12);
      lo = lo.cwiseMin(local.head<2>());
      hi = hi.cwiseMax(local.head<2>());
    }
    const Eigen::Vector2d span = hi - lo, box = (sc.task_box_max_m - sc.task_box_min_m).head<2>();
    EXPECT_GT(span.minCoeff(), 0.8 * box.minCoeff()) << "not aimed: spread over the task box";
  }
}

TEST_F(AssemblySamplerTest, AlignedMovesJitterWithinTheirBoundAndRepeatForTheSameStream) {
  const double jitter = 0.0005;
  const Scenario s = LoadScenario(AlignOnlyPeg("0.0005"));
  const Pose goal = SitePoseAt(s.model(), s.goal_site(), s.config().initial_q_rad);
  IkSolver ik(s.model(), s.tip_site());
  const Eigen::Vector3d here = goal.rotation.transpose() * (ik.Forward(s.config().initial_q_rad).position_m - goal.position_m);
  BeliefNode node = MakeRootNode(s, {ModelParams{}});
  const Eigen::Vector3d tip_local(0.001, 0.0005, 0.0201);
  node.tips_m[0] = goal.position_m + goal.rotation * tip_local;
  node.goal_distances_m = {0.0199};
  CartesianControlSampler sampler(s), again(s);
  RandomStream rng(8, 2), rng_again(8, 2);
  Eigen::Vector2d largest = Eigen::Vector2d::Zero();
  for (int k = 0; k < 300; ++k) {
    Control u, v;
    ASSERT_TRUE(sampler.Sample(node, rng, &u));
    ASSERT_TRUE(again.Sample(node, rng_again, &v));
    EXPECT_EQ(u.target_position_m, v.target_position_m);
    EXPECT_EQ(u.q_target_rad, v.q_target_rad);
    const Eigen::Vector3d local = goal.rotation.transpose() * (u.target_position_m - goal.position_m);
    const Eigen::Vector2d off = local.head<2>() - (here.head<2>() - tip_local.head<2>());
    EXPECT_LE(off.cwiseAbs().maxCoeff(), jitter + 1e-12);
    largest = largest.cwiseMax(off.cwiseAbs());
  }
  EXPECT_GT(largest.minCoeff(), 0.9 * jitter) << "the jitter spans its range on both axes";
}

// How many particles a goal node may leave out: N minus the fewest that are more than gamma N.
TEST(GoalSlackTest, CountsTheParticlesAGoalNodeMayLeaveOutside) {
  const auto slack = [](int particles, double gamma) {
    GoalConfig c;
    c.gamma = gamma;
    return GoalSlack(AssemblyGoal(c), particles);
  };
  EXPECT_EQ(slack(1, 0.9), 0);
  EXPECT_EQ(slack(3, 0.9), 0);
  EXPECT_EQ(slack(10, 0.9), 0);  // 9/10 is not more than 0.9
  EXPECT_EQ(slack(11, 0.9), 1);  // 10/11 > 0.9
  EXPECT_EQ(slack(20, 0.9), 1);  // 19/20 > 0.9
  EXPECT_EQ(slack(36, 0.9), 3);  // 33/36 > 0.9 > 32/36
  EXPECT_EQ(slack(20, 0.5), 9);  // 11/20
  EXPECT_EQ(slack(20, 1.0), 0);  // no node is a goal node
  EXPECT_EQ(slack(0, 0.9), 0);
}

// The slack is the goal's own test, not a restatement of it: a goal that accepts half or more
// (>=, where AssemblyGoal's is >) lets 10 of 20 out.
TEST(GoalSlackTest, AsksTheGoalItIsGiven) {
  struct HalfOrMore final : Goal {
    bool Reached(const PropagationResult&) const override { return false; }
    bool Satisfied(double fraction) const override { return fraction >= 0.5; }
  };
  EXPECT_EQ(GoalSlack(HalfOrMore(), 20), 10);
  EXPECT_EQ(GoalSlack(HalfOrMore(), 3), 1);
}

// At N = 20 and gamma = 0.9 (peg.ini's until 2026-12-24) a node with one particle outside is a goal
// node already: max_outside = 1 aims at nodes one particle short of the goal, here two outside, not
// at three.
TEST_F(AssemblySamplerTest, AlignedMovesAimAtNodesOneParticleShortOfTheGoalWhateverN) {
  const Scenario s = LoadScenario(Variant("peg", {{"gamma = 0.95", "gamma = 0.9"},
                                                  {"[move.uniform]\nweight = 0.6", "[move.uniform]\nweight = 0"},
                                                  {"[move.plunge]\nweight = 0.1", "[move.plunge]\nweight = 0"},
                                                  {"[move.search]\nweight = 0.15", "[move.search]\nweight = 0"},
                                                  {"[move.descend]\nweight = 0.15", "[move.descend]\nweight = 0"}}));
  const MoveConfig& c = s.config().sampler.moves[MoveIndex(s, "align")];
  ASSERT_EQ(c.max_outside, 1);
  ASSERT_EQ(c.jitter_m, 0.0005);
  ASSERT_EQ(s.config().goal.gamma, 0.9);
  const Pose goal = SitePoseAt(s.model(), s.goal_site(), s.config().initial_q_rad);
  IkSolver ik(s.model(), s.tip_site());
  const Eigen::Vector3d here = goal.rotation.transpose() * (ik.Forward(s.config().initial_q_rad).position_m - goal.position_m);
  const double d_star = s.config().goal.threshold_m;
  BeliefNode node = MakeRootNode(s, std::vector<ModelParams>(20));
  // Particles 0..16 in the goal; 17, 18 and 19 on the rim, 1.5 mm off the axis in x, y and -x.
  const std::vector<Eigen::Vector3d> rim = {{0.0015, 0.0, 0.0201}, {0.0, 0.0015, 0.0201}, {-0.0015, 0.0, 0.0201}};
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d local = i < 17 ? Eigen::Vector3d(0.0, 0.0, 0.001) : rim[i - 17];
    node.tips_m[i] = goal.position_m + goal.rotation * local;
    node.goal_distances_m[i] = i < 17 ? 0.5 * d_star : 0.0199;
  }
  CartesianControlSampler sampler(s);
  RandomStream rng(5, 3);
  // The aimed particle of a target (within the jitter), or -1 for none.
  auto aimed = [&](const Control& u) {
    const Eigen::Vector3d local = goal.rotation.transpose() * (u.target_position_m - goal.position_m);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d off = local.head<2>() - (here.head<2>() - rim[k].head<2>());
      if (off.cwiseAbs().maxCoeff() <= c.jitter_m + 1e-12) return k;
    }
    return -1;
  };
  const int n = 200;
  int aimed_three = 0;
  for (int k = 0; k < n; ++k) {
    Control u;
    if (sampler.Sample(node, rng, &u) && aimed(u) >= 0) ++aimed_three;
  }
  // Three outside: search moves, uniform over the 8 x 8 mm task box; a target lands within 0.5 mm of
  // one of the three aims with probability 3/64 (binomial mean 9.4, sd 3 at n = 200).
  EXPECT_LT(aimed_three, n / 5) << "three outside is two short of the goal: not aimed";
  node.goal_distances_m[19] = 0.5 * d_star;  // now two outside: one short of the goal
  std::vector<int> count(3, 0);
  for (int k = 0; k < n; ++k) {
    Control u;
    ASSERT_TRUE(sampler.Sample(node, rng, &u));
    const int which = aimed(u);
    ASSERT_GE(which, 0) << "two outside at N = 20: every move aims at one of them";
    ++count[which];
  }
  EXPECT_EQ(count[2], 0) << "the particle now in the goal is never aimed at";
  EXPECT_NEAR(static_cast<double>(count[0]) / n, 0.5, 0.12);
}

// Each move draws from its own stream: for the same call key, a move proposes the same target,
// orientation and duration whatever the other moves and their weights; moves are picked in
// proportion to their weights.
TEST_F(AssemblySamplerTest, MovesDrawIndependentlyOfEachOthersWeights) {
  const Scenario shipped = LoadScenario("peg");
  // Other weights, one move fewer (no aimed moves) and one more (local moves) ahead of the others.
  const Scenario other = LoadScenario(Variant("peg", {{"[move.uniform]\nweight = 0.6", "[move.local]\nweight = 0.5\n\n[move.uniform]\nweight = 0.1"},
                                                      {"[move.plunge]\nweight = 0.1", "[move.plunge]\nweight = 0.3"},
                                                      {"[move.align]\nweight = 0.15", "[move.unused]\ntype = align\nweight = 0"}}));
  const BeliefNode root = MakeRootNode(shipped, {ModelParams{}, ModelParams{}});
  CartesianControlSampler a(shipped), b(other);
  for (const std::string name : {"uniform", "plunge", "search", "descend"}) {
    const std::size_t ia = MoveIndex(shipped, name), ib = MoveIndex(other, name);
    for (std::uint64_t key = 0; key < 200; ++key) {
      const MoveProposal pa = a.Propose(root, ia, key * 0x9e3779b97f4a7c15ULL), pb = b.Propose(root, ib, key * 0x9e3779b97f4a7c15ULL);
      ASSERT_EQ(pa.local_m, pb.local_m) << name << " key " << key;
      ASSERT_EQ(pa.rotation_vector, pb.rotation_vector) << name;
      ASSERT_EQ(pa.duration_s, pb.duration_s) << name;
    }
  }
  // Another key, other draws.
  const std::size_t search = MoveIndex(shipped, "search");
  EXPECT_NE(a.Propose(root, search, 1).local_m, a.Propose(root, search, 2).local_m);
  // Picks follow the weights (0.6, 0.1, 0.15, 0.15, 0.15, normalized): chi-square with 4 dof,
  // p = 0.999 at 18.47.
  std::vector<double> expected = {0.6, 0.1, 0.15, 0.15, 0.15};
  ASSERT_EQ(shipped.config().sampler.moves.size(), expected.size());
  for (double& w : expected) w /= 1.15;
  std::vector<int> count(expected.size(), 0);
  const int n = 20000;
  RandomStream keys(4, 4);
  for (int k = 0; k < n; ++k) ++count[a.Pick(keys.Bits())];
  double chi2 = 0;
  for (std::size_t i = 0; i < count.size(); ++i) {
    chi2 += (count[i] - n * expected[i]) * (count[i] - n * expected[i]) / (n * expected[i]);
  }
  EXPECT_LT(chi2, 18.47);
  EXPECT_EQ(std::count(count.begin(), count.end(), 0), 0);
  // A move of weight 0 is never picked.
  const std::size_t unused = MoveIndex(other, "unused");
  for (int k = 0; k < 2000; ++k) EXPECT_NE(b.Pick(keys.Bits()), unused);
}

// A pressing move proposes the same target, orientation and duration as without the press (the force
// is its last draw), a force within its interval, and a joint reference that balances that force at
// the target: K (q_d - q_ik) = J^T [f; 0], f along the goal frame's -z.
TEST_F(AssemblySamplerTest, PressingMovesKeepTheirDrawsAndBalanceTheirForceAtTheTarget) {
  const Scenario plain = LoadScenario("peg");
  const Scenario pressing = LoadScenario(Variant("peg", {{"[move.search]\nweight = 0.15", "[move.search]\nweight = 0.15\npress_force_N = 2 8"},
                                                         {"depth_m = 0.008", "depth_m = 0.008\npress_force_N = 5"}}));
  const BeliefNode root = MakeRootNode(plain, {ModelParams{}});
  CartesianControlSampler a(plain), b(pressing);
  IkSolver ik(plain.model(), plain.tip_site());
  const Pose goal = SitePoseAt(plain.model(), plain.goal_site(), plain.config().initial_q_rad);
  const Vector7 K = plain.config().controller.stiffness_Nm_per_rad;
  double lowest = 1e9, highest = -1e9;
  for (const std::string name : {"search", "plunge"}) {
    const std::size_t i = MoveIndex(plain, name);
    for (std::uint64_t key = 1; key <= 40; ++key) {
      const MoveProposal pa = a.Propose(root, i, key * 0x9e3779b97f4a7c15ULL);
      const MoveProposal pb = b.Propose(root, i, key * 0x9e3779b97f4a7c15ULL);
      ASSERT_EQ(pa.local_m, pb.local_m) << name;
      ASSERT_EQ(pa.rotation_vector, pb.rotation_vector) << name;
      ASSERT_EQ(pa.duration_s, pb.duration_s) << name;
      EXPECT_EQ(pa.press_force_N, 0.0);
      if (name == "plunge") {
        EXPECT_EQ(pb.press_force_N, 5.0);
      } else {
        EXPECT_GE(pb.press_force_N, 2.0);
        EXPECT_LE(pb.press_force_N, 8.0);
        lowest = std::min(lowest, pb.press_force_N);
        highest = std::max(highest, pb.press_force_N);
      }
      Control ua, ub;
      ASSERT_TRUE(a.Solve(root, pa, &ua));
      ASSERT_TRUE(b.Solve(root, pb, &ub));
      EXPECT_EQ(ua.target_position_m, ub.target_position_m);
      // ua's joint target puts the tip at the target; ub's is displaced so its spring pushes with f.
      const Vector7 tau = K.cwiseProduct(ub.q_target_rad - ua.q_target_rad);
      Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();
      wrench.head<3>() = -pb.press_force_N * goal.rotation.col(2);
      const Vector7 expected = ik.Jacobian(ua.q_target_rad).transpose() * wrench;
      EXPECT_LT((tau - expected).norm(), 1e-9 * (1 + expected.norm())) << name << " key " << key;
      EXPECT_GT(tau.norm(), 0.1 * pb.press_force_N) << "the press must move the joint reference";
    }
  }
  EXPECT_LT(lowest, 3.5);
  EXPECT_GT(highest, 6.5);
}

// A descend move goes straight down where the node's reference puts the tip: the same lateral
// position in the goal frame, depth_m below the goal site, the start orientation, whatever the
// node's own orientation; its duration respects the tip speed limit.
TEST_F(AssemblySamplerTest, DescendMovesGoStraightDownFromTheReferencesTip) {
  const Scenario s = LoadScenario(Variant("peg", {{"[move.descend]\nweight = 0.15\ndepth_m = 0.008", "[move.descend]\nweight = 0.2\ndepth_m = 0.006"}}));
  const MoveConfig& c = s.config().sampler.moves[MoveIndex(s, "descend")];
  ASSERT_EQ(c.type, MoveConfig::Type::kDescend);
  ASSERT_EQ(c.depth_m, 0.006);
  const Pose goal = SitePoseAt(s.model(), s.goal_site(), s.config().initial_q_rad);
  IkSolver ik(s.model(), s.tip_site());
  const Eigen::Matrix3d start = ik.Forward(s.config().initial_q_rad).rotation;
  CartesianControlSampler sampler(s);
  BeliefNode node = MakeRootNode(s, {ModelParams{}});
  // Nodes whose references hold the tip at several lateral positions and heights, tilted.
  const std::vector<Eigen::Vector3d> above = {{0.0013, -0.0007, 0.025}, {-0.003, 0.002, 0.0185}, {0.0, 0.0, 0.03}};
  for (const Eigen::Vector3d& local : above) {
    Pose at;
    at.position_m = goal.position_m + goal.rotation * local;
    at.rotation = Eigen::AngleAxisd(0.04, Eigen::Vector3d::UnitX()).toRotationMatrix() * start;
    const IkResult r = ik.Solve(at, s.config().initial_q_rad);
    ASSERT_TRUE(r.converged);
    node.q_reference_rad = r.q;
    const Eigen::Vector3d here = goal.rotation.transpose() * (ik.Forward(r.q).position_m - goal.position_m);
    for (std::uint64_t key = 1; key <= 5; ++key) {
      const MoveProposal p = sampler.Propose(node, MoveIndex(s, "descend"), key * 0x9e3779b97f4a7c15ULL);
      EXPECT_EQ(p.local_m.x(), here.x());
      EXPECT_EQ(p.local_m.y(), here.y());
      EXPECT_EQ(p.local_m.z(), -c.depth_m);
      EXPECT_EQ(p.rotation_vector, Eigen::Vector3d::Zero()) << "upright: the start orientation";
      EXPECT_TRUE(p.goal_biased);
      Control u;
      ASSERT_TRUE(sampler.Solve(node, p, &u));
      const Pose reached = ik.Forward(u.q_target_rad);
      EXPECT_LT((reached.position_m - (goal.position_m + goal.rotation * p.local_m)).norm(), 1e-5) << "within the IK tolerance";
      EXPECT_LT((reached.rotation - start).norm(), 1e-5);
      EXPECT_GE(u.duration_s, (here.z() + c.depth_m) / s.config().sampler.max_tip_speed_m_per_s - 1e-9);
    }
  }
}

TEST_F(AssemblySamplerTest, EntryPlaneOfThePuzzleIsAboveTheChannelAndBelowTheTopSurface) {
  const Scenario s = LoadScenario("puzzle");
  const BeliefNode root = MakeRootNode(s, {ModelParams{}, ModelParams{}});
  const AssemblyProgressConfig c = MakeAssemblyProgressConfig(s);
  const AssemblyProgressEvaluator evaluator(c);
  ASSERT_EQ(evaluator.Keys().front().name, "entered_count");
  EXPECT_EQ(evaluator.Evaluate(root).front(), 0) << "b0 holds the key above entry A";
  // The planner's plane, tested with points on entry A's axis: the top surface (26 mm above the goal
  // site) is not past it, the channel (16 mm) is.
  ASSERT_TRUE(c.entry);
  const Eigen::Vector3d entry = testing::SitePosition(s, "entry_top");
  EXPECT_FALSE(PastEntry(c, entry));
  EXPECT_TRUE(PastEntry(c, entry - Eigen::Vector3d(0, 0, 0.002)));
  EXPECT_TRUE(PastEntry(c, testing::SitePosition(s, "channel_a")));
}

}  // namespace
}  // namespace rcap
