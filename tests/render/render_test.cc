// Rendering: the part's pixels move as the simulation says; the render's simulation is the evaluator's.
#include "render/render.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "evaluator/replay.h"
#include "planner/sim/nominal_insertion.h"
#include "tests/support/mujoco_guard.h"
#include "tests/support/shell.h"

namespace rcap {
namespace {

struct PartPixels {
  int count = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  ///< (column, row from the top)
};

// The part is drawn pure-ish green (RenderOptions::part_rgba); nothing else in the scene is.
PartPixels FindPart(const std::vector<unsigned char>& rgb, int width, int height) {
  PartPixels p;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const unsigned char* c = rgb.data() + 3 * (static_cast<std::size_t>(y) * width + x);
      if (c[1] > 100 && c[1] > 2 * c[0] && c[1] > 2 * c[2]) {
        ++p.count;
        p.centroid += Eigen::Vector2d(x, y);
      }
    }
  }
  if (p.count > 0) p.centroid /= p.count;
  return p;
}

class RenderTest : public testing::MujocoTest {
 protected:
  Scenario scenario_ = LoadScenario("peg");

  RenderOptions Options() const {
    RenderOptions o;
    o.width = 320;
    o.height = 240;
    o.overlay = false;
    o.part_rgba = {0.0f, 1.0f, 0.0f, 1.0f};
    return o;
  }
  // The part geom's centre in the renderer's last configuration.
  Eigen::Vector3d PartCentre(const FrameRenderer& r) const {
    return Eigen::Map<const Eigen::Vector3d>(r.data().geom_xpos + 3 * scenario_.part_geoms().front());
  }
};

// Two frames of the nominal insertion, before the tip reaches the fixture: the simulated part moved
// down by a known amount; its pixels' centroid must move down the image by the camera projection of
// that motion. Negative controls: the same state gives the same image and no shift; a part coloured
// like the arm is not found at all (the detector sees the part, nothing else).
TEST_F(RenderTest, PartPixelsMoveAsTheSimulationSays) {
  const Reference ref = MakeNominalInsertion(scenario_, 0.02);
  const ModelParams params = scenario_.NominalParams();
  FrameRenderer renderer(scenario_, params, Options());
  const SimState b0 = InitialState(scenario_);
  UniqueMjData d0 = MakeData(scenario_.model());
  ImpedanceState unused;
  b0.Restore(scenario_.model(), d0.get(), &unused);

  const std::vector<unsigned char> first = renderer.Render(*d0);
  const Eigen::Vector3d tip_a = renderer.TipPosition(), centre_a = PartCentre(renderer);
  const Eigen::Vector2d pix_a = renderer.Project(centre_a);
  const PartPixels a = FindPart(first, 320, 240);
  ASSERT_GT(a.count, 200) << "the part must be in view";

  // The first state whose tip is 12 mm lower, still above the fixture's top (20 mm above the goal).
  std::vector<unsigned char> second;
  Eigen::Vector3d tip_b = tip_a, centre_b = centre_a;
  int at_step = -1;
  ParticleSimulator sim(scenario_);
  sim.Simulate(Particle{b0, params}, ref, [&](const mjModel&, const mjData& d, int steps) {
    if (at_step >= 0) return;
    second = renderer.Render(d);
    if (tip_a.z() - renderer.TipPosition().z() >= 0.012) {
      at_step = steps;
      tip_b = renderer.TipPosition();
      centre_b = PartCentre(renderer);
    }
  });
  ASSERT_GE(at_step, 0) << "the nominal insertion must lower the tip by 12 mm";
  const Eigen::Vector3d goal = Eigen::Map<const Eigen::Vector3d>(renderer.data().site_xpos + 3 * scenario_.goal_site());
  ASSERT_GT(tip_b.z() - goal.z(), 0.021) << "still above the fixture";
  const PartPixels b = FindPart(second, 320, 240);
  ASSERT_GT(b.count, 200);

  const Eigen::Vector2d predicted = renderer.Project(centre_b) - pix_a;
  const Eigen::Vector2d measured = b.centroid - a.centroid;
  std::printf("tip %.2f mm lower at step %d: part centroid moved (%.2f, %.2f) px, projection predicts (%.2f, %.2f) px\n",
              1e3 * (tip_a.z() - tip_b.z()), at_step, measured.x(), measured.y(), predicted.x(), predicted.y());
  EXPECT_GT(predicted.y(), 10.0) << "12 mm at 0.24 m is about 14.5 px at 240 rows";
  EXPECT_GT(measured.y(), 0.0) << "down the image";
  EXPECT_NEAR(measured.y(), predicted.y(), 0.25 * predicted.y()) << "measured " << measured.transpose()
                                                                  << ", predicted " << predicted.transpose();
  EXPECT_NEAR(measured.x(), predicted.x(), 3.0);
  EXPECT_LT(std::abs(measured.x()), 0.3 * measured.y()) << "mostly vertical";

  // Negative control 1: the same state again, the same pixels.
  const std::vector<unsigned char> again = renderer.Render(*d0);
  EXPECT_EQ(again, first);
  EXPECT_EQ(FindPart(again, 320, 240).centroid, a.centroid);
  // Negative control 2: the part in the arm's grey is not found.
  RenderOptions grey = Options();
  grey.part_rgba = {0.75f, 0.75f, 0.75f, 1.0f};
  FrameRenderer grey_renderer(scenario_, params, grey);
  EXPECT_LT(FindPart(grey_renderer.Render(*d0), 320, 240).count, 5);
}

