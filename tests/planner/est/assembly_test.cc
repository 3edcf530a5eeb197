// The assembly scenario's control sampler: search moves land in the scenario's search boxes, each
// box about equally often, with the start orientation; the same stream gives the same controls.
#include "planner/est/assembly.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "tests/support/peg_fixture.h"

namespace rcap {
namespace {

namespace fs = std::filesystem;

// A copy of a shipped scenario INI with its MJCF path made absolute, lines starting with `drop`
// removed, and each `from` replaced by its `to`.
std::string Variant(const std::string& name, const std::vector<std::pair<std::string, std::string>>& edits,
                    const std::string& drop = "") {
  const std::string dir = std::string(RCAP_TEST_DATA_DIR) + "/scenarios/" + name;
  std::ifstream in(dir + "/" + name + ".ini");
  std::string text, line;
  while (std::getline(in, line)) {
    if (drop.empty() || line.rfind(drop, 0) != 0) text += line + "\n";
  }
  auto replace = [&](const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("'" + from + "' not in " + name + ".ini");
    text.replace(at, from.size(), to);
  };
  replace("mjcf = " + name + ".xml", "mjcf = " + dir + "/" + name + ".xml");
  for (const auto& [from, to] : edits) replace(from, to);
  const fs::path out = fs::temp_directory_path() / ("rcap_assembly_test_" + name + ".ini");
  std::ofstream(out) << text;
  return out.string();
}

// puzzle.ini with every search-move probability moved to the search boxes.
std::string SearchOnlyPuzzle() {
  return Variant("puzzle", {{"goal_bias = 0.1", "goal_bias = 0"}, {"search_bias = 0.5", "search_bias = 1"}});
}

class AssemblySamplerTest : public testing::MujocoTest {};

TEST_F(AssemblySamplerTest, SearchMovesLandInTheSearchBoxesEquallyOften) {
  const Scenario s = LoadScenario(SearchOnlyPuzzle());
  const std::vector<SamplerConfig::Box>& boxes = s.config().sampler.search_boxes_m;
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
  const Scenario s = LoadScenario(
      Variant("peg",
              {{"goal_bias = 0.1", "goal_bias = 0"}, {"search_bias = 0.3", "search_bias = 1\nsearch_tilt_rad = 0.08"}},
              "search_tilt_rad"));
  const SamplerConfig& c = s.config().sampler;
  ASSERT_EQ(c.search_tilt_rad, tilt);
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
    EXPECT_NEAR(local.z(), c.search_height_m, 1e-12);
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

TEST_F(AssemblySamplerTest, EntryPlaneOfThePuzzleIsAboveTheChannelAndBelowTheTopSurface) {
  const Scenario s = LoadScenario("puzzle");
  const BeliefNode root = MakeRootNode(s, {ModelParams{}, ModelParams{}});
  EXPECT_EQ(root.entered_count, 0) << "b0 holds the key above entry A";
  // The planner's plane, tested with points on entry A's axis: the top surface (26 mm above the goal
  // site) is not past it, the channel (16 mm) is.
  const PlannerConfig c = AssemblyPlannerConfig(s);
  ASSERT_TRUE(c.progress_entry);
  const Eigen::Vector3d entry = testing::SitePosition(s, "entry_top");
  EXPECT_FALSE(PastEntry(c, entry));
  EXPECT_TRUE(PastEntry(c, entry - Eigen::Vector3d(0, 0, 0.002)));
  EXPECT_TRUE(PastEntry(c, testing::SitePosition(s, "channel_a")));
}

}  // namespace
}  // namespace rcap
