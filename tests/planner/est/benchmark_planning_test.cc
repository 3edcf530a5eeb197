// EST on GEAR, ELASTIC and PUZZLE from fixed seeds and iteration budgets: it solves, the plan replays
// to the planner's outcome, and the PUZZLE plan really makes the three joins in order.
#include <algorithm>
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "planner/est/assembly.h"
#include "tests/support/peg_fixture.h"

namespace rcap {
namespace {

using testing::EndTip;
using testing::SitePosition;

// The search alone (no validation, estimate or shortening: robustness_test.cc tests those).
PlanRequest EstRequest(std::int64_t iterations) {
  PlanRequest r;
  r.method = Method::kEst;
  r.particles = 1;
  r.seed = 1;
  r.time_budget_s = 0;
  r.max_iterations = iterations;
  r.design = Design::kRandom;
  r.validation_particles = 0;
  r.estimate_particles = 0;
  r.shorten_checks = 0;
  return r;
}

class BenchmarkPlanningTest : public testing::MujocoTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(BenchmarkPlanningTest, EstSolvesAndItsPlanReplaysToThePlannersOutcome) {
  const Scenario s = LoadScenario(GetParam());
  const PlannedTrajectory t = PlanTrajectory(s, EstRequest(4000), 0);
  ASSERT_EQ(t.result.status, PlannerStatus::kExactSolution) << GetParam();
  ParticleSimulator sim(s);
  const PropagationResult r = sim.Simulate(Particle{InitialState(s), t.particles[0]}, t.result.reference);
  EXPECT_TRUE(BitwiseEqual(r.end_state, t.result.final_results[0].end_state));
  EXPECT_LT(r.goal_distance_m, s.config().goal.threshold_m);
  EXPECT_TRUE(r.stable());
  EXPECT_LT(r.peak_torque_ratio, s.config().validity.torque_ratio_max);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, BenchmarkPlanningTest, ::testing::Values("gear", "elastic"));

// The belief planners on PUZZLE (N = 3, MB-EST drawing log-uniformly, as in the demo): each solves
// from a fixed seed within an iteration budget, and every particle's replay of the plan ends where the
// planner's simulation did, more than gamma of them through all three joins.
class PuzzleBeliefPlanningTest : public testing::MujocoTest, public ::testing::WithParamInterface<Method> {};

// Budget (docs/TESTING.md, seed luck): this stream (seed 1, trajectory 0) needs 431 iterations for
// B-EST and 1663 for MB-EST; 3000 is 1.8 x the larger. Other streams are not all this lucky: of
// trajectories 1-4, B-EST solves three within 330 iterations and one not within 8000, MB-EST two
// within 960 and two not within 2500. The test claims a solve from this stream, not a rate.
TEST_P(PuzzleBeliefPlanningTest, SolvesAndEveryParticleReplaysToThePlannersOutcome) {
  const Scenario s = LoadScenario("puzzle");
  PlanRequest req = EstRequest(3000);
  req.method = GetParam();
  req.particles = 3;
  req.scale = DrawScale::kLogUniform;
  const PlannedTrajectory t = PlanTrajectory(s, req, 0);
  RecordProperty("iterations", std::to_string(t.result.metrics.iterations));
  ASSERT_EQ(t.result.status, PlannerStatus::kExactSolution) << MethodName(GetParam());
  ASSERT_EQ(t.particles.size(), 3u);
  ParticleSimulator sim(s);
  int in_goal = 0;
  for (std::size_t i = 0; i < t.particles.size(); ++i) {
    const PropagationResult r = sim.Simulate(Particle{InitialState(s), t.particles[i]}, t.result.reference);
    EXPECT_TRUE(BitwiseEqual(r.end_state, t.result.final_results[i].end_state)) << "particle " << i;
    in_goal += r.goal_distance_m < s.config().goal.threshold_m;
  }
  EXPECT_GT(in_goal / 3.0, s.config().goal.gamma);
}

INSTANTIATE_TEST_SUITE_P(Methods, PuzzleBeliefPlanningTest, ::testing::Values(Method::kBest, Method::kMbest),
                         [](const ::testing::TestParamInfo<Method>& i) { return std::string(MethodName(i.param)); });

class PuzzlePlanningTest : public testing::MujocoTest {};

TEST_F(PuzzlePlanningTest, ThePlanMakesTheThreeJoinsInOrder) {
  const Scenario s = LoadScenario("puzzle");
  const PlannedTrajectory t = PlanTrajectory(s, EstRequest(4000), 0);
  ASSERT_EQ(t.result.status, PlannerStatus::kExactSolution);
  // Replay in 10-step chunks (resuming from each chunk's end state is bitwise the whole replay) and
  // follow the foot: fixture frame = world axes with A's centre on the top surface at the origin.
  const Eigen::Vector3d entry = SitePosition(s, "entry_top");
  const Reference& ref = t.result.reference;
  ParticleSimulator sim(s);
  Particle p{InitialState(s), t.particles[0]};
  int stage = 0;  // 1: in the channel under A; 2: in the channel over B; 3: down B (the goal)
  int first[4] = {-1, -1, -1, -1};
  for (std::size_t k = 0; k < ref.points.size(); k += 10) {
    Reference chunk;
    chunk.dt_s = ref.dt_s;
    chunk.points.assign(ref.points.begin() + k, ref.points.begin() + std::min(ref.points.size(), k + 10));
    const PropagationResult r = sim.Simulate(p, chunk);
    ASSERT_TRUE(r.stable());
    p.state = r.end_state;
    const Eigen::Vector3d f = EndTip(s, r, p.params) - entry;
    const bool in_channel = f.z() < -0.006 && f.z() > -0.0165;
    int now = 0;
    if (in_channel && std::abs(f.y()) < 0.008) now = 1;
    if (in_channel && f.y() > 0.0225) now = 2;
    if (f.z() < -0.017 && f.y() > 0.0225) now = 3;
    if (now > 0 && first[now] < 0) first[now] = static_cast<int>(k);
    stage = std::max(stage, now);
  }
  EXPECT_EQ(stage, 3);
  // The chunked replay ends where the planner's own simulation did.
  EXPECT_TRUE(BitwiseEqual(p.state, t.result.final_results[0].end_state));
  ASSERT_GE(first[1], 0) << "never in the channel under A";
  ASSERT_GE(first[2], 0) << "never in the channel over B";
  EXPECT_LT(first[1], first[2]);
  EXPECT_LT(first[2], first[3]);
  std::printf("puzzle EST plan: join 1 at %.2f s, join 2 at %.2f s, join 3 at %.2f s of %.2f s\n", first[1] * ref.dt_s,
              first[2] * ref.dt_s, first[3] * ref.dt_s, ref.duration_s());
}

}  // namespace
}  // namespace rcap
