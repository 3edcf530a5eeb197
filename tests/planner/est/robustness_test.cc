// Held-out validation, the robustness estimate and the shortening pass, on real PEG plans.
#include <cstring>
#include <set>

#include <gtest/gtest.h>

#include "planner/est/assembly.h"
#include "planner/est/shorten.h"
#include "tests/support/peg_fixture.h"

namespace rcap {
namespace {

class RobustnessTest : public testing::MujocoTest {
 protected:
  Scenario scenario_ = LoadScenario("peg");

  // Plans with no validation, estimate or shortening unless a test asks for them.
  static PlanRequest Request(Method m, int particles, std::uint64_t seed, std::int64_t iterations) {
    PlanRequest r;
    r.method = m;
    r.particles = particles;
    r.seed = seed;
    r.time_budget_s = 0;
    r.max_iterations = iterations;
    r.scale = DrawScale::kLogUniform;
    r.design = Design::kRandom;
    r.validation_particles = 0;
    r.estimate_particles = 0;
    r.shorten_checks = 0;
    return r;
  }

  // Executes a plan (with the settle hold) for one parameter vector: the evaluator's verdict.
  Failure Execute(const Reference& plan, const ModelParams& p) {
    ParticleSimulator sim(scenario_);
    const PropagationResult r =
        sim.Simulate(Particle{InitialState(scenario_), p}, WithHold(plan, scenario_.config().goal.settle_time_s));
    return Assess(r, scenario_.config().validity, scenario_.config().goal);
  }

