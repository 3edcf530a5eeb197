// The search engine with toy components, the grid selector, budgets, validity and goal checks.
#include "planner/est/planner.h"

#include <cmath>
#include <functional>
#include <map>

#include <gtest/gtest.h>

#include "planner/est/assembly.h"

namespace rcap {
namespace {

// A toy problem: a node's "tip" is a point on a line; a control jumps to a random point within
// 0.3 of the node; the goal is x > 1; controls landing in [0.4, 0.5] are "torque violations".
struct ToyWorld {
  int propagations = 0;
};

// A particle with offset_x_m = e needs x >= 1 + e (the others need x >= 1).
PropagationResult ToyResult(double x, double extra = 0.0) {
  PropagationResult r;
  r.tip_position_m = Eigen::Vector3d(x, 0, 0);
  r.goal_distance_m = std::max(0.0, 1.0 + extra - x);
  // Torque violations at x in [0.4, 0.5]; a "fragile" particle (e < 0) also beyond x = 1.1.
  r.peak_torque_ratio = (x >= 0.4 && x <= 0.5) || (extra < 0 && x > 1.1) ? 2.0 : 0.1;
  r.steps = 10;
  return r;
}

class ToySampler final : public ControlSampler {
 public:
  bool Sample(const BeliefNode& from, RandomStream& rng, Control* u) override {
    u->target_position_m = from.mean_tip_m + Eigen::Vector3d(rng.Uniform(-0.3, 0.3), 0, 0);
    u->q_target_rad.setConstant(u->target_position_m.x());
    u->duration_s = 0.05;
    return true;
  }
};

class ToyPropagator final : public StatePropagator {
 public:
  explicit ToyPropagator(ToyWorld* w) : world_(w) {}
  Propagation Propagate(const BeliefNode& from, const Control& u) override {
    ++world_->propagations;
    Propagation p;
    p.reference = MakeReference(from, u);
    for (const Particle& particle : from.particles) p.results.push_back(ToyResult(u.q_target_rad[0], particle.params.offset_x_m));
    return p;
  }
  std::vector<PropagationResult> Simulate(const std::vector<Particle>& particles, const Reference& ref) override {
    std::vector<PropagationResult> out;
    for (const Particle& particle : particles) {
      // The toy's state is its x: the end of the reference, or where the particle stands.
      const double x = ref.points.empty() ? (particle.state.mj.empty() ? 0.0 : particle.state.mj[0]) : ref.points.back().q[0];
      out.push_back(ToyResult(x, particle.params.offset_x_m));
      out.back().end_state.mj = {x};
    }
    return out;
  }
  Reference MakeReference(const BeliefNode& from, const Control& u) const override {
    JointMotionLimits fast;
    fast.velocity_rad_per_s.setConstant(1e3);
    fast.acceleration_rad_per_s2.setConstant(1e6);
    return MakeSegment(from.q_reference_rad, u.q_target_rad, u.duration_s, fast, 0.01);
  }
  double control_period_s() const override { return 0.01; }

