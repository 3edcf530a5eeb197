// The three planners on PEG: configured as the paper says, solving from fixed seeds, replaying to
// the planner's own outcome, and identical for 1 and 2 threads.
#include <cstring>

#include <gtest/gtest.h>
#include <omp.h>

#include "planner/est/assembly.h"
#include "tests/support/peg_fixture.h"

namespace rcap {
namespace {

class PegPlanningTest : public testing::MujocoTest {
 protected:
  Scenario scenario_ = LoadScenario("peg");

  // The search alone: no validation, estimate or shortening (tested in robustness_test.cc), the
  // paper's uniform draws unless a test asks for others.
  static PlanRequest Request(Method m, int particles, std::uint64_t seed, std::int64_t iterations) {
    PlanRequest r;
    r.method = m;
    r.particles = particles;
    r.seed = seed;
    r.time_budget_s = 0;
    r.max_iterations = iterations;
    r.scale = DrawScale::kUniform;
    r.design = Design::kRandom;
    r.validation_particles = 0;
    r.estimate_particles = 0;
    r.shorten_checks = 0;
    return r;
  }

  // Replays the whole plan from b0 for every planning particle, as one reference.
  void ExpectReplayReproducesThePlanner(const PlannedTrajectory& t) {
    ParticleSimulator sim(scenario_);
    const SimState b0 = InitialState(scenario_);
    ASSERT_EQ(t.result.final_results.size(), t.particles.size());
    int in_goal = 0;
    for (size_t i = 0; i < t.particles.size(); ++i) {
      const PropagationResult r = sim.Simulate(Particle{b0, t.particles[i]}, t.result.reference);
      EXPECT_TRUE(BitwiseEqual(r.end_state, t.result.final_results[i].end_state)) << "particle " << i;
      EXPECT_EQ(std::memcmp(&r.goal_distance_m, &t.result.final_results[i].goal_distance_m, sizeof(double)), 0);
      in_goal += r.goal_distance_m < scenario_.config().goal.threshold_m;
    }
    EXPECT_GT(static_cast<double>(in_goal) / t.particles.size(), scenario_.config().goal.gamma);
  }
};

TEST_F(PegPlanningTest, MethodsAreConfiguredAsSpecified) {
  const ScenarioConfig& c = scenario_.config();
  const auto est = MethodParticles(scenario_, Request(Method::kEst, 10, 5, 1), 0);
  ASSERT_EQ(est.size(), 1u);
  EXPECT_EQ(est[0].offset_x_m, 0.0);
  EXPECT_EQ(est[0].offset_y_m, 0.0);
  EXPECT_EQ(est[0].friction, c.friction.nominal);

  const auto best = MethodParticles(scenario_, Request(Method::kBest, 10, 5, 1), 0);
  const auto mbest = MethodParticles(scenario_, Request(Method::kMbest, 10, 5, 1), 0);
  const auto mbest_k1 = MethodParticles(scenario_, Request(Method::kMbest, 10, 5, 1), 1);
  ASSERT_EQ(best.size(), 10u);
  ASSERT_EQ(mbest.size(), 10u);
  double spread_offset = 0, spread_mu = 0;
  for (size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(best[i].friction, c.friction.nominal) << "B-EST keeps the nominal model";
    EXPECT_GE(mbest[i].friction, c.friction.plan_min);
    EXPECT_LE(mbest[i].friction, c.friction.plan_max);
    EXPECT_LE(std::abs(best[i].offset_x_m), 0.002);
    spread_offset = std::max(spread_offset, std::abs(best[i].offset_x_m - best[0].offset_x_m));
    spread_mu = std::max(spread_mu, std::abs(mbest[i].friction - mbest[0].friction));
    EXPECT_NE(mbest[i].friction, mbest_k1[i].friction) << "each trajectory draws its own particles";
  }
  EXPECT_GT(spread_offset, 1e-4);
  EXPECT_GT(spread_mu, 0.1);

  // All particles share b0.
  const BeliefNode root = MakeRootNode(scenario_, mbest);
  for (const Particle& p : root.particles) EXPECT_TRUE(BitwiseEqual(p.state, root.particles[0].state));
  EXPECT_TRUE(StartIsValid(scenario_, root));
  EXPECT_EQ(root.q_reference_rad, c.initial_q_rad);
}

TEST_F(PegPlanningTest, EstSolvesAndReplays) {
  const PlannedTrajectory t = PlanTrajectory(scenario_, Request(Method::kEst, 1, 11, 3000), 0);
  ASSERT_EQ(t.result.status, PlannerStatus::kExactSolution);
  EXPECT_TRUE(t.result.controls.back().settle);
  ExpectReplayReproducesThePlanner(t);
}

TEST_F(PegPlanningTest, BestSolvesAndReplays) {
  const PlannedTrajectory t = PlanTrajectory(scenario_, Request(Method::kBest, 3, 12, 6000), 0);
  ASSERT_EQ(t.result.status, PlannerStatus::kExactSolution) << "best fraction " << t.result.metrics.goal_fraction;
  ExpectReplayReproducesThePlanner(t);
}

TEST_F(PegPlanningTest, MbestSolvesAndReplays) {
  // Log-uniform draws (the evaluation's scale); with uniform draws on [1/16, 4] most particles have
  // mu > 1, which stick on PEG's sharp rim (docs/PLANNING.md).
  // Budget: 1.5 x the most any of ten streams needed (seed 8, trajectories 0-9: 49-1759
  // iterations with the open-loop peg.ini; 42-1371 with its goal-held defaults of 2026-12-18, this
  // test's stream, trajectory 0, needing 42; docs/TESTING.md, seed luck).
  PlanRequest req = Request(Method::kMbest, 3, 8, 2700);
  req.scale = DrawScale::kLogUniform;
  const PlannedTrajectory t = PlanTrajectory(scenario_, req, 0);
  RecordProperty("iterations", std::to_string(t.result.metrics.iterations));
  double spread = 0;
  for (const ModelParams& p : t.particles) spread = std::max(spread, std::abs(p.friction - t.particles[0].friction));
  EXPECT_GT(spread, 0.3) << "the particles' frictions must differ";
  ASSERT_EQ(t.result.status, PlannerStatus::kExactSolution) << "best fraction " << t.result.metrics.goal_fraction;
  ExpectReplayReproducesThePlanner(t);
}

// The whole pipeline of a trajectory, Latin-hypercube design, validation, augmentation, shortening,
// its guard and the estimate included, gives the same plan for 1 and 2 threads. Trajectory 2 of seed 8
// (N = 3) finds a candidate after 135 iterations; it fails validation at a bar of 0.7, so two
// particles join the belief and the search goes on to its budget, then falls back to that candidate,
// whose shortening keeps changes (a 4-particle run on seed 21 with peg.ini's bar needs 2225 iterations).
TEST_F(PegPlanningTest, SameSeedSamePlanForOneAndTwoThreads) {
  ScenarioConfig c = scenario_.config();
  c.validation.bar = 0.7;
  c.shorten.guard = 12;  // peg.ini's 100 would replay both plans 100 times for each thread count
  const Scenario scenario(c);
  PlanRequest req = Request(Method::kMbest, 3, 8, 500);
  req.scale = DrawScale::kLogUniform;
  req.design = Design::kLatinHypercube;
  req.validation_particles = 6;
  req.validation_rounds = 2;
  req.estimate_particles = 10;
  req.shorten_checks = 15;
  req.threads = 1;
  const PlannedTrajectory one = PlanTrajectory(scenario, req, 2);
  req.threads = 2;
  const PlannedTrajectory two = PlanTrajectory(scenario, req, 2);
  ASSERT_EQ(one.particles.size(), two.particles.size());
  for (size_t i = 0; i < one.particles.size(); ++i) {
    EXPECT_EQ(one.particles[i].offset_x_m, two.particles[i].offset_x_m);
    EXPECT_EQ(one.particles[i].friction, two.particles[i].friction);
  }
  ASSERT_EQ(one.result.metrics.validation.size(), two.result.metrics.validation.size());
  for (size_t i = 0; i < one.result.metrics.validation.size(); ++i) {
    EXPECT_EQ(one.result.metrics.validation[i].successes, two.result.metrics.validation[i].successes);
    EXPECT_EQ(one.result.metrics.validation[i].particles, two.result.metrics.validation[i].particles);
  }
  EXPECT_EQ(one.result.metrics.particles_added, two.result.metrics.particles_added);
  EXPECT_EQ(one.result.metrics.shorten.accepted, two.result.metrics.shorten.accepted);
  EXPECT_GT(one.result.metrics.particles_added, 0) << "augmentation ran";
  ASSERT_GT(one.result.metrics.shorten.accepted, 0) << "the pass kept a change, so its guard ran";
  EXPECT_EQ(one.result.metrics.shorten.guard.trials, 12);
  EXPECT_EQ(one.result.metrics.shorten.guard.searched_successes, two.result.metrics.shorten.guard.searched_successes);
  EXPECT_EQ(one.result.metrics.shorten.guard.shortened_successes, two.result.metrics.shorten.guard.shortened_successes);
  EXPECT_EQ(one.result.metrics.shorten.guard.reverted, two.result.metrics.shorten.guard.reverted);
  EXPECT_EQ(one.result.metrics.shorten.guard.reverted,
            one.result.metrics.shorten.guard.shortened_successes < one.result.metrics.shorten.guard.searched_successes);
  if (one.result.metrics.shorten.guard.reverted) {
    EXPECT_EQ(one.result.metrics.shorten.check_successes_after, one.result.metrics.shorten.check_successes_before)
        << "an undone pass records the restored plan's check successes";
  }
  EXPECT_EQ(one.estimate.successes, two.estimate.successes);
  EXPECT_EQ(one.estimate.trials, two.estimate.trials);
  EXPECT_EQ(one.result.status, two.result.status);
  EXPECT_EQ(one.result.metrics.nodes, two.result.metrics.nodes);
  EXPECT_EQ(one.result.metrics.simulated_steps, two.result.metrics.simulated_steps);
  EXPECT_EQ(one.result.metrics.rejected, two.result.metrics.rejected);
  ASSERT_EQ(one.result.controls.size(), two.result.controls.size());
  ASSERT_GT(one.result.controls.size(), 0u);
  for (size_t i = 0; i < one.result.controls.size(); ++i) {
    EXPECT_EQ(one.result.controls[i].q_target_rad, two.result.controls[i].q_target_rad);
    EXPECT_EQ(one.result.controls[i].duration_s, two.result.controls[i].duration_s);
  }
  ASSERT_EQ(one.result.reference.points.size(), two.result.reference.points.size());
  for (size_t k = 0; k < one.result.reference.points.size(); ++k) {
    ASSERT_EQ(one.result.reference.points[k].q, two.result.reference.points[k].q);
  }
}

}  // namespace
}  // namespace rcap