  // A solved EST plan (seed 11) behind a 6 s detour (up, sideways, back over the start), its belief,
  // and `n` check particles (grasp offsets).
  void DetourPlan(int n, std::vector<Control>* controls, std::vector<ModelParams>* belief,
                  std::vector<ModelParams>* checks) {
    const PlannedTrajectory t = PlanTrajectory(scenario_, Request(Method::kEst, 1, 11, 3000), 0);
    ASSERT_EQ(t.result.status, PlannerStatus::kExactSolution);
    IkSolver ik(scenario_.model(), scenario_.tip_site());
    Pose start = ik.Forward(scenario_.config().initial_q_rad);
    for (const Eigen::Vector3d& d : {Eigen::Vector3d(0, 0, 0.01), Eigen::Vector3d(0.015, 0.01, 0.01), Eigen::Vector3d(0, 0, 0)}) {
      Pose p = start;
      p.position_m += d;
      Control u;
      const IkResult r = ik.Solve(p, controls->empty() ? scenario_.config().initial_q_rad : controls->back().q_target_rad);
      ASSERT_TRUE(r.converged);
      u.q_target_rad = r.q;
      u.duration_s = 2.0;
      controls->push_back(u);
    }
    controls->insert(controls->end(), t.result.controls.begin(), t.result.controls.end());
    *belief = t.particles;
    const CounterRng rng(5, 9);
    for (int i = 0; i < n; ++i) checks->push_back(PlanningParams(scenario_, Uncertainty::kGraspOffset, DrawScale::kUniform, rng, i));
  }
};

// An unset N is the scenario's belief.particles; a given one stays; EST's is always 1.
TEST_F(RobustnessTest, AnUnsetParticleCountIsTheScenarios) {
  ScenarioConfig c = scenario_.config();
  c.belief.particles = 7;
  const Scenario seven(c);
  PlanRequest req;
  EXPECT_EQ(ResolveRequest(seven, req).particles, 7);
  EXPECT_EQ(MethodParticles(seven, req, 0).size(), 7u);
  req.particles = 3;
  EXPECT_EQ(ResolveRequest(seven, req).particles, 3);
  req.method = Method::kEst;
  EXPECT_EQ(ResolveRequest(seven, req).particles, 1);
  EXPECT_EQ(ResolveRequest(scenario_, PlanRequest{}).particles, 20) << "peg.ini's N";
}

// An unset budget is the scenario's [budget]; a given one overrides its own key only; both 0 is refused.
TEST_F(RobustnessTest, AnUnsetBudgetIsTheScenarios) {
  ScenarioConfig c = scenario_.config();
  c.budget.max_iterations = 77;
  c.budget.time_s = 0.0;
  const Scenario s(c);
  PlanRequest req;
  EXPECT_EQ(*ResolveRequest(s, req).max_iterations, 77);
  EXPECT_EQ(*ResolveRequest(s, req).time_budget_s, 0.0);
  req.time_budget_s = 5.0;
  EXPECT_EQ(*ResolveRequest(s, req).max_iterations, 77);
  EXPECT_EQ(*ResolveRequest(s, req).time_budget_s, 5.0);
  req.max_iterations = 0;
  EXPECT_EQ(*ResolveRequest(s, req).max_iterations, 0);
  req.time_budget_s = 0.0;
  EXPECT_THROW(ResolveRequest(s, req), std::invalid_argument);
  EXPECT_EQ(*ResolveRequest(scenario_, PlanRequest{}).max_iterations, 6000) << "peg.ini's budget";
}

// The search's settings come from the scenario's INI: selection, the validation bar, augmentation
// and the stalled-search restart.
TEST_F(RobustnessTest, TheSearchConfigIsTheScenarios) {
  ScenarioConfig c = scenario_.config();
  c.validation.bar = 0.8;
  c.validation.add = 4;
  c.validation.rounds = 6;
  c.validation.restart_after = 1234;
  c.selection.progress_pool = 7;
  c.validity.max_plan_duration_s = 45.0;
  const PlannerConfig p = AssemblyPlannerConfig(Scenario(c));
  EXPECT_EQ(p.max_plan_duration_s, 45.0);
  EXPECT_EQ(AssemblyPlannerConfig(scenario_).max_plan_duration_s, 0.0) << "peg.ini sets no longest plan";
  EXPECT_EQ(p.validation_bar, 0.8);
  EXPECT_EQ(p.validation_add, 4);
  EXPECT_EQ(p.validation_rounds, 6);
  EXPECT_EQ(p.restart_after, 1234);
  EXPECT_EQ(p.progress_pool, 7);
  EXPECT_EQ(AssemblyPlannerConfig(scenario_).restart_after, 0) << "peg.ini restarts no search";
  EXPECT_EQ(AssemblyPlannerConfig(scenario_).validation_bar, 1.0)
      << "peg.ini passes a candidate only when all its validation particles succeed (since 2026-12-24)";
  // peg.ini's goal: a belief of 20 is a candidate only with all 20 in, one of 36 with 35.
  const AssemblyGoal goal(scenario_.config().goal);
  EXPECT_EQ(GoalSlack(goal, 20), 0);
  EXPECT_EQ(GoalSlack(goal, 36), 1);
  EXPECT_EQ(GoalSlack(goal, 10), 0);
}

// The one budget rule rcap-plan and rcap-ompl-est share: each given budget overrides its own key.
TEST_F(RobustnessTest, ResolveBudgetOverridesEachKeyAlone) {
  const BudgetConfig scenario{77, 4.5};
  EXPECT_EQ(ResolveBudget(scenario, std::nullopt, std::nullopt).max_iterations, 77);
  EXPECT_EQ(ResolveBudget(scenario, std::nullopt, std::nullopt).time_s, 4.5);
  EXPECT_EQ(ResolveBudget(scenario, 0.0, std::nullopt).max_iterations, 77);
  EXPECT_EQ(ResolveBudget(scenario, 0.0, std::nullopt).time_s, 0.0);
  EXPECT_EQ(ResolveBudget(scenario, std::nullopt, 0).time_s, 4.5);
  EXPECT_EQ(ResolveBudget(scenario, std::nullopt, 0).max_iterations, 0);
  EXPECT_EQ(ResolveBudget(scenario, 2.0, 9).time_s, 2.0);
  EXPECT_EQ(ResolveBudget(scenario, 2.0, 9).max_iterations, 9);
  EXPECT_THROW(ResolveBudget(scenario, 0.0, 0), std::invalid_argument);
  EXPECT_THROW(ResolveBudget(BudgetConfig{0, 4.5}, 0.0, std::nullopt), std::invalid_argument);
  EXPECT_THROW(ResolveBudget(scenario, -1.0, std::nullopt), std::invalid_argument);
  EXPECT_THROW(ResolveBudget(scenario, std::nullopt, -1), std::invalid_argument);
}

// The held-out streams are apart from the planning particles' (seed, 2k) and search's (seed, 2k+1)
// streams of every trajectory, from the evaluator's, and from each other.
TEST_F(RobustnessTest, HeldOutStreamsNeverMeetThePlanningStreams) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t k : {0ull, 1ull, 7ull, 99999ull, (1ull << 40) - 1}) {
    for (int r = 0; r < 256; ++r) EXPECT_TRUE(seen.insert(ValidationStream(k, r)).second);
    EXPECT_TRUE(seen.insert(EstimateStream(k)).second);
    EXPECT_TRUE(seen.insert(ShortenStream(k)).second);
    EXPECT_TRUE(seen.insert(GuardStream(k)).second);
  }
  for (std::uint64_t s : seen) {
    EXPECT_GE(s, 1ull << 56) << "held-out streams live above every planning stream 2k, 2k+1 of k < 2^55";
    EXPECT_NE(s, 0x65766131ull) << "and apart from rcap-evaluate's";
  }
  // The validation sets differ from the belief and from each other round by round.
  PlanRequest req = ResolveRequest(scenario_, Request(Method::kMbest, 5, 3, 1));
  req.validation_particles = 8;
  const HeldOutValidator v(scenario_, req, 0, 1);
  const std::vector<ModelParams> belief = MethodParticles(scenario_, req, 0);
  const std::vector<ModelParams> r0 = v.Set(0), r1 = v.Set(1);
  ASSERT_EQ(r0.size(), 8u);
  for (const ModelParams& a : r0) {
    for (const ModelParams& b : belief) EXPECT_NE(a.offset_x_m, b.offset_x_m);
    for (const ModelParams& b : r1) EXPECT_NE(a.friction, b.friction);
    EXPECT_GE(a.friction, scenario_.config().friction.plan_min);
    EXPECT_LE(a.friction, scenario_.config().friction.plan_max);
  }
}