 private:
  ToyWorld* world_;
};

std::unique_ptr<ExpansiveTreePlanner> ToyPlanner(ToyWorld* w, double settle_s, double progress_bias = 0.0,
                                                 bool keep_goal = false, double max_plan_duration_s = 0.0) {
  PlannerConfig config;
  config.keep_goal = keep_goal;
  config.max_plan_duration_s = max_plan_duration_s;
  config.grid_cell_m = 0.1;
  config.progress_bias = progress_bias;
  config.progress_pool = 3;
  AssemblyProgressConfig keys;
  keys.near_distance_m = 0.5;  // progress: particles past x = 0.5
  config.settle_time_s = settle_s;
  ValidityConfig validity;
  GoalConfig goal;
  goal.threshold_m = 1e-9;  // x >= 1
  goal.gamma = 0.5;
  return std::make_unique<ExpansiveTreePlanner>(std::make_unique<ToySampler>(), std::make_unique<ToyPropagator>(w),
                                                std::make_unique<AssemblyValidityChecker>(validity),
                                                std::make_unique<AssemblyGoal>(goal),
                                                std::make_unique<AssemblyProgressEvaluator>(keys), config);
}

BeliefNode ToyRoot() {
  BeliefNode root;
  root.particles.resize(2);
  return root;
}

TEST(PlannerTest, ToyProblemIsSolvedAndThePlanIsAPathFromTheRoot) {
  ToyWorld world;
  auto planner = ToyPlanner(&world, 0.0);
  const PlannerResult r = planner->Solve(ToyRoot(), RandomStream(1, 1), [](std::int64_t it) { return it >= 20000; });
  ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
  ASSERT_FALSE(r.controls.empty());
  // The plan is a chain of controls each within reach of the previous one, ending at x >= 1.
  double x = 0.0;
  for (const Control& u : r.controls) {
    EXPECT_LE(std::abs(u.q_target_rad[0] - x), 0.3 + 1e-12);
    EXPECT_FALSE(u.q_target_rad[0] >= 0.4 && u.q_target_rad[0] <= 0.5) << "an invalid edge is in the plan";
    x = u.q_target_rad[0];
  }
  EXPECT_GE(x, 1.0);
  EXPECT_EQ(r.final_results.size(), 2u);
  EXPECT_EQ(r.metrics.goal_fraction, 1.0);
  // Every iteration either added a node or was rejected (no IK failures here).
  const std::int64_t rejected = r.metrics.rejected[static_cast<int>(Rejection::kTorque)];
  EXPECT_GT(rejected, 0);
  EXPECT_EQ(r.metrics.nodes, r.metrics.iterations - rejected + 1);
  EXPECT_EQ(r.metrics.simulated_steps, 2 * 10 * world.propagations);  // 2 particles x the 10 steps each reports
  // The reference concatenates the plan's segments.
  EXPECT_EQ(r.reference.points.back().q[0], x);
  EXPECT_EQ(static_cast<std::int64_t>(planner->tree().size()), r.metrics.nodes);
}

// With a longest plan duration the search makes no node whose plan (with its settle hold) is
// longer: controls that would are rejected unsimulated. The toy needs at least 4 segments of 0.05 s
// (steps of at most 0.3 from 0 to 1, none ending in [0.4, 0.5]).
TEST(PlannerTest, MaxPlanDurationBoundsEveryNodeAndRejectsLongerControlsUnsimulated) {
  for (double max_s : {0.23, 0.17}) {
    ToyWorld world;
    const double settle_s = 0.02;
    auto limited = ToyPlanner(&world, settle_s, 0.0, false, max_s);
    const ExpansiveTreePlanner& planner = *limited;
    const PlannerResult r = limited->Solve(ToyRoot(), RandomStream(1, 1), [](std::int64_t it) { return it >= 5000; });
    const std::int64_t too_long = r.metrics.rejected[static_cast<int>(Rejection::kTooLong)];
    EXPECT_GT(too_long, 0) << max_s;
    for (const BeliefNode& n : planner.tree()) {
      EXPECT_LE(n.time_s, max_s + 1e-9) << "a node's plan (its hold included) within the limit";
      if (!n.control.settle) {
        EXPECT_LE(n.time_s + settle_s, max_s + 1e-9);
      }
    }
    // Rejected controls are not simulated: one propagation per other iteration and per settle hold.
    const std::int64_t rejected_simulated = r.metrics.rejected[static_cast<int>(Rejection::kTorque)];
    std::int64_t holds = 0;
    for (const BeliefNode& n : planner.tree()) holds += n.control.settle;
    EXPECT_EQ(world.propagations, r.metrics.iterations - too_long + holds);
    EXPECT_EQ(r.metrics.nodes - 1 + rejected_simulated + too_long, r.metrics.iterations + holds);
    if (max_s > 0.2) {  // room for 4 segments and the hold (5 x 0.05 s would not fit)
      ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
      EXPECT_EQ(r.controls.size(), 5u) << "four segments and the hold";
      EXPECT_LE(r.reference.duration_s(), max_s + 1e-9);
    } else {  // room for 3 segments: x <= 0.9, the goal is out of reach
      EXPECT_EQ(r.status, PlannerStatus::kTimeout);
      EXPECT_LE(r.reference.duration_s(), max_s + 1e-9);
    }
  }
  // Without the limit no control is rejected so.
  ToyWorld world;
  const PlannerResult free = ToyPlanner(&world, 0.02)->Solve(ToyRoot(), RandomStream(1, 1),
                                                              [](std::int64_t it) { return it >= 5000; });
  EXPECT_EQ(free.metrics.rejected[static_cast<int>(Rejection::kTooLong)], 0);
}

// Fails while the plan ends short of 1 + extra, offering a particle that needs that much.
class ToyValidator final : public PlanValidator {
 public:
  explicit ToyValidator(double extra, std::vector<int>* rounds) : extra_(extra), rounds_(rounds) {}
  int size() const override { return 10; }
  Result Validate(const Reference& plan, int round, const std::vector<ModelParams>&) override {
    rounds_->push_back(round);
    Result r;
    r.trials = 10;
    if (plan.points.back().q[0] >= 1.0 + extra_) {
      r.successes = 10;
    } else {
      ModelParams hard;
      hard.offset_x_m = extra_;
      r.counterexamples.assign(4, hard);
    }
    return r;
  }