// A grasp offset moves only the part: its pixels shift sideways by the projection of the offset.
TEST_F(RenderTest, GraspOffsetShowsInTheImage) {
  const SimState b0 = InitialState(scenario_);
  UniqueMjData d0 = MakeData(scenario_.model());
  ImpedanceState unused;
  b0.Restore(scenario_.model(), d0.get(), &unused);
  ModelParams shifted = scenario_.NominalParams();
  shifted.offset_x_m = 0.004;  // beyond the planning bounds, for a clear shift
  FrameRenderer nominal(scenario_, scenario_.NominalParams(), Options()), moved(scenario_, shifted, Options());
  const PartPixels a = FindPart(nominal.Render(*d0), 320, 240), b = FindPart(moved.Render(*d0), 320, 240);
  const Eigen::Vector2d predicted = moved.Project(PartCentre(moved)) - nominal.Project(PartCentre(nominal));
  const Eigen::Vector2d measured = b.centroid - a.centroid;
  std::printf("4 mm offset: part centroid moved (%.2f, %.2f) px, projection predicts (%.2f, %.2f) px\n", measured.x(),
              measured.y(), predicted.x(), predicted.y());
  ASSERT_GT(predicted.norm(), 3.0);
  EXPECT_LT((measured - predicted).norm(), 0.3 * predicted.norm() + 1.0)
      << "measured " << measured.transpose() << ", predicted " << predicted.transpose();
}

// Rendering observes the evaluator's simulation without changing it: the same result and end state,
// bitwise, as ParticleSimulator::Simulate without an observer (what rcap-evaluate runs).
TEST_F(RenderTest, RenderedReplayIsTheEvaluatorsSimulation) {
  const Reference ref = WithHold(MakeNominalInsertion(scenario_, 0.02), 0.1);
  ModelParams params = scenario_.NominalParams();
  params.friction = 0.9;
  params.offset_x_m = 0.0003;
  const std::string dir = testing::FreshTempDir("render_test", "frames");
  const ReplayRender r = RenderReplay(scenario_, params, ref, Options(), 5.0, dir);
  ParticleSimulator sim(scenario_);
  const PropagationResult direct = sim.Simulate(Particle{InitialState(scenario_), params}, ref);
  EXPECT_TRUE(BitwiseEqual(r.result.end_state, direct.end_state));
  EXPECT_EQ(r.result.steps, direct.steps);
  EXPECT_EQ(r.result.peak_torque_ratio, direct.peak_torque_ratio);
  EXPECT_EQ(r.result.max_penetration_m, direct.max_penetration_m);
  EXPECT_EQ(r.result.goal_distance_m, direct.goal_distance_m);
  EXPECT_EQ(r.outcome.success, Classify(scenario_, direct).success);
  // peg.ini's goal-held execution ends once the part has been held in the goal for the settle
  // time (goal.end_when_held): the video ends with it, one frame per 40 simulated steps.
  EXPECT_GT(direct.ended_steps, 0);
  EXPECT_EQ(r.result.ended_steps, direct.ended_steps);
  const int expected_frames = 2 + static_cast<int>(std::floor(direct.steps * 0.005 * 5 + 1e-9)) -
                              (direct.steps % 40 == 0 ? 1 : 0);
  EXPECT_EQ(r.frames, expected_frames);
  EXPECT_EQ(testing::DirEntries(dir).size(), static_cast<std::size_t>(r.frames));
  EXPECT_TRUE(testing::DirEntries(dir).count("frame_00000.png"));
}

TEST(RenderOptionsTest, BadSizesAndCamerasAreRefused) {
  EXPECT_EQ(ParseFrameSize("640x480"), (std::array<int, 2>{640, 480}));
  for (const char* bad : {"640", "640x", "x480", "8x8", "640x480x3", "0x0", "-640x480", "640x480 ", "5000x100"}) {
    EXPECT_THROW(ParseFrameSize(bad), std::invalid_argument) << bad;
  }
  EXPECT_EQ(ParseCameraView("wide"), CameraView::kWide);
  EXPECT_THROW(ParseCameraView("top"), std::invalid_argument);
}

}  // namespace
}  // namespace rcap