// An EST plan fits the nominal model: held-out draws fail some of the time, and the estimate and
// the validator count exactly the executions that fail when replayed one by one.
TEST_F(RobustnessTest, EstimateAndValidationCountTheExecutionsThatFail) {
  const PlannedTrajectory t = PlanTrajectory(scenario_, Request(Method::kEst, 1, 11, 3000), 0);
  ASSERT_EQ(t.result.status, PlannerStatus::kExactSolution);
  const int n = 24;
  const RobustnessEstimate e = EstimateRobustness(scenario_, t.result.reference, n, 11, 0, 2);
  EXPECT_EQ(e.trials, n);
  EXPECT_GT(e.successes, 0);
  EXPECT_LT(e.successes, n) << "a nominal plan fails some off-nominal executions";
  EXPECT_LE(e.lower, e.rate());
  EXPECT_GE(e.upper, e.rate());
  // The same draws, executed one at a time.
  const CounterRng rng(11, EstimateStream(0));
  int successes = 0;
  for (int i = 0; i < n; ++i) successes += Execute(t.result.reference, EvaluationParams(scenario_, VaryAll(scenario_), rng, i)) == Failure::kNone;
  EXPECT_EQ(successes, e.successes);

  PlanRequest req = ResolveRequest(scenario_, Request(Method::kMbest, 3, 11, 1));
  req.validation_particles = 16;
  ScenarioConfig c = scenario_.config();
  c.validation.pick = CounterexamplePick::kNearest;
  const Scenario nearest_scenario(c);
  HeldOutValidator validator(nearest_scenario, req, 0, 2);
  const std::vector<ModelParams> belief = MethodParticles(scenario_, req, 0);
  const PlanValidator::Result all = validator.Validate(t.result.reference, 0, belief);
  EXPECT_EQ(all.trials, 16);
  EXPECT_EQ(all.successes + static_cast<int>(all.counterexamples.size()), 16);
  ASSERT_FALSE(all.counterexamples.empty());
  for (const ModelParams& p : all.counterexamples) EXPECT_NE(Execute(t.result.reference, p), Failure::kNone);
  int validated = 0;
  for (const ModelParams& p : validator.Set(0)) validated += Execute(t.result.reference, p) == Failure::kNone;
  EXPECT_EQ(validated, all.successes);

  // validation.pick = novel: the same failing particles, farthest from the belief first.
  c.validation.pick = CounterexamplePick::kNovel;
  const Scenario novel_scenario(c);
  HeldOutValidator novel(novel_scenario, req, 0, 2);
  const PlanValidator::Result v = novel.Validate(t.result.reference, 0, belief);
  EXPECT_EQ(v.successes, all.successes);
  ASSERT_EQ(v.counterexamples.size(), all.counterexamples.size());
  ASSERT_GE(v.counterexamples.size(), 3u) << "the nominal plan fails enough draws to rank";
  auto gap = [&](const ModelParams& p, const std::vector<ModelParams>& from) {
    const std::vector<double> x = PlanningBoxCoordinates(scenario_, Uncertainty::kOffsetAndModel, p);
    double d = INFINITY;
    for (const ModelParams& q : from) {
      const std::vector<double> y = PlanningBoxCoordinates(scenario_, Uncertainty::kOffsetAndModel, q);
      double d2 = 0.0;
      for (std::size_t k = 0; k < x.size(); ++k) d2 += (x[k] - y[k]) * (x[k] - y[k]);
      d = std::min(d, d2);
    }
    return d;
  };
  for (const ModelParams& p : all.counterexamples) EXPECT_LE(gap(p, belief), gap(v.counterexamples[0], belief));
  std::multiset<double> a, b;
  for (const ModelParams& p : all.counterexamples) a.insert(p.friction);
  for (const ModelParams& p : v.counterexamples) b.insert(p.friction);
  EXPECT_EQ(a, b);
  bool reordered = false;
  for (std::size_t i = 0; i < v.counterexamples.size(); ++i) {
    reordered |= v.counterexamples[i].friction != all.counterexamples[i].friction;
  }
  EXPECT_TRUE(reordered) << "on this plan the novel order differs from the nearest-first one";

  // validation.pick = mixed: the nearest first, then the failing particle farthest from the belief
  // and the nearest one; the same failing set.
  c.validation.pick = CounterexamplePick::kMixed;
  const Scenario mixed_scenario(c);
  HeldOutValidator mixed(mixed_scenario, req, 0, 2);
  const PlanValidator::Result m = mixed.Validate(t.result.reference, 0, belief);
  ASSERT_EQ(m.counterexamples.size(), all.counterexamples.size());
  EXPECT_EQ(m.counterexamples[0].friction, all.counterexamples[0].friction);
  std::vector<ModelParams> covered = belief;
  covered.push_back(m.counterexamples[0]);
  for (const ModelParams& p : all.counterexamples) EXPECT_LE(gap(p, covered), gap(m.counterexamples[1], covered));
  EXPECT_GT(gap(m.counterexamples[1], covered), 0.0) << "the second is not the nearest again";
  std::multiset<double> mf;
  for (const ModelParams& p : m.counterexamples) mf.insert(p.friction);
  EXPECT_EQ(mf, a);
}