 private:
  double extra_;
  std::vector<int>* rounds_;
};

std::unique_ptr<ExpansiveTreePlanner> ValidatedToyPlanner(ToyWorld* w, std::unique_ptr<PlanValidator> v, int rounds,
                                                         std::int64_t restart_after = 0) {
  PlannerConfig config;
  config.restart_after = restart_after;
  config.grid_cell_m = 0.1;
  config.settle_time_s = 0.05;
  config.validation_bar = 1.0;
  config.validation_rounds = rounds;
  config.validation_add = 1;
  GoalConfig goal;
  goal.threshold_m = 1e-9;
  goal.gamma = 0.9;  // every particle
  return std::make_unique<ExpansiveTreePlanner>(std::make_unique<ToySampler>(), std::make_unique<ToyPropagator>(w),
                                                std::make_unique<AssemblyValidityChecker>(ValidityConfig{}),
                                                std::make_unique<AssemblyGoal>(goal),
                                                std::make_unique<AssemblyProgressEvaluator>(AssemblyProgressConfig{}),
                                                config, std::move(v));
}

// A candidate that fails validation makes a failing particle join the belief; the search goes on
// until the plan holds that particle in the goal too.
TEST(PlannerTest, FailedValidationAddsAParticleThatIsInTheGoalAtTheEnd) {
  ToyWorld world;
  std::vector<int> rounds;
  auto planner = ValidatedToyPlanner(&world, std::make_unique<ToyValidator>(0.5, &rounds), 3);
  const PlannerResult r = planner->Solve(ToyRoot(), RandomStream(2, 5), [](std::int64_t it) { return it >= 20000; });
  ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
  ASSERT_GE(r.metrics.validation.size(), 2u);
  EXPECT_FALSE(r.metrics.validation.front().passed);
  EXPECT_EQ(r.metrics.validation.front().particles, 2);
  EXPECT_TRUE(r.metrics.validation.back().passed);
  EXPECT_EQ(r.metrics.validation.back().particles, 3);
  EXPECT_EQ(r.metrics.validation.back().round, 1);
  EXPECT_EQ(r.metrics.solution_validation, static_cast<int>(r.metrics.validation.size()) - 1);
  EXPECT_EQ(rounds.front(), 0);
  EXPECT_EQ(rounds.back(), 1) << "each round validates on its own set";
  EXPECT_EQ(r.metrics.particles_added, 1) << "validation_add = 1 of the 4 counterexamples";
  ASSERT_EQ(planner->tree().front().particles.size(), 3u);
  EXPECT_EQ(planner->tree().front().particles[2].params.offset_x_m, 0.5);
  // The plan's end holds the added particle in the goal: x >= 1.5.
  EXPECT_GE(r.reference.points.back().q[0], 1.5);
  ASSERT_EQ(r.final_results.size(), 3u);
  EXPECT_EQ(r.final_results[2].goal_distance_m, 0.0);
  EXPECT_EQ(r.metrics.goal_fraction, 1.0);
  // Every live node carries all three particles, each with its own progress.
  for (const BeliefNode& n : planner->tree()) {
    if (!n.alive) continue;
    ASSERT_EQ(n.particles.size(), 3u);
    ASSERT_EQ(n.in_goal.size(), 3u);
    EXPECT_EQ(n.goal_distances_m[2], std::max(0.0, 1.5 - n.tips_m[2].x()));
    EXPECT_EQ(n.tips_m[2].x(), n.tips_m[0].x()) << "the toy's particles move together";
  }
  // Without rounds the first candidate is accepted whatever its validation.
  ToyWorld w2;
  std::vector<int> rounds2;
  const PlannerResult once = ValidatedToyPlanner(&w2, std::make_unique<ToyValidator>(0.5, &rounds2), 0)
                                 ->Solve(ToyRoot(), RandomStream(2, 5), [](std::int64_t it) { return it >= 20000; });
  ASSERT_EQ(once.status, PlannerStatus::kExactSolution);
  ASSERT_EQ(once.metrics.validation.size(), 1u);
  EXPECT_EQ(once.metrics.particles_added, 0);
}

// When the budget ends after failed validations, the best candidate so far is the solution, with the
// belief it was planned for.
TEST(PlannerTest, BudgetAfterFailedValidationsKeepsTheBestCandidate) {
  ToyWorld world;
  std::vector<int> rounds;
  // A particle needing x >= 101 joins after each failure: no later candidate can pass.
  auto planner = ValidatedToyPlanner(&world, std::make_unique<ToyValidator>(100.0, &rounds), 5);
  const PlannerResult r = planner->Solve(ToyRoot(), RandomStream(2, 5), [](std::int64_t it) { return it >= 3000; });
  ASSERT_EQ(r.status, PlannerStatus::kExactSolution) << "the first candidate is kept";
  ASSERT_GE(r.metrics.validation.size(), 1u);
  EXPECT_FALSE(r.metrics.validation.front().passed);
  EXPECT_EQ(r.plan_particles, 2) << "planned for the two particles it reached the goal with";
  EXPECT_EQ(r.metrics.solution_validation, 0) << "the first candidate's validation";
  EXPECT_GE(planner->tree().front().particles.size(), 3u) << "a counterexample joined the belief";
  EXPECT_GE(r.reference.points.back().q[0], 1.0) << "the kept plan reaches the original goal";
  EXPECT_EQ(r.final_results.size(), 2u);
  EXPECT_TRUE(r.controls.back().settle);
}

// A search that stalls after a failed validation (the added particle needs x >= 101: no node gets
// it into the goal) restarts every restart_after iterations: its tree is cleared back to the root,
// which keeps the added particle, and grows anew; the best candidate stays the solution.
TEST(PlannerTest, StalledSearchRestartsFromTheAugmentedRoot) {
  constexpr std::int64_t kBudget = 3000, kAfter = 400;
  const auto ptc = [](std::int64_t it) { return it >= kBudget; };
  ToyWorld world;
  std::vector<int> rounds;
  auto planner = ValidatedToyPlanner(&world, std::make_unique<ToyValidator>(100.0, &rounds), 5, kAfter);
  const PlannerResult r = planner->Solve(ToyRoot(), RandomStream(2, 5), ptc);
  ASSERT_EQ(r.status, PlannerStatus::kExactSolution) << "the first candidate is kept";
  ASSERT_EQ(r.metrics.validation.size(), 1u) << "no node holds the added particle in the goal";
  const std::int64_t failed_at = r.metrics.validation.front().iteration;
  // A restart before iteration i whenever i - 1 - (the last failed validation or restart) >= kAfter.
  const std::int64_t expected = (kBudget - 1 - failed_at) / kAfter;
  ASSERT_GE(expected, 2) << "the toy's first candidate comes early";
  EXPECT_EQ(r.metrics.restarts, expected);
  const std::int64_t last_restart = failed_at + expected * kAfter;
  EXPECT_LE(static_cast<std::int64_t>(planner->tree().size()), kBudget - last_restart + 1)
      << "the tree holds only what grew since the last restart";
  EXPECT_GT(r.metrics.nodes, static_cast<std::int64_t>(planner->tree().size())) << "nodes counts every tree grown";
  for (const BeliefNode& n : planner->tree()) ASSERT_EQ(n.particles.size(), 3u) << "every node has the added particle";
  EXPECT_EQ(planner->tree().front().particles[2].params.offset_x_m, 100.0);
  EXPECT_EQ(r.metrics.solution_validation, 0);
  EXPECT_EQ(r.plan_particles, 2);
  EXPECT_GE(r.reference.points.back().q[0], 1.0);
  // The progress record starts again at the root at each restart.
  int at_root = 0;
  for (const ProgressRecord& p : r.metrics.progress) at_root += p.node == 0 && p.iteration > 0;
  EXPECT_GE(at_root, expected);
  // The same stream gives the same search; without restarts the first candidate comes at the same
  // iteration and the tree is never cleared.
  ToyWorld w2;
  std::vector<int> rounds2;
  const PlannerResult again =
      ValidatedToyPlanner(&w2, std::make_unique<ToyValidator>(100.0, &rounds2), 5, kAfter)->Solve(ToyRoot(), RandomStream(2, 5), ptc);
  EXPECT_EQ(again.metrics.restarts, r.metrics.restarts);
  EXPECT_EQ(again.metrics.nodes, r.metrics.nodes);
  EXPECT_EQ(again.metrics.simulated_steps, r.metrics.simulated_steps);
  ToyWorld w3;
  std::vector<int> rounds3;
  auto never = ValidatedToyPlanner(&w3, std::make_unique<ToyValidator>(100.0, &rounds3), 5);
  const PlannerResult plain = never->Solve(ToyRoot(), RandomStream(2, 5), ptc);
  EXPECT_EQ(plain.metrics.restarts, 0);
  EXPECT_EQ(plain.metrics.validation.front().iteration, failed_at);
  EXPECT_EQ(static_cast<std::int64_t>(never->tree().size()), plain.metrics.nodes);
  EXPECT_GT(static_cast<std::int64_t>(never->tree().size()), kBudget - last_restart + 1);
}

// A particle that makes part of the tree invalid prunes those nodes and their subtrees.
TEST(PlannerTest, AddedParticlesPruneTheNodesTheyMakeInvalid) {
  ToyWorld world;
  auto planner = ToyPlanner(&world, 0.0);
  const PlannerResult r = planner->Solve(ToyRoot(), RandomStream(1, 1), [](std::int64_t it) { return it >= 300; });
  const std::size_t nodes = planner->tree().size();
  ModelParams fragile;
  fragile.offset_x_m = -0.5;  // invalid beyond x = 1.1
  const std::int64_t pruned = planner->AddParticles({fragile});
  const std::vector<BeliefNode>& tree = planner->tree();
  ASSERT_EQ(tree.size(), nodes);
  std::int64_t dead = 0;
  for (std::size_t i = 1; i < tree.size(); ++i) {
    const BeliefNode& n = tree[i];
    dead += !n.alive;
    if (!tree[n.parent].alive) {
      EXPECT_FALSE(n.alive) << "a pruned node's subtree is pruned";
    }
    if (n.alive) {
      EXPECT_LE(n.mean_tip_m.x(), 1.1);
      EXPECT_EQ(n.particles.size(), 3u);
    }
    if (n.mean_tip_m.x() > 1.1) {
      EXPECT_FALSE(n.alive);
    }
  }
  EXPECT_EQ(dead, pruned);
  EXPECT_GT(pruned, 0);
  EXPECT_EQ(tree.front().particles.size(), 3u);
}

// Nodes whose control took particle i out of the goal it was in at the parent.
int NodesThatLeftTheGoal(const std::vector<BeliefNode>& tree) {
  int left = 0;
  for (std::size_t n = 1; n < tree.size(); ++n) {
    if (!tree[n].alive) continue;
    const BeliefNode& parent = tree[tree[n].parent];
    for (std::size_t i = 0; i < tree[n].in_goal.size(); ++i) left += parent.in_goal[i] && !tree[n].in_goal[i];
  }
  return left;
}

TEST(PlannerTest, KeepGoalRejectsControlsThatTakeAParticleOutOfTheGoal) {
  // Particle 0 is in the goal at x >= 1, particle 1 never (it needs x >= 6): the search runs to its
  // budget and keeps stepping back and forth across x = 1.
  BeliefNode root = ToyRoot();
  root.particles[1].params.offset_x_m = 5.0;
  auto run = [&](bool keep, ToyWorld* world) {
    auto planner = ToyPlanner(world, 0.0, 0.0, keep);
    const PlannerResult r = planner->Solve(root, RandomStream(3, 1), [](std::int64_t it) { return it >= 3000; });
    EXPECT_EQ(r.status, PlannerStatus::kTimeout);
    return std::make_pair(std::move(planner), r);
  };
  ToyWorld w0, w1;
  auto [free_planner, free_run] = run(false, &w0);
  auto [kept_planner, kept_run] = run(true, &w1);
  // Without the rule the tree steps out of the goal (the negative control); with it, never.
  EXPECT_GT(NodesThatLeftTheGoal(free_planner->tree()), 10);
  EXPECT_EQ(free_run.metrics.rejected[static_cast<int>(Rejection::kLeftGoal)], 0);
  EXPECT_EQ(NodesThatLeftTheGoal(kept_planner->tree()), 0);
  const std::int64_t left = kept_run.metrics.rejected[static_cast<int>(Rejection::kLeftGoal)];
  EXPECT_GT(left, 10);
  EXPECT_EQ(kept_run.metrics.nodes,
            kept_run.metrics.iterations - left - kept_run.metrics.rejected[static_cast<int>(Rejection::kTorque)] + 1);
  // A particle added later (in the goal at x >= 1.1) prunes the nodes where it would step out.
  bool reached_1_1 = false;
  for (const BeliefNode& n : kept_planner->tree()) reached_1_1 = reached_1_1 || n.mean_tip_m.x() >= 1.1;
  ASSERT_TRUE(reached_1_1);
  ModelParams late;
  late.offset_x_m = 0.1;
  EXPECT_GT(kept_planner->AddParticles({late}), 0);
  EXPECT_EQ(NodesThatLeftTheGoal(kept_planner->tree()), 0);
  EXPECT_EQ(kept_planner->tree().front().in_goal.size(), 3u);
}

TEST(PlannerTest, SameStreamSameTreeAndBudgetStops) {
  ToyWorld a, b;
  auto planner_a = ToyPlanner(&a, 0.0);
  const PlannerResult ra = planner_a->Solve(ToyRoot(), RandomStream(7, 3), [](std::int64_t it) { return it >= 50; });
  const PlannerResult rb = ToyPlanner(&b, 0.0)->Solve(ToyRoot(), RandomStream(7, 3), [](std::int64_t it) { return it >= 50; });
  EXPECT_EQ(ra.metrics.iterations, rb.metrics.iterations);
  EXPECT_EQ(ra.metrics.nodes, rb.metrics.nodes);
  ASSERT_EQ(ra.controls.size(), rb.controls.size());
  for (size_t i = 0; i < ra.controls.size(); ++i) EXPECT_EQ(ra.controls[i].q_target_rad, rb.controls[i].q_target_rad);
  ASSERT_EQ(ra.status, PlannerStatus::kTimeout) << "50 iterations must not reach the toy goal from this stream";
  {
    EXPECT_EQ(ra.metrics.iterations, 50);
    // On timeout the plan leads to the best node found: the largest goal fraction of the tree, at
    // the depth of the plan.
    double best_fraction = -1.0;
    for (const BeliefNode& n : planner_a->tree()) {
      if (n.alive) best_fraction = std::max(best_fraction, n.goal_fraction);
    }
    EXPECT_EQ(ra.metrics.goal_fraction, best_fraction);
    bool at_depth = false;
    for (const BeliefNode& n : planner_a->tree()) {
      at_depth = at_depth || (n.alive && n.goal_fraction == best_fraction &&
                              n.depth == static_cast<int>(ra.controls.size()));
    }
    EXPECT_TRUE(at_depth) << "no best node at the plan's depth " << ra.controls.size();
  }
}

TEST(PlannerTest, ProgressBiasExpandsTheMostAdvancedNodesAndStaysDeterministic) {
  // Half the expansions start from one of the 3 most advanced nodes; same stream, same tree.
  ToyWorld a, b, grid_only;
  auto stop = [](std::int64_t it) { return it >= 20000; };
  const PlannerResult ra = ToyPlanner(&a, 0.0, 0.5)->Solve(ToyRoot(), RandomStream(5, 1), stop);
  const PlannerResult rb = ToyPlanner(&b, 0.0, 0.5)->Solve(ToyRoot(), RandomStream(5, 1), stop);
  const PlannerResult rg = ToyPlanner(&grid_only, 0.0, 0.0)->Solve(ToyRoot(), RandomStream(5, 1), stop);
  ASSERT_EQ(ra.status, PlannerStatus::kExactSolution);
  ASSERT_EQ(rg.status, PlannerStatus::kExactSolution);
  EXPECT_EQ(ra.metrics.iterations, rb.metrics.iterations);
  ASSERT_EQ(ra.controls.size(), rb.controls.size());
  for (size_t i = 0; i < ra.controls.size(); ++i) EXPECT_EQ(ra.controls[i].q_target_rad, rb.controls[i].q_target_rad);
  // This toy rewards greed: over 20 streams, always expanding one of the 3 best nodes needs fewer
  // iterations in total than the grid.
  std::int64_t greedy = 0, grid = 0;
  for (std::uint64_t k = 0; k < 20; ++k) {
    ToyWorld w1, w2;
    greedy += ToyPlanner(&w1, 0.0, 1.0)->Solve(ToyRoot(), RandomStream(9, k), stop).metrics.iterations;
    grid += ToyPlanner(&w2, 0.0, 0.0)->Solve(ToyRoot(), RandomStream(9, k), stop).metrics.iterations;
  }
  EXPECT_LT(greedy, grid);
  PlannerConfig bad;
  bad.progress_bias = 1.5;
  EXPECT_THROW(ExpansiveTreePlanner(std::make_unique<ToySampler>(), std::make_unique<ToyPropagator>(&a),
                                    std::make_unique<AssemblyValidityChecker>(ValidityConfig{}),
                                    std::make_unique<AssemblyGoal>(GoalConfig{}),
                                    std::make_unique<AssemblyProgressEvaluator>(AssemblyProgressConfig{}), bad),
               std::invalid_argument);
}

TEST(PlannerTest, ProgressHistoryRecordsEachNewMostAdvancedNodeUpToTheGoal) {
  ToyWorld world;
  auto planner = ToyPlanner(&world, 0.05, 0.5);
  const PlannerResult r = planner->Solve(ToyRoot(), RandomStream(4, 2), [](std::int64_t it) { return it >= 20000; });
  ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
  const std::vector<ProgressRecord>& h = r.metrics.progress;
  ASSERT_GE(h.size(), 3u);
  EXPECT_EQ(h.front().iteration, 0);
  EXPECT_EQ(h.front().node, 0);
  // The toy's keys (no entry plane): particles near, goal fraction, mean dist(q).
  ASSERT_EQ(r.metrics.progress_keys.size(), 3u);
  const int near = r.metrics.ProgressKeyIndex("near_count"), fraction = r.metrics.ProgressKeyIndex("goal_fraction"),
            mean = r.metrics.ProgressKeyIndex("mean_goal_distance_m");
  ASSERT_EQ(near, 0);
  ASSERT_EQ(fraction, 1);
  ASSERT_EQ(mean, 2);
  EXPECT_EQ(r.metrics.ProgressKeyIndex("entered_count"), -1);
  const std::vector<BeliefNode>& tree = planner->tree();
  for (size_t i = 0; i < h.size(); ++i) {
    ASSERT_LT(h[i].node, static_cast<std::int64_t>(tree.size()));
    ASSERT_EQ(h[i].keys.size(), 3u);
    const BeliefNode& n = tree[static_cast<size_t>(h[i].node)];
    EXPECT_EQ(h[i].keys[near], n.progress[near]);
    EXPECT_EQ(h[i].keys[fraction], n.goal_fraction);
    EXPECT_EQ(h[i].keys[mean], n.progress[mean]);
    if (i == 0) continue;
    EXPECT_GE(h[i].iteration, h[i - 1].iteration);
    EXPECT_GE(h[i].elapsed_s, h[i - 1].elapsed_s);
    EXPECT_LE(h[i].iteration, r.metrics.iterations);
    // Each record ranks above the one before: more particles near, or as many and closer.
    const std::vector<double>&a = h[i].keys, &b = h[i - 1].keys;
    const bool advanced = a[near] > b[near] ||
                          (a[near] == b[near] &&
                           (a[fraction] > b[fraction] || (a[fraction] == b[fraction] && a[mean] < b[mean])));
    EXPECT_TRUE(advanced || i + 1 == h.size()) << "record " << i;
  }
  // The last record is the confirmed goal node, the plan's end.
  EXPECT_EQ(h.back().iteration, r.metrics.iterations);
  EXPECT_EQ(h.back().keys[fraction], 1.0);
  EXPECT_TRUE(tree[static_cast<size_t>(h.back().node)].control.settle);
  EXPECT_EQ(h.back().node + 1, r.metrics.nodes);
}

TEST(PlannerTest, EntryPlaneCountsTheParticlesPastIt) {
  AssemblyProgressConfig e;
  e.entry_point_m = Eigen::Vector3d(0.7, 0, 0);
  e.entry_normal = Eigen::Vector3d(-1, 0, 0);  // pointing back: "past" is x > 0.7
  EXPECT_FALSE(PastEntry(e, Eigen::Vector3d(0.8, 0, 0))) << "the plane is off by default";
  e.entry = true;
  EXPECT_TRUE(PastEntry(e, Eigen::Vector3d(0.8, 5, -5)));
  EXPECT_FALSE(PastEntry(e, Eigen::Vector3d(0.6, 0, 0)));
  EXPECT_FALSE(PastEntry(e, Eigen::Vector3d(0.7, 0, 0))) << "on the plane is not past it";
  // In a search, every node counts its particles past the plane (the toy's two share a position).
  ToyWorld w;
  PlannerConfig c;
  c.grid_cell_m = 0.1;
  c.progress_bias = 0.5;
  c.progress_pool = 3;
  c.settle_time_s = 0.0;
  GoalConfig goal;
  goal.threshold_m = 1e-9;
  goal.gamma = 0.5;
  ExpansiveTreePlanner planner(std::make_unique<ToySampler>(), std::make_unique<ToyPropagator>(&w),
                               std::make_unique<AssemblyValidityChecker>(ValidityConfig{}),
                               std::make_unique<AssemblyGoal>(goal), std::make_unique<AssemblyProgressEvaluator>(e), c);
  const PlannerResult r = planner.Solve(ToyRoot(), RandomStream(3, 1), [](std::int64_t it) { return it >= 20000; });
  ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
  ASSERT_EQ(r.metrics.ProgressKeyIndex("entered_count"), 0) << "the entry plane's key ranks first";
  int past = 0;
  for (const BeliefNode& n : planner.tree()) {
    if (n.parent < 0) continue;
    EXPECT_EQ(n.progress[0], n.mean_tip_m.x() > 0.7 ? 2 : 0) << "node at x = " << n.mean_tip_m.x();
    past += n.progress[0] > 0;
  }
  EXPECT_GT(past, 0);
}

TEST(PlannerTest, SummarizeParticlesAveragesAndTheAssemblyEvaluatorCountsTheProgressKeys) {
  AssemblyProgressConfig c;
  c.near_distance_m = 0.01;
  c.entry = true;
  c.entry_point_m = Eigen::Vector3d(0, 0, 0.02);  // past: below z = 0.02
  const AssemblyProgressEvaluator evaluator(c);
  BeliefNode n;
  n.mean_tip_m = Eigen::Vector3d(7, 7, 7);  // overwritten, not accumulated
  SummarizeParticles({Eigen::Vector3d(0, 0, 0.03), Eigen::Vector3d(0.002, 0, 0.01), Eigen::Vector3d(0.004, 0, 0.0)},
                     {0.03, 0.009, 0.0}, &n);
  n.goal_fraction = 0.25;
  EXPECT_NEAR((n.mean_tip_m - Eigen::Vector3d(0.002, 0, 0.04 / 3)).norm(), 0.0, 1e-15);
  EXPECT_EQ(evaluator.Projection(n), n.mean_tip_m);
  // The keys, most significant first: entered, near, goal fraction (larger is better), mean dist(q).
  const std::vector<ProgressKey>& keys = evaluator.Keys();
  ASSERT_EQ(keys.size(), 4u);
  const char* names[] = {"entered_count", "near_count", "goal_fraction", "mean_goal_distance_m"};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(keys[i].name, names[i]);
    EXPECT_EQ(keys[i].sense, i < 3 ? ProgressKey::Sense::kLargerIsBetter : ProgressKey::Sense::kSmallerIsBetter);
  }
  const std::vector<double> v = evaluator.Evaluate(n);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_NEAR(v[3], 0.013, 1e-15);
  EXPECT_EQ(v[1], 2);
  EXPECT_EQ(v[0], 2);
  EXPECT_EQ(v[2], 0.25);
  // Without the plane and the near distance those keys are not there.
  const AssemblyProgressEvaluator plain{AssemblyProgressConfig{}};
  ASSERT_EQ(plain.Keys().size(), 2u);
  EXPECT_EQ(plain.Keys()[0].name, "goal_fraction");
  EXPECT_EQ(plain.Evaluate(n), (std::vector<double>{0.25, v[3]}));
  EXPECT_THROW(SummarizeParticles({Eigen::Vector3d::Zero()}, {}, &n), std::invalid_argument);
  EXPECT_THROW(evaluator.Evaluate(BeliefNode{}), std::invalid_argument);
  // Goal membership: the flags in particle order and the share of particles in the goal.
  SetGoalMembership({1, 0, 1}, &n);
  EXPECT_EQ(n.in_goal, (std::vector<std::uint8_t>{1, 0, 1}));
  EXPECT_DOUBLE_EQ(n.goal_fraction, 2.0 / 3.0);
  SetGoalMembership({0, 0}, &n);
  EXPECT_EQ(n.goal_fraction, 0.0);
  EXPECT_THROW(SetGoalMembership({}, &n), std::invalid_argument);
}

// A node evaluator the engine knows nothing about: a node's place is `projection` of its mean tip,
// its keys whatever `keys` computes from its mean tip's x.
class ToyEvaluator final : public NodeEvaluator {
 public:
  ToyEvaluator(std::vector<ProgressKey> keys, std::function<std::vector<double>(double x)> values,
               bool collapse_projection = false)
      : keys_(std::move(keys)), values_(std::move(values)), collapse_(collapse_projection) {}
  Eigen::Vector3d Projection(const BeliefNode& node) const override {
    return collapse_ ? Eigen::Vector3d::Zero() : node.mean_tip_m;
  }
  const std::vector<ProgressKey>& Keys() const override { return keys_; }
  std::vector<double> Evaluate(const BeliefNode& node) const override { return values_(node.mean_tip_m.x()); }

