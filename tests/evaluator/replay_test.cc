// The evaluator: draw streams, classification, replay fidelity, thread independence.
#include "evaluator/replay.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "planner/est/assembly.h"
#include "planner/sim/mujoco_handle.h"
#include "planner/sim/nominal_insertion.h"
#include "tests/support/peg_fixture.h"

namespace rcap {
namespace {

class ReplayTest : public testing::MujocoTest {
 protected:
  // Open loop (peg.ini holds by default): the hand replays below simulate the plan to its end;
  // goal-held execution has its own test.
  Scenario scenario_ = LoadScenario("peg", Execution::kOpenLoop);
};

TEST_F(ReplayTest, DrawsAreStableConstants) {
  // Regression constants: the evaluation's worlds must never change silently (they are shared by
  // every stored outcome file). Computed once with Random123 Philox4x64-10.
  const VarySpec all = ParseVary("all", scenario_);
  const ModelParams d0 = DrawEvaluationParams(scenario_, all, 1, 0);
  const ModelParams d7 = DrawEvaluationParams(scenario_, all, 1, 7);
  const ModelParams s2 = DrawEvaluationParams(scenario_, all, 2, 0);
  EXPECT_DOUBLE_EQ(d0.offset_x_m, -0.00060614375514078255);
  EXPECT_DOUBLE_EQ(d0.offset_y_m, -0.00051677269768722199);
  EXPECT_DOUBLE_EQ(d0.friction, 0.1060664193667039);
  EXPECT_DOUBLE_EQ(d7.friction, 0.61511289311777551);
  EXPECT_DOUBLE_EQ(s2.friction, 0.34271602538511931);
}

TEST_F(ReplayTest, DrawsAreLogUniformAndOnlyVariedParametersMove) {
  const ScenarioConfig& c = scenario_.config();
  const VarySpec friction = ParseVary("friction", scenario_), none = ParseVary("none", scenario_);
  const int n = 40000;
  std::vector<double> log_mu(n);
  for (int d = 0; d < n; ++d) {
    const ModelParams p = DrawEvaluationParams(scenario_, friction, 5, d);
    log_mu[d] = std::log2(p.friction / c.friction.nominal);
    EXPECT_GE(p.offset_x_m, c.grasp_offset.x_min_m);
    EXPECT_LE(p.offset_y_m, c.grasp_offset.y_max_m);
    if (d < 100) {
      const ModelParams q = DrawEvaluationParams(scenario_, none, 5, d);
      EXPECT_EQ(q.friction, c.friction.nominal);
      EXPECT_EQ(q.offset_x_m, p.offset_x_m) << "the offset stream is the same whatever varies";
    }
  }
  std::sort(log_mu.begin(), log_mu.end());
  // log2(mu / nominal) is uniform on [-3, 3] (1/8 ... 8 x nominal).
  EXPECT_GE(log_mu.front(), -3.0);
  EXPECT_LE(log_mu.back(), 3.0);
  for (double p : {0.05, 0.25, 0.5, 0.75, 0.95}) {
    EXPECT_NEAR(log_mu[static_cast<int>(p * n)], -3 + 6 * p, 0.05) << "quantile " << p;
  }
  EXPECT_THROW(ParseVary("stiffness", scenario_), std::invalid_argument);  // PEG is rigid
  EXPECT_THROW(ParseVary("frction", scenario_), std::invalid_argument);
  EXPECT_EQ(ParseVary("all", scenario_).Name(), "friction");  // rigid: all = friction
}

// The evaluator's verdict is rcap::Assess: instability, torque, penetration, contact force, then
// not inserted (the planner's isValid order, planner/sim/assess.h).
TEST_F(ReplayTest, ClassificationPrecedence) {
  PropagationResult r;
  r.goal_distance_m = 0.0;
  EXPECT_EQ(Classify(scenario_, r).failure, Failure::kNone);
  EXPECT_TRUE(Classify(scenario_, r).success);
  r.goal_distance_m = 0.002;  // d* is strict
  EXPECT_EQ(Classify(scenario_, r).failure, Failure::kNotInserted);
  r.peak_contact_force_N = 1e4;
  EXPECT_EQ(Classify(scenario_, r).failure, Failure::kContactForce);
  r.max_penetration_m = 0.01;
  EXPECT_EQ(Classify(scenario_, r).failure, Failure::kPenetration);
  r.peak_torque_ratio = 1.5;
  EXPECT_EQ(Classify(scenario_, r).failure, Failure::kTorqueLimit);
  r.instability = kBadAcceleration;
  EXPECT_EQ(Classify(scenario_, r).failure, Failure::kInstability);
  EXPECT_FALSE(Classify(scenario_, r).success);
}

StoredPlan PlanMbest(const Scenario& s) {
  PlanRequest req;
  req.method = Method::kMbest;
  req.particles = 3;
  req.seed = 8;
  req.time_budget_s = 0;
  req.max_iterations = 2500;
  req.scale = DrawScale::kLogUniform;
  req.design = Design::kRandom;
  req.validation_particles = 0;  // the search alone: its own particles' outcomes are what is replayed
  req.estimate_particles = 0;
  req.shorten_checks = 0;
  const PlannedTrajectory t = PlanTrajectory(s, req, 0);
  EXPECT_EQ(t.result.status, PlannerStatus::kExactSolution);
  return ToStoredPlan(t);
}

TEST_F(ReplayTest, ReplayReproducesThePlannersOwnOutcomes) {
  const StoredPlan plan = PlanMbest(scenario_);
  ParticleSimulator sim(scenario_);
  const Reference executed = ExecutedReference(plan, 0.0);  // no extra settle: the planner's view
  ASSERT_EQ(plan.final_goal_distance_m.size(), plan.particles.size());
  for (size_t i = 0; i < plan.particles.size(); ++i) {
    const PropagationResult r = sim.Simulate(Particle{InitialState(scenario_), plan.particles[i]}, executed);
    EXPECT_EQ(std::memcmp(&r.goal_distance_m, &plan.final_goal_distance_m[i], sizeof(double)), 0) << "particle " << i;
    EXPECT_TRUE(Classify(scenario_, r).success) << "particle " << i;
  }
  // The settle hold extends the reference at the plan's last setpoint.
  const Reference settled = ExecutedReference(plan, 0.5);
  EXPECT_EQ(settled.points.size(), plan.reference.points.size() + 100);
  EXPECT_EQ(settled.points.back().q, plan.reference.points.back().q);
}

// One execution by hand, without the evaluator: a fresh model with the row's parameters applied,
// the shared initial state, the plan's reference followed by `hold_steps` copies of its last setpoint
// (at rest), and the impedance loop stepped directly. What the outcome row records is measured here.
struct HandReplay {
  double goal_distance_m = NAN, peak_torque_ratio = 0, max_penetration_m = 0, peak_contact_force_N = 0;
  double first_goal_time_s = NAN;
  std::int64_t steps = 0;
  bool stable = true;
};

HandReplay ReplayByHand(const Scenario& s, const StoredPlan& plan, const ModelParams& params, int hold_steps) {
  UniqueMjModel model = CopyModel(s.model());
  s.ApplyParams(params, model.get());
  const mjModel& m = *model;
  UniqueMjData data = MakeData(m);
  mjData* d = data.get();
  ImpedanceState ctrl;
  InitialState(s).Restore(m, d, &ctrl);
  std::vector<ReferencePoint> points = plan.reference.points;
  ReferencePoint rest;
  rest.q = points.back().q;  // qd = qdd = 0: the hold
  points.insert(points.end(), hold_steps, rest);
  const double threshold = s.config().goal.threshold_m;
  HandReplay h;
  for (const ReferencePoint& point : points) {
    const double t = d->time;
    mj_step1(&m, d);
    h.peak_torque_ratio = std::max(h.peak_torque_ratio, s.controller().Apply(m, d, point, &ctrl));
    mj_step2(&m, d);
    ++h.steps;
    for (int i = 0; i < d->ncon; ++i) {
      if (d->contact[i].efc_address < 0) continue;
      h.max_penetration_m = std::max(h.max_penetration_m, -d->contact[i].dist);
      mjtNum f[6];
      mj_contactForce(&m, d, i, f);
      h.peak_contact_force_N = std::max(h.peak_contact_force_N, f[0]);
    }
    if (std::isnan(h.first_goal_time_s) && s.GoalDistance(*d) < threshold) h.first_goal_time_s = t;
    for (int w = 0; w < mjNWARNING; ++w) h.stable = h.stable && d->warning[w].number == 0;
    if (!h.stable) return h;
  }
  mj_kinematics(&m, d);
  h.goal_distance_m = s.GoalDistance(*d);
  if (std::isnan(h.first_goal_time_s) && h.goal_distance_m < threshold) h.first_goal_time_s = d->time;
  return h;
}

// Whether a hand replay gives exactly the row's measurements.
bool SameAsRow(const HandReplay& h, const ExecutionOutcome& o) {
  return h.steps == o.steps && h.goal_distance_m == o.goal_distance_m && h.peak_torque_ratio == o.peak_torque_ratio &&
         h.max_penetration_m == o.max_penetration_m && h.peak_contact_force_N == o.peak_contact_force_N;
}

// The evaluator's rows equal executions simulated by hand from the row's own parameters with the
// settle hold: a recorder that simulated nominal parameters, or dropped the hold, fails here (the
// negative controls below show that both would change the rows).
TEST_F(ReplayTest, RecordedExecutionsEqualADirectSimulation) {
  const StoredPlan plan = PlanMbest(scenario_);
  EvaluationConfig config;
  config.executions_per_plan = 6;
  config.seed = 11;
  config.settle_time_s = 0.5;
  config.vary = ParseVary("friction", scenario_);
  const std::vector<ExecutionOutcome> rows = Evaluator(scenario_, {plan}, config, 2).Run(0, 6);
  const int hold_steps = 100;  // 0.5 s at 5 ms
  const ValidityConfig& v = scenario_.config().validity;
  int differs_nominal = 0, differs_unheld = 0, successes = 0;
  for (const ExecutionOutcome& o : rows) {
    const ModelParams drawn = DrawEvaluationParams(scenario_, config.vary, config.seed, o.draw);
    EXPECT_EQ(o.params.friction, drawn.friction) << o.draw;
    EXPECT_EQ(o.params.offset_x_m, drawn.offset_x_m) << o.draw;
    EXPECT_EQ(o.params.offset_y_m, drawn.offset_y_m) << o.draw;
    const HandReplay h = ReplayByHand(scenario_, plan, o.params, hold_steps);
    ASSERT_TRUE(h.stable) << o.draw;
    EXPECT_EQ(o.steps, h.steps) << o.draw;
    EXPECT_EQ(o.steps, static_cast<std::int64_t>(plan.reference.points.size()) + hold_steps);
    EXPECT_EQ(o.goal_distance_m, h.goal_distance_m) << o.draw;
    EXPECT_EQ(o.peak_torque_ratio, h.peak_torque_ratio) << o.draw;
    EXPECT_EQ(o.max_penetration_m, h.max_penetration_m) << o.draw;
    EXPECT_EQ(o.peak_contact_force_N, h.peak_contact_force_N) << o.draw;
    if (std::isnan(h.first_goal_time_s)) {
      EXPECT_TRUE(std::isnan(o.first_goal_time_s)) << o.draw;
    } else {
      EXPECT_EQ(o.first_goal_time_s, h.first_goal_time_s) << o.draw;
    }
    const bool ok = h.peak_torque_ratio <= v.torque_ratio_max && h.max_penetration_m <= v.penetration_max_m &&
                    h.peak_contact_force_N <= v.contact_force_max_N &&
                    h.goal_distance_m < scenario_.config().goal.threshold_m;
    EXPECT_EQ(o.success, ok) << o.draw;
    EXPECT_EQ(o.failure == Failure::kNone, ok) << o.draw;
    successes += ok;
    ModelParams nominal = o.params;
    nominal.friction = scenario_.config().friction.nominal;
    differs_nominal += !SameAsRow(ReplayByHand(scenario_, plan, nominal, hold_steps), o);
    differs_unheld += !SameAsRow(ReplayByHand(scenario_, plan, o.params, 0), o);
  }
  EXPECT_EQ(differs_nominal, 6) << "the friction draws must matter for this check to mean anything";
  EXPECT_EQ(differs_unheld, 6) << "the settle hold must matter for this check to mean anything";
  EXPECT_GT(successes, 0);
}

// Goal-held execution in the evaluator: a plan that inserts and then backs out fails every open-loop
// execution that inserted, and succeeds under goal.hold for the same draws. Grasp offsets within
// +-0.2 mm, so that the hand-written insertion inserts.
TEST_F(ReplayTest, GoalHeldExecutionKeepsWhatThePlanInserted) {
  ScenarioConfig c = scenario_.config();
  c.grasp_offset.x_min_m = c.grasp_offset.y_min_m = -0.0002;
  c.grasp_offset.x_max_m = c.grasp_offset.y_max_m = 0.0002;
  const Scenario open_loop(c);
  c.goal.hold = true;
  const Scenario held(c);
  const double dt = scenario_.config().timestep_s;
  StoredPlan plan;
  plan.status = PlannerStatus::kExactSolution;
  plan.reference = MakeNominalInsertion(scenario_, 0.02);
  plan.reference.Append(MakeSegment(plan.reference.points.back().q, scenario_.config().initial_q_rad, 2.0,
                                    scenario_.config().joint_limits, dt));
  EvaluationConfig config;
  config.executions_per_plan = 8;
  config.seed = 3;
  config.vary = ParseVary("none", scenario_);  // nominal friction; the offsets vary
  const std::vector<ExecutionOutcome> open = Evaluator(open_loop, {plan}, config, 2).Run(0, 8);
  const std::vector<ExecutionOutcome> hold = Evaluator(held, {plan}, config, 2).Run(0, 8);
  int inserted = 0;
  for (std::size_t e = 0; e < open.size(); ++e) {
    SCOPED_TRACE("draw " + std::to_string(e));
    EXPECT_EQ(open[e].params.offset_x_m, hold[e].params.offset_x_m);
    EXPECT_FALSE(open[e].success) << "the retreat pulls every part out open loop";
    if (std::isnan(open[e].first_goal_time_s)) continue;
    ++inserted;
    EXPECT_EQ(open[e].failure, Failure::kNotInserted);
    EXPECT_TRUE(hold[e].success) << "held at the goal, the part stays in";
    EXPECT_EQ(hold[e].first_goal_time_s, open[e].first_goal_time_s);
  }
  EXPECT_EQ(inserted, 8) << "the check needs executions that inserted";
}

TEST_F(ReplayTest, OutcomesDoNotDependOnThreadsOrBlocks) {
  const StoredPlan plan = PlanMbest(scenario_);
  EvaluationConfig config;
  config.executions_per_plan = 12;
  config.seed = 4;
  config.vary = ParseVary("friction", scenario_);
  Evaluator one(scenario_, {plan, plan}, config, 1), two(scenario_, {plan, plan}, config, 2);
  const std::vector<ExecutionOutcome> a = one.Run(0, 24);
  std::vector<ExecutionOutcome> b = two.Run(0, 7);
  const std::vector<ExecutionOutcome> rest = two.Run(7, 24);
  b.insert(b.end(), rest.begin(), rest.end());
  ASSERT_EQ(a.size(), 24u);
  for (size_t e = 0; e < a.size(); ++e) {
    EXPECT_EQ(a[e].draw, static_cast<std::int64_t>(e % 12));
    EXPECT_EQ(std::memcmp(&a[e].goal_distance_m, &b[e].goal_distance_m, sizeof(double)), 0) << e;
    EXPECT_EQ(a[e].failure, b[e].failure);
    EXPECT_EQ(a[e].params.friction, b[e].params.friction);
  }
  // Common random numbers: the same draw is the same world for both copies of the plan.
  for (size_t e = 0; e < 12; ++e) EXPECT_EQ(a[e].goal_distance_m, a[e + 12].goal_distance_m);
}

TEST_F(ReplayTest, NamedConditionsFixTheFrictionBlockByBlock) {
  const std::vector<Condition> conditions = ParseConditions(
      "# materials\ncondition,friction,note\nslippery, 0.1 ,oil\nrough,2.0,\n", "mem.csv", scenario_);
  ASSERT_EQ(conditions.size(), 2u);
  EXPECT_EQ(conditions[0].name, "slippery");
  EXPECT_EQ(conditions[0].note, "oil");
  EXPECT_EQ(conditions[1].friction, 2.0);
  // The stored text parses back to the same conditions.
  const std::vector<Condition> again = ParseConditions(FormatConditions(conditions), "attr", scenario_);
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(again[1].name, "rough");
  EXPECT_EQ(again[0].friction, 0.1);

  const StoredPlan plan = PlanMbest(scenario_);
  EvaluationConfig config;
  config.executions_per_plan = 3;  // per plan and condition
  config.seed = 4;
  config.vary = ParseVary("none", scenario_);
  config.conditions = conditions;
  Evaluator evaluator(scenario_, {plan}, config, 2);
  EXPECT_EQ(evaluator.draws_per_plan(), 6);
  const std::vector<ExecutionOutcome> out = evaluator.Run(0, evaluator.total());
  ASSERT_EQ(out.size(), 6u);
  for (std::int64_t d = 0; d < 6; ++d) {
    EXPECT_EQ(out[d].condition, d / 3);
    EXPECT_EQ(out[d].params.friction, conditions[d / 3].friction);
    // The offset is the draw's, as without conditions.
    EXPECT_EQ(out[d].params.offset_x_m, DrawEvaluationParams(scenario_, config.vary, 4, d).offset_x_m);
  }
  config.vary = ParseVary("friction", scenario_);
  EXPECT_THROW(Evaluator(scenario_, {plan}, config, 1), std::invalid_argument);
}

TEST_F(ReplayTest, BadConditionFilesNameFileLineAndColumn) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"condition,friction\na,0.5\na,0.6\n", "c.csv:3: column 'condition': duplicate condition 'a'"},
      {"condition,friction\na,9\n", "c.csv:2: column 'friction': 9.000000 is outside scenario 'peg''s friction"},
      {"condition,friction\na,abc\n", "c.csv:2: column 'friction': 'abc' is not a finite number"},
      {"condition,friction\na,0.5,extra\n", "c.csv:2: 3 fields, the header has 2"},
      {"name,friction\na,0.5\n", "c.csv: missing column 'condition'"},
      {"condition,friction\n", "c.csv: no conditions"},
      {"", "c.csv: empty CSV file"},
      {"condition,friction\n\"a\",0.5\n", "c.csv:2: quoted fields are not supported"},
  };
  for (const Case& c : cases) {
    try {
      ParseConditions(c.text, "c.csv", scenario_);
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ReadConditionsFile("/nonexistent/c.csv", scenario_), std::runtime_error);
  // The shipped materials file is valid for PEG.
  EXPECT_EQ(ReadConditionsFile(std::string(RCAP_TEST_DATA_DIR) + "/conditions/peg_materials.csv", scenario_).size(), 4u);
}

}  // namespace
}  // namespace rcap
