#pragma once
// Replaying plans open loop under drawn model parameters (the paper's Section VI evaluation).

#include <cstdint>
#include <string>
#include <vector>

#include "planner/io/conditions.h"
#include "planner/io/outcome_file.h"
#include "planner/io/plan_file.h"
#include "planner/sim/assess.h"
#include "planner/sim/belief.h"
#include "planner/sim/particles.h"
#include "planner/sim/scenario.h"

namespace rcap {

/// Parses a conditions CSV (planner/io/conditions.h) and checks every friction against the scenario's
/// evaluation interval. Throws std::runtime_error naming the file, line and column.
std::vector<Condition> ParseConditions(const std::string& text, const std::string& path, const Scenario& s);
std::vector<Condition> ReadConditionsFile(const std::string& path, const Scenario& s);

/// The counter stream of evaluation draws: parameter p of draw d is Uniform01(d, p) of the key
/// (seed, kEvaluationStream). The same draw index gives the same world to every plan and method.
inline constexpr std::uint64_t kEvaluationStream = 0x65766131;  // "eva1"

/// Draw d of rcap-evaluate's stream: EvaluationParams (planner/sim/belief.h) keyed (seed, kEvaluationStream).
ModelParams DrawEvaluationParams(const Scenario& s, const VarySpec& vary, std::uint64_t seed, std::uint64_t draw);

/// Success and failure reason of one simulated execution: rcap::Assess, the planner's verdict
/// (instability, torque, penetration, contact force, then not inserted: dist >= d* at the end).
ExecutionOutcome Classify(const Scenario& s, const PropagationResult& r);

/// The evaluation interval of every uncertain model parameter of the scenario (stored in outcomes
/// files, so statistics bin over the study's intervals, not today's scenario file).
std::vector<EvalInterval> EvaluationIntervals(const Scenario& s);

/// The executed reference of a plan: its reference followed by a hold of `settle_time_s`.
Reference ExecutedReference(const StoredPlan& plan, double settle_time_s);

struct EvaluationConfig {
  /// Executions per plan; with conditions, per plan and condition.
  std::int64_t executions_per_plan = 4000;
  std::uint64_t seed = 1;
  VarySpec vary;
  double settle_time_s = 0.5;
  /// Named conditions (empty: none). Each fixes the friction of executions_per_plan executions of
  /// every plan; `vary` must then not include friction.
  std::vector<Condition> conditions;
};

/// Executes plans[e / P] under draw e % P for every e in [begin, end), in parallel, where P is
/// draws_per_plan() (M, or M times the number of conditions: draw d runs condition d / M); results
/// in order of e, independent of the thread count.
class Evaluator {
 public:
  Evaluator(const Scenario& s, std::vector<StoredPlan> plans, const EvaluationConfig& config, int threads = 0);
  std::int64_t draws_per_plan() const;
  std::int64_t total() const { return static_cast<std::int64_t>(plans_.size()) * draws_per_plan(); }
  std::vector<ExecutionOutcome> Run(std::int64_t begin, std::int64_t end);
  const std::vector<StoredPlan>& plans() const { return plans_; }
  int threads() const { return static_cast<int>(workers_.size()); }

 private:
  const Scenario& scenario_;
  std::vector<StoredPlan> plans_;
  std::vector<Reference> references_;
  EvaluationConfig config_;
  std::vector<std::unique_ptr<ParticleSimulator>> workers_;
};

}  // namespace rcap