 private:
  std::vector<ProgressKey> keys_;
  std::function<std::vector<double>(double)> values_;
  bool collapse_;
};

// Pure greed (progress bias 1, a pool of one) over a goal it never satisfies, ranked by the toy's keys.
PlannerResult GreedyToySearch(std::unique_ptr<NodeEvaluator> evaluator, std::vector<BeliefNode>* tree) {
  ToyWorld w;
  PlannerConfig c;
  c.grid_cell_m = 0.1;
  c.settle_time_s = 0.0;
  c.progress_bias = 1.0;
  c.progress_pool = 1;
  GoalConfig goal;
  goal.threshold_m = 1e-9;
  goal.gamma = 1.0;  // never satisfied
  ExpansiveTreePlanner planner(std::make_unique<ToySampler>(), std::make_unique<ToyPropagator>(&w),
                               std::make_unique<AssemblyValidityChecker>(ValidityConfig{}),
                               std::make_unique<AssemblyGoal>(goal), std::move(evaluator), c);
  const PlannerResult r = planner.Solve(ToyRoot(), RandomStream(6, 1), [](std::int64_t it) { return it >= 400; });
  *tree = planner.tree();
  return r;
}

TEST(PlannerTest, TheRankingFollowsTheEvaluatorsKeysInOrderEachByItsSense) {
  // First the nodes in the band 0.6 <= x <= 0.9, then the nearest to x = 1.2 (smaller is better): the
  // keys disagree past the band, so the lead is the band's last node below 0.9 only if both count,
  // in order, each by its sense.
  const std::vector<ProgressKey> keys = {{"in_band", ProgressKey::Sense::kLargerIsBetter},
                                         {"offset_from_1.2_m", ProgressKey::Sense::kSmallerIsBetter}};
  auto values = [](double x) { return std::vector<double>{x >= 0.6 && x <= 0.9 ? 1.0 : 0.0, std::abs(x - 1.2)}; };
  std::vector<BeliefNode> tree;
  const PlannerResult r = GreedyToySearch(std::make_unique<ToyEvaluator>(keys, values), &tree);
  ASSERT_EQ(r.status, PlannerStatus::kTimeout);
  ASSERT_EQ(r.metrics.progress_keys.size(), 2u);
  EXPECT_EQ(r.metrics.progress_keys[1].name, "offset_from_1.2_m");
  EXPECT_EQ(r.metrics.progress_keys[1].sense, ProgressKey::Sense::kSmallerIsBetter);
  // The test's own lexicographic ranking; ties go to the older node.
  auto ahead = [](const std::vector<double>& a, const std::vector<double>& b) {
    return a[0] != b[0] ? a[0] > b[0] : a[1] < b[1];
  };
  std::size_t best = 0;
  bool beyond_band = false;
  for (std::size_t n = 0; n < tree.size(); ++n) {
    ASSERT_EQ(tree[n].progress, values(tree[n].mean_tip_m.x()));
    if (ahead(tree[n].progress, tree[best].progress)) best = n;
    beyond_band = beyond_band || tree[n].mean_tip_m.x() > 0.9;
  }
  EXPECT_TRUE(beyond_band) << "the tree reaches past the band: the second key alone would rank another node first";
  const std::vector<ProgressRecord>& h = r.metrics.progress;
  ASSERT_GE(h.size(), 2u);
  EXPECT_EQ(h.back().node, static_cast<std::int64_t>(best)) << "the last lead is the tree's best by the keys";
  EXPECT_GT(tree[best].mean_tip_m.x(), 0.89) << "greed on the keys homes in on the band's end";
  EXPECT_LE(tree[best].mean_tip_m.x(), 0.9);
  for (std::size_t i = 0; i < h.size(); ++i) {
    EXPECT_EQ(h[i].keys, tree[static_cast<std::size_t>(h[i].node)].progress);
    if (i > 0) {
      EXPECT_TRUE(ahead(h[i].keys, h[i - 1].keys)) << "record " << i;
    }
  }
  // The selection grid files nodes under the evaluator's projection.
  EXPECT_GT(r.metrics.grid_cells, 1);
  std::vector<BeliefNode> collapsed_tree;
  EXPECT_EQ(GreedyToySearch(std::make_unique<ToyEvaluator>(keys, values, true), &collapsed_tree).metrics.grid_cells, 1);
  // A key without a name or named twice, or the wrong number of values, is refused.
  std::vector<BeliefNode> unused;
  EXPECT_THROW(GreedyToySearch(std::make_unique<ToyEvaluator>(std::vector<ProgressKey>{{"", {}}}, values), &unused),
               std::invalid_argument);
  EXPECT_THROW(GreedyToySearch(std::make_unique<ToyEvaluator>(std::vector<ProgressKey>{keys[0], keys[0]}, values),
                               &unused),
               std::invalid_argument);
  EXPECT_THROW(GreedyToySearch(std::make_unique<ToyEvaluator>(std::vector<ProgressKey>{keys[0]}, values), &unused),
               std::logic_error);
  EXPECT_THROW(GreedyToySearch(nullptr, &unused), std::invalid_argument);
}

TEST(PlannerTest, SettleHoldConfirmsTheGoalAndEndsThePlan) {
  ToyWorld world;
  const PlannerResult r =
      ToyPlanner(&world, 0.2)->Solve(ToyRoot(), RandomStream(1, 1), [](std::int64_t it) { return it >= 20000; });
  ASSERT_EQ(r.status, PlannerStatus::kExactSolution);
  ASSERT_GE(r.controls.size(), 2u);
  EXPECT_TRUE(r.controls.back().settle);
  EXPECT_EQ(r.controls.back().q_target_rad, r.controls[r.controls.size() - 2].q_target_rad);
  EXPECT_DOUBLE_EQ(r.controls.back().duration_s, 0.2);
  for (size_t i = 0; i + 1 < r.controls.size(); ++i) EXPECT_FALSE(r.controls[i].settle);
}

TEST(PlannerTest, GridSelectionFavoursSparseCells) {
  // 90 nodes in one cell, 10 in another: each cell is chosen half the time, so a node of the
  // sparse cell is chosen 9 times as often as a node of the dense one.
  GridNodeSelector grid(0.01);
  for (int i = 0; i < 90; ++i) grid.Add(i, Eigen::Vector3d(0.001 + 1e-5 * i, 0.002, 0.003));
  for (int i = 90; i < 100; ++i) grid.Add(i, Eigen::Vector3d(0.051, 0.002, -0.003));
  EXPECT_EQ(grid.cells(), 2u);
  RandomStream rng(3, 0);
  const int draws = 40000;
  std::vector<int> count(100, 0);
  for (int i = 0; i < draws; ++i) ++count[grid.Select(rng)];
  int sparse = 0;
  for (int i = 90; i < 100; ++i) sparse += count[i];
  // Binomial(40000, 0.5): sd 100.
  EXPECT_NEAR(sparse, draws / 2, 400);
  const double per_sparse = sparse / 10.0, per_dense = (draws - sparse) / 90.0;
  EXPECT_NEAR(per_sparse / per_dense, 9.0, 0.9);
  // Within a cell the choice is uniform: chi-square over the 90 dense nodes (89 dof, p = 0.999: 135).
  double chi2 = 0;
  const double expected = (draws - sparse) / 90.0;
  for (int i = 0; i < 90; ++i) chi2 += (count[i] - expected) * (count[i] - expected) / expected;
  EXPECT_LT(chi2, 135.0);
}

TEST(PlannerTest, GridCellsSplitAtCellBoundaries) {
  GridNodeSelector grid(0.002);
  grid.Add(0, Eigen::Vector3d(0.0005, 0, 0));
  grid.Add(1, Eigen::Vector3d(0.0019, 0, 0));    // same cell
  grid.Add(2, Eigen::Vector3d(0.0021, 0, 0));    // next cell in x
  grid.Add(3, Eigen::Vector3d(-0.0001, 0, 0));   // negative side
  grid.Add(4, Eigen::Vector3d(0.0005, 0, 0.01)); // another z
  EXPECT_EQ(grid.cells(), 4u);
}

TEST(PlannerTest, BudgetsTerminate) {
  const Budget iterations(0.0, 10);
  EXPECT_FALSE(iterations.Exhausted(9));
  EXPECT_TRUE(iterations.Exhausted(10));
  const Budget time(1e-9, 0);
  while (time.elapsed_s() < 1e-8) {
  }
  EXPECT_TRUE(time.Exhausted(0));
  EXPECT_THROW(Budget(0.0, 0), std::invalid_argument);
  EXPECT_THROW(Budget(-1.0, 5), std::invalid_argument);
}

TEST(PlannerTest, ValidityCheckerNamesTheFirstViolatedBound) {
  ValidityConfig c;
  c.torque_ratio_max = 0.8;
  c.penetration_max_m = 0.001;
  c.contact_force_max_N = 100;
  const AssemblyValidityChecker check(c);
  std::vector<PropagationResult> ok(3);
  for (PropagationResult& r : ok) {
    r.peak_torque_ratio = 0.5;
    r.max_penetration_m = 1e-4;
    r.peak_contact_force_N = 50;
  }
  EXPECT_EQ(check.Check(ok), Rejection::kNone);
  auto with = [&](auto edit) {
    std::vector<PropagationResult> v = ok;
    edit(v[1]);
    return check.Check(v);
  };
  EXPECT_EQ(with([](PropagationResult& r) { r.peak_torque_ratio = 0.81; }), Rejection::kTorque);
  EXPECT_EQ(with([](PropagationResult& r) { r.peak_torque_ratio = 0.8; }), Rejection::kNone);  // bound inclusive
  EXPECT_EQ(with([](PropagationResult& r) { r.max_penetration_m = 0.0011; }), Rejection::kPenetration);
  EXPECT_EQ(with([](PropagationResult& r) { r.peak_contact_force_N = 101; }), Rejection::kContactForce);
  EXPECT_EQ(with([](PropagationResult& r) { r.instability = kContactFull; }), Rejection::kInstability);
  EXPECT_EQ(with([](PropagationResult& r) {
              r.instability = kBadAcceleration;
              r.peak_torque_ratio = 5;
            }),
            Rejection::kInstability);
}

TEST(PlannerTest, GoalNeedsMoreThanGammaOfTheParticles) {
  GoalConfig c;
  c.threshold_m = 0.002;
  c.gamma = 0.8;
  const AssemblyGoal goal(c);
  std::vector<PropagationResult> r(10);
  for (int i = 0; i < 10; ++i) r[i].goal_distance_m = i < 8 ? 0.001 : 0.01;
  EXPECT_DOUBLE_EQ(goal.Fraction(r), 0.8);
  EXPECT_FALSE(goal.Satisfied(goal.Fraction(r)));  // 8/10 is not more than 0.8
  r[8].goal_distance_m = 0.0019;
  EXPECT_DOUBLE_EQ(goal.Fraction(r), 0.9);
  EXPECT_TRUE(goal.Satisfied(goal.Fraction(r)));
  r[0].instability = kNonFinite;  // an unstable particle never counts
  EXPECT_DOUBLE_EQ(goal.Fraction(r), 0.8);
  r[9].goal_distance_m = 0.002;  // the threshold is strict
  EXPECT_DOUBLE_EQ(goal.Fraction(r), 0.8);
}

}  // namespace
}  // namespace rcap
