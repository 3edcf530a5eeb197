#include "evaluator/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <omp.h>

#include "planner/sim/parallel.h"
#include "planner/base/random.h"

namespace rcap {

ModelParams DrawEvaluationParams(const Scenario& s, const VarySpec& vary, std::uint64_t seed, std::uint64_t draw) {
  return EvaluationParams(s, vary, CounterRng(seed, kEvaluationStream), draw);
}

std::vector<Condition> ParseConditions(const std::string& text, const std::string& path, const Scenario& s) {
  const ParameterRange& r = s.config().friction;
  return ParseConditions(text, path, FrictionBounds{r.eval_min, r.eval_max, "scenario '" + s.name() + "''s friction evaluation interval"});
}

std::vector<Condition> ReadConditionsFile(const std::string& path, const Scenario& s) {
  const ParameterRange& r = s.config().friction;
  return ReadConditionsFile(path, FrictionBounds{r.eval_min, r.eval_max, "scenario '" + s.name() + "''s friction evaluation interval"});
}

ExecutionOutcome Classify(const Scenario& s, const PropagationResult& r) {
  ExecutionOutcome o;
  o.goal_distance_m = r.goal_distance_m;
  o.peak_torque_ratio = r.peak_torque_ratio;
  o.max_penetration_m = r.max_penetration_m;
  o.first_goal_time_s = r.first_goal_time_s;
  o.peak_contact_force_N = r.peak_contact_force_N;
  o.steps = r.steps;
  o.failure = Assess(r, s.config().validity, s.config().goal);
  o.success = o.failure == Failure::kNone;
  return o;
}

std::vector<EvalInterval> EvaluationIntervals(const Scenario& s) {
  const ScenarioConfig& c = s.config();
  std::vector<EvalInterval> out{{"friction", c.friction.nominal, c.friction.eval_min, c.friction.eval_max}};
  if (c.stiffness_Nm_per_rad) {
    const ParameterRange& k = *c.stiffness_Nm_per_rad;
    out.push_back({"stiffness", k.nominal, k.eval_min, k.eval_max});
  }
  if (c.damping_Nms_per_rad) {
    const ParameterRange& d = *c.damping_Nms_per_rad;
    out.push_back({"damping", d.nominal, d.eval_min, d.eval_max});
  }
  return out;
}

Reference ExecutedReference(const StoredPlan& plan, double settle_time_s) {
  return WithHold(plan.reference, settle_time_s);
}

Evaluator::Evaluator(const Scenario& s, std::vector<StoredPlan> plans, const EvaluationConfig& config, int threads)
    : scenario_(s), plans_(std::move(plans)), config_(config) {
  if (config.executions_per_plan < 1) throw std::invalid_argument("executions per plan must be >= 1");
  if (!config.conditions.empty() && config.vary.friction) {
    throw std::invalid_argument("named conditions fix the friction: --vary must not include friction");
  }
  for (const StoredPlan& p : plans_) references_.push_back(ExecutedReference(p, config.settle_time_s));
  const int n = threads > 0 ? threads : omp_get_max_threads();
  for (int i = 0; i < n; ++i) workers_.push_back(std::make_unique<ParticleSimulator>(s));
}

std::vector<ExecutionOutcome> Evaluator::Run(std::int64_t begin, std::int64_t end) {
  if (begin < 0 || end > total() || begin > end) throw std::invalid_argument("Evaluator::Run: bad range");
  std::vector<ExecutionOutcome> out(end - begin);
  const SimState b0 = InitialState(scenario_);
  const std::int64_t m = draws_per_plan();
  ParallelFor(begin, end, static_cast<int>(workers_.size()), [&](std::int64_t e, int thread) {
    const std::int64_t plan = e / m, draw = e % m;
    ModelParams params = DrawEvaluationParams(scenario_, config_.vary, config_.seed, draw);
    const std::int64_t condition = config_.conditions.empty() ? -1 : draw / config_.executions_per_plan;
    if (condition >= 0) params.friction = config_.conditions[condition].friction;
    const PropagationResult r = workers_[thread]->Simulate(Particle{b0, params}, references_[plan]);
    ExecutionOutcome& o = out[e - begin];
    o = Classify(scenario_, r);
    o.plan = static_cast<std::int64_t>(plans_[plan].index);
    o.draw = draw;
    o.params = params;
    o.condition = condition;
  });
  return out;
}

std::int64_t Evaluator::draws_per_plan() const {
  return config_.executions_per_plan * std::max<std::int64_t>(1, static_cast<std::int64_t>(config_.conditions.size()));
}

}  // namespace rcap