// Shortening a plan with a detour removes it; the belief still reaches the goal and the check set
// fails no more often; the result is the same for 1 and 2 threads.
TEST_F(RobustnessTest, ShorteningDropsADetourWithoutLosingSuccesses) {
  std::vector<Control> controls;
  std::vector<ModelParams> belief, checks;
  ASSERT_NO_FATAL_FAILURE(DetourPlan(6, &controls, &belief, &checks));

  std::vector<Control> one = controls, two = controls;
  std::vector<ShortenStats> reported;
  const ShortenStats a = ShortenPlan(scenario_, belief, checks, 25, 1, &one,
                                     [&](const ShortenStats& so_far, int max_checks) {
                                       EXPECT_EQ(max_checks, 25);
                                       reported.push_back(so_far);
                                     });
  const ShortenStats b = ShortenPlan(scenario_, belief, checks, 25, 2, &two);
  // Progress after every candidate: one report per check, in order, the last one the result.
  ASSERT_EQ(static_cast<int>(reported.size()), a.checks);
  for (std::size_t i = 0; i < reported.size(); ++i) {
    EXPECT_EQ(reported[i].checks, static_cast<int>(i) + 1);
    if (i > 0) {
      EXPECT_GE(reported[i].accepted, reported[i - 1].accepted);
    }
  }
  EXPECT_EQ(reported.back().accepted, a.accepted);
  EXPECT_GT(a.accepted, 0);
  EXPECT_LT(a.duration_after_s, a.duration_before_s - 6.0) << "the 6 s detour goes";
  EXPECT_GE(a.check_successes_after, a.check_successes_before);
  EXPECT_GE(a.belief_successes_after, a.belief_successes_before);
  EXPECT_LE(a.checks, 25);
  EXPECT_TRUE(one.back().settle) << "the settle hold stays the last control";
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].q_target_rad, two[i].q_target_rad);
    EXPECT_EQ(one[i].duration_s, two[i].duration_s);
  }
  EXPECT_EQ(a.checks, b.checks);
  // Replayed from scratch, the shortened plan does what the pass says.
  const Reference ref = ControlsReference(scenario_, one);
  EXPECT_NEAR(ref.duration_s(), a.duration_after_s, 1e-9);
  EXPECT_EQ(Execute(ref, belief[0]), Failure::kNone) << "the nominal particle still succeeds";
  int successes = 0;
  for (const ModelParams& p : checks) successes += Execute(ref, p) == Failure::kNone;
  EXPECT_EQ(successes, a.check_successes_after);
}

