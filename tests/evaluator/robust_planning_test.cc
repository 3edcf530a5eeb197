// Robust planning is robust: held-out replays of belief plans succeed significantly more often than
// EST's, and each plan's robustness estimate agrees with its replays. Fixed seeds and iteration
// budgets: deterministic, never timing-based.
#include <gtest/gtest.h>

#include "evaluator/replay.h"
#include "planner/base/intervals.h"
#include "planner/est/assembly.h"
#include "planner/sim/belief.h"
#include "stats/fisher.h"
#include "tests/support/mujoco_guard.h"

namespace rcap {
namespace {

class RobustPlanningTest : public testing::MujocoTest {
 protected:
  Scenario scenario_ = LoadScenario("peg");

  // Two plans of `method` (trajectories 0 and 1 of seed 8), each with a 40-draw robustness estimate.
  std::vector<PlannedTrajectory> Plan(Method method, int particles) {
    PlanRequest req;
    req.method = method;
    req.particles = particles;
    req.seed = 8;
    req.time_budget_s = 0;
    req.max_iterations = 2500;
    req.scale = DrawScale::kLogUniform;
    req.design = Design::kRandom;
    req.validation_particles = 0;
    req.estimate_particles = 40;
    req.shorten_checks = 0;
    std::vector<PlannedTrajectory> out;
    for (std::uint64_t k = 0; k < 2; ++k) {
      out.push_back(PlanTrajectory(scenario_, req, k));
      EXPECT_EQ(out.back().result.status, PlannerStatus::kExactSolution) << MethodName(method) << " k " << k;
    }
    return out;
  }

  // Held-out replays (evaluation seed 77, never a planning or estimate stream): successes per plan.
  std::vector<SuccessCount> Replay(const std::vector<PlannedTrajectory>& plans, std::int64_t executions) {
    std::vector<StoredPlan> stored;
    for (const PlannedTrajectory& t : plans) stored.push_back(ToStoredPlan(t));
    EvaluationConfig config;
    config.executions_per_plan = executions;
    config.seed = 77;
    config.vary = ParseVary("friction", scenario_);
    Evaluator evaluator(scenario_, stored, config, 2);
    std::vector<SuccessCount> counts(plans.size());
    for (const ExecutionOutcome& o : evaluator.Run(0, evaluator.total())) {
      SuccessCount& c = counts[static_cast<std::size_t>(o.plan)];
      c.successes += o.success;
      ++c.trials;
    }
    return counts;
  }
};

TEST_F(RobustPlanningTest, MbestPlansBeatEstOnHeldOutDrawsAndTheirEstimatesAgree) {
  const std::int64_t kExecutions = 60;
  const std::vector<PlannedTrajectory> est = Plan(Method::kEst, 1), mbest = Plan(Method::kMbest, 3);
  const std::vector<SuccessCount> est_counts = Replay(est, kExecutions), mbest_counts = Replay(mbest, kExecutions);
  SuccessCount est_pool, mbest_pool;
  for (const SuccessCount& c : est_counts) est_pool = {est_pool.successes + c.successes, est_pool.trials + c.trials};
  for (const SuccessCount& c : mbest_counts) {
    mbest_pool = {mbest_pool.successes + c.successes, mbest_pool.trials + c.trials};
  }
  ASSERT_EQ(est_pool.trials, 2 * kExecutions);
  ASSERT_EQ(mbest_pool.trials, 2 * kExecutions);
  // One-sided Fisher, alternative "EST worse than MB-EST", at alpha = 0.001.
  const FisherExactResult f = FisherExactTest(est_pool, mbest_pool);
  EXPECT_LT(f.p_less, 1e-3) << "EST " << est_pool.successes << "/" << est_pool.trials << ", MB-EST "
                            << mbest_pool.successes << "/" << mbest_pool.trials;
  // Every plan's estimate (40 draws of its own held-out stream) covers its measured replay rate.
  auto agrees = [&](const std::vector<PlannedTrajectory>& plans, const std::vector<SuccessCount>& counts) {
    for (std::size_t k = 0; k < plans.size(); ++k) {
      const RobustnessEstimate& e = plans[k].estimate;
      ASSERT_EQ(e.trials, 40);
      const RateInterval w = WilsonInterval(e.successes, e.trials);
      EXPECT_DOUBLE_EQ(e.lower, w.lower);
      EXPECT_DOUBLE_EQ(e.upper, w.upper);
      const double measured = static_cast<double>(counts[k].successes) / static_cast<double>(counts[k].trials);
      EXPECT_GE(measured, e.lower) << "plan " << k << ": estimate " << e.successes << "/40, measured " << measured;
      EXPECT_LE(measured, e.upper) << "plan " << k << ": estimate " << e.successes << "/40, measured " << measured;
    }
  };
  agrees(est, est_counts);
  agrees(mbest, mbest_counts);
  // The MB-EST beliefs behind these plans are the design's three distinct particles (a planner that
  // kept copies of one particle would still beat EST here: make mutants' belief-of-one-particle).
  for (std::uint64_t k = 0; k < mbest.size(); ++k) {
    const std::vector<ModelParams> design = DesignPlanningParams(scenario_, 3, 8, Uncertainty::kOffsetAndModel,
                                                                 DrawScale::kLogUniform, 2 * k, Design::kRandom);
    ASSERT_EQ(mbest[k].particles.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(mbest[k].particles[i].friction, design[i].friction) << "plan " << k << " particle " << i;
      EXPECT_EQ(mbest[k].particles[i].offset_x_m, design[i].offset_x_m) << "plan " << k << " particle " << i;
    }
    EXPECT_NE(mbest[k].particles[0].friction, mbest[k].particles[1].friction);
    EXPECT_NE(mbest[k].particles[1].friction, mbest[k].particles[2].friction);
  }
}

}  // namespace
}  // namespace rcap
