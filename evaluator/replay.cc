#include "evaluator/replay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <omp.h>

#include "planner/io/csv.h"
#include "planner/sim/parallel.h"
#include "planner/sim/random.h"

namespace rcap {

std::string VarySpec::Name() const {
  if (friction && stiffness && damping) return "all";
  std::string s;
  for (auto [on, name] : {std::pair{friction, "friction"}, {stiffness, "stiffness"}, {damping, "damping"}}) {
    if (on) s += (s.empty() ? "" : ",") + std::string(name);
  }
  return s.empty() ? "none" : s;
}

VarySpec ParseVary(const std::string& text, const Scenario& scenario) {
  VarySpec v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item == "all") {
      v.friction = true;
      v.stiffness = v.damping = scenario.elastic();
    } else if (item == "friction") {
      v.friction = true;
    } else if (item == "stiffness" || item == "damping") {
      if (!scenario.elastic()) {
        throw std::invalid_argument("--vary " + item + ": scenario '" + scenario.name() + "' has a rigid part");
      }
      (item == "stiffness" ? v.stiffness : v.damping) = true;
    } else if (item != "none") {
      throw std::invalid_argument("--vary: unknown parameter '" + item + "' (friction, stiffness, damping, all, none)");
    }
  }
  return v;
}

ModelParams DrawEvaluationParams(const Scenario& s, const VarySpec& vary, std::uint64_t seed, std::uint64_t draw) {
  const ScenarioConfig& c = s.config();
  const CounterRng rng(seed, kEvaluationStream);
  ModelParams p = s.NominalParams();
  p.offset_x_m = rng.Uniform(draw, kSlotOffsetX, c.grasp_offset.x_min_m, c.grasp_offset.x_max_m);
  p.offset_y_m = rng.Uniform(draw, kSlotOffsetY, c.grasp_offset.y_min_m, c.grasp_offset.y_max_m);
  if (vary.friction) p.friction = rng.LogUniform(draw, kSlotFriction, c.friction.eval_min, c.friction.eval_max);
  if (vary.stiffness) {
    p.stiffness_Nm_per_rad =
        rng.LogUniform(draw, kSlotStiffness, c.stiffness_Nm_per_rad->eval_min, c.stiffness_Nm_per_rad->eval_max);
  }
  if (vary.damping) {
    p.damping_Nms_per_rad =
        rng.LogUniform(draw, kSlotDamping, c.damping_Nms_per_rad->eval_min, c.damping_Nms_per_rad->eval_max);
  }
  return p;
}

std::vector<Condition> ParseConditions(const std::string& text, const std::string& path, const Scenario& s) {
  const CsvTable t = ParseCsv(text, path);
  const int name = t.Column("condition"), friction = t.Column("friction");
  const int note = t.HasColumn("note") ? t.Column("note") : -1;
  const ParameterRange& range = s.config().friction;
  std::vector<Condition> out;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    Condition c;
    c.name = t.rows[i][name];
    if (c.name.empty()) throw std::runtime_error(t.Where(i, name) + "empty condition name");
    for (const Condition& other : out) {
      if (other.name == c.name) throw std::runtime_error(t.Where(i, name) + "duplicate condition '" + c.name + "'");
    }
    c.friction = t.Number(i, friction);
    if (!(c.friction >= range.eval_min && c.friction <= range.eval_max)) {
      throw std::runtime_error(t.Where(i, friction) + std::to_string(c.friction) + " is outside scenario '" + s.name() +
                               "''s friction evaluation interval [" + std::to_string(range.eval_min) + ", " +
                               std::to_string(range.eval_max) + "]");
    }
    if (note >= 0) c.note = t.rows[i][note];
    out.push_back(c);
  }
  if (out.empty()) throw std::runtime_error(path + ": no conditions (expected rows of condition,friction)");
  return out;
}

std::vector<Condition> ReadConditionsFile(const std::string& path, const Scenario& s) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseConditions(text.str(), path, s);
}

std::string FormatConditions(const std::vector<Condition>& conditions) {
  std::string out = "condition,friction,note\n";
  for (const Condition& c : conditions) {
    char v[64];
    std::snprintf(v, sizeof(v), "%.17g", c.friction);
    out += c.name + "," + v + "," + c.note + "\n";
  }
  return out;
}

const char* FailureName(Failure f) {
  switch (f) {
    case Failure::kNone: return "none";
    case Failure::kNotInserted: return "not_inserted";
    case Failure::kTorqueLimit: return "torque_limit";
    case Failure::kInstability: return "instability";
    case Failure::kPenetration: return "penetration";
  }
  return "?";
}

ExecutionOutcome Classify(const Scenario& s, const PropagationResult& r) {
  const ScenarioConfig& c = s.config();
  ExecutionOutcome o;
  o.goal_distance_m = r.goal_distance_m;
  o.peak_torque_ratio = r.peak_torque_ratio;
  o.max_penetration_m = r.max_penetration_m;
  o.first_goal_time_s = r.first_goal_time_s;
  o.steps = r.steps;
  if (!r.stable()) o.failure = Failure::kInstability;
  else if (r.max_penetration_m > c.validity.penetration_max_m) o.failure = Failure::kPenetration;
  else if (r.peak_torque_ratio > c.validity.torque_ratio_max) o.failure = Failure::kTorqueLimit;
  else if (!(r.goal_distance_m < c.goal.threshold_m)) o.failure = Failure::kNotInserted;
  else o.failure = Failure::kNone;
  o.success = o.failure == Failure::kNone;
  return o;
}

Reference ExecutedReference(const StoredPlan& plan, double settle_time_s) {
  Reference ref = plan.reference;
  if (settle_time_s > 0.0) {
    if (ref.points.empty()) throw std::invalid_argument("a plan with an empty reference cannot be executed");
    ref.Append(MakeHold(ref.points.back().q, settle_time_s, ref.dt_s));
  }
  return ref;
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

std::string FileHash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  std::uint64_t h = 0xcbf29ce484222325ULL;
  char buf[1 << 16];
  while (in.read(buf, sizeof(buf)) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buf[i]);
      h *= 0x100000001b3ULL;
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace rcap