// The pass runs first the particles that sank earlier candidates: it keeps exactly the changes the
// index order keeps, for any thread count, and runs fewer particle executions to find them.
TEST_F(RobustnessTest, ShorteningTriesTheParticlesThatSankEarlierCandidatesFirst) {
  std::vector<Control> controls;
  std::vector<ModelParams> belief, checks;
  ASSERT_NO_FATAL_FAILURE(DetourPlan(40, &controls, &belief, &checks));
  std::vector<Control> by_index = controls, by_losses = controls, by_losses_two = controls;
  // The offsets as the belief and the plan's own nominal particle as the check set, last in the index
  // order: the candidates that only it fails are found out at the end of every index-order run.
  const ShortenStats a = ShortenPlan(scenario_, checks, belief, 25, 1, &by_index, {}, ShortenOrder::kByIndex);
  const ShortenStats b = ShortenPlan(scenario_, checks, belief, 25, 1, &by_losses, {}, ShortenOrder::kByLosses);
  const ShortenStats c = ShortenPlan(scenario_, checks, belief, 25, 2, &by_losses_two);
  ASSERT_GT(a.checks - a.accepted, 2) << "candidates are turned down, or there is nothing to order";
  for (const ShortenStats* st : {&b, &c}) {
    EXPECT_EQ(st->checks, a.checks);
    EXPECT_EQ(st->accepted, a.accepted);
    EXPECT_EQ(st->check_successes_after, a.check_successes_after);
    EXPECT_EQ(st->belief_successes_after, a.belief_successes_after);
    EXPECT_EQ(st->duration_after_s, a.duration_after_s);
  }
  for (const std::vector<Control>* kept : {&by_losses, &by_losses_two}) {
    ASSERT_EQ(kept->size(), by_index.size());
    for (std::size_t i = 0; i < kept->size(); ++i) {
      EXPECT_EQ((*kept)[i].q_target_rad, by_index[i].q_target_rad);
      EXPECT_EQ((*kept)[i].duration_s, by_index[i].duration_s);
    }
  }
  const std::int64_t all = static_cast<std::int64_t>(a.checks + 1) * (belief.size() + checks.size());
  EXPECT_LT(a.particle_executions, all) << "a failing candidate stops at the batch that sinks it";
  EXPECT_LT(b.particle_executions, a.particle_executions) << "the particles that sank candidates go first";
}

// The shortening guard replays the searched and the shortened plan on the same held-out draws: a
// "shortened" plan that stops short of the hole is undone (the searched plan restored), an unchanged
// one stands (a tie keeps the shortened plan), and the counts are those of one-by-one executions.
TEST_F(RobustnessTest, TheShorteningGuardUndoesAShortenedPlanThatFailsMore) {
  const PlannedTrajectory t = PlanTrajectory(scenario_, Request(Method::kEst, 1, 11, 3000), 0);
  ASSERT_EQ(t.result.status, PlannerStatus::kExactSolution);
  PlanRequest req = ResolveRequest(scenario_, Request(Method::kBest, 3, 11, 1));
  const std::vector<ModelParams> set = GuardSet(scenario_, req, 0, 10);
  ASSERT_EQ(set.size(), 10u);
  int searched = 0;
  for (const ModelParams& p : set) searched += Execute(t.result.reference, p) == Failure::kNone;
  ASSERT_GT(searched, 0) << "the nominal plan inserts some of the offsets";

  // Only the first move of the plan: it never reaches the hole.
  std::vector<Control> controls(t.result.controls.begin(), t.result.controls.begin() + 1);
  Reference reference = ControlsReference(scenario_, controls);
  // The pass's record: its last candidate held 5 of 7 check particles, the searched plan 3.
  ShortenRecord record;
  record.check_trials = 7;
  record.check_successes_before = 3;
  record.check_successes_after = 5;
  const ShortenGuard undone =
      GuardShortening(scenario_, t.result.controls, t.result.reference, &controls, &reference, set, 2, &record);
  EXPECT_EQ(record.guard.reverted, undone.reverted);
  EXPECT_EQ(record.guard.shortened_successes, undone.shortened_successes);
  EXPECT_EQ(record.check_successes_after, 3) << "an undone pass records the restored plan's check successes";
  EXPECT_EQ(undone.trials, 10);
  EXPECT_EQ(undone.searched_successes, searched);
  EXPECT_EQ(undone.shortened_successes, 0);
  EXPECT_TRUE(undone.reverted);
  ASSERT_EQ(controls.size(), t.result.controls.size()) << "the searched plan is back";
  for (std::size_t i = 0; i < controls.size(); ++i) EXPECT_EQ(controls[i].q_target_rad, t.result.controls[i].q_target_rad);
  EXPECT_EQ(reference.points.size(), t.result.reference.points.size());

  // The searched plan against itself: a tie, which keeps the "shortened" plan.
  record.check_successes_after = 5;
  const ShortenGuard tie =
      GuardShortening(scenario_, t.result.controls, t.result.reference, &controls, &reference, set, 1, &record);
  EXPECT_EQ(tie.searched_successes, searched);
  EXPECT_EQ(tie.shortened_successes, searched);
  EXPECT_FALSE(tie.reverted);
  EXPECT_FALSE(record.guard.reverted);
  EXPECT_EQ(record.check_successes_after, 5) << "a pass that stands keeps its own count";

  // The set: draws of the method's belief distribution on a stream of its own, the same every
  // time; EST's is empty (its one nominal particle is the belief the pass keeps in the goal).
  const std::vector<ModelParams> again = GuardSet(scenario_, req, 0, 10);
  for (std::size_t i = 0; i < set.size(); ++i) EXPECT_EQ(again[i].offset_x_m, set[i].offset_x_m);
  const CounterRng shr(11, ShortenStream(0));
  EXPECT_NE(PlanningParams(scenario_, Uncertainty::kGraspOffset, *req.validation_scale, shr, 0).offset_x_m,
            set[0].offset_x_m);
  for (const ModelParams& p : set) EXPECT_EQ(p.friction, scenario_.config().friction.nominal) << "B-EST: offsets only";
  EXPECT_NE(GuardSet(scenario_, req, 1, 10)[0].offset_x_m, set[0].offset_x_m) << "each trajectory its own";
  req.method = Method::kEst;
  EXPECT_TRUE(GuardSet(scenario_, req, 0, 10).empty());
}

}  // namespace
}  // namespace rcap
