#include "planner/est/planner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace rcap {

void SummarizeParticles(const std::vector<Eigen::Vector3d>& tips_m, const std::vector<double>& goal_distances_m,
                        BeliefNode* node) {
  if (tips_m.empty() || tips_m.size() != goal_distances_m.size()) {
    throw std::invalid_argument("SummarizeParticles: one tip and one goal distance per particle");
  }
  node->mean_tip_m.setZero();
  for (const Eigen::Vector3d& tip : tips_m) node->mean_tip_m += tip;
  node->mean_tip_m /= static_cast<double>(tips_m.size());
  node->tips_m = tips_m;
  node->goal_distances_m = goal_distances_m;
}

void SetGoalMembership(std::vector<std::uint8_t> in_goal, BeliefNode* node) {
  if (in_goal.empty()) throw std::invalid_argument("SetGoalMembership: a node has at least one particle");
  int in = 0;
  for (std::uint8_t g : in_goal) in += g != 0;
  node->in_goal = std::move(in_goal);
  node->goal_fraction = static_cast<double>(in) / static_cast<double>(node->in_goal.size());
}

GridNodeSelector::GridNodeSelector(double cell_m) : cell_m_(cell_m) {
  if (!(cell_m > 0.0)) throw std::invalid_argument("grid cell size must be positive");
}

void GridNodeSelector::Add(int node, const Eigen::Vector3d& p) {
  // 21 bits per axis, offset so that +-1 km of cells fit: a unique key per cell.
  std::uint64_t key = 0;
  for (int i = 0; i < 3; ++i) {
    const auto c = static_cast<std::int64_t>(std::floor(p[i] / cell_m_)) + (1 << 20);
    key = (key << 21) | (static_cast<std::uint64_t>(c) & 0x1FFFFF);
  }
  auto [it, inserted] = index_.emplace(key, cells_.size());
  if (inserted) cells_.emplace_back();
  cells_[it->second].push_back(node);
}

int GridNodeSelector::Select(RandomStream& rng) const {
  if (cells_.empty()) throw std::logic_error("GridNodeSelector::Select on an empty grid");
  const std::vector<int>& cell = cells_[rng.Index(cells_.size())];
  return cell[rng.Index(cell.size())];
}

Budget::Budget(double wall_time_s, std::int64_t max_iterations)
    : wall_time_s_(wall_time_s), max_iterations_(max_iterations), start_(std::chrono::steady_clock::now()) {
  if (wall_time_s < 0 || max_iterations < 0) throw std::invalid_argument("budgets must be >= 0");
  if (wall_time_s == 0 && max_iterations == 0) {
    throw std::invalid_argument("set a wall-time budget, an iteration budget, or both");
  }
}

double Budget::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

bool Budget::Exhausted(std::int64_t iterations) const {
  if (max_iterations_ > 0 && iterations >= max_iterations_) return true;
  return wall_time_s_ > 0 && elapsed_s() >= wall_time_s_;
}

double Goal::Fraction(const std::vector<PropagationResult>& results) const {
  if (results.empty()) return 0.0;
  int in = 0;
  for (const PropagationResult& r : results) in += Reached(r);
  return static_cast<double>(in) / static_cast<double>(results.size());
}

ExpansiveTreePlanner::ExpansiveTreePlanner(std::unique_ptr<ControlSampler> sampler,
                                           std::unique_ptr<StatePropagator> propagator,
                                           std::unique_ptr<ValidityChecker> validity, std::unique_ptr<Goal> goal,
                                           std::unique_ptr<NodeEvaluator> evaluator, const PlannerConfig& config,
                                           std::unique_ptr<PlanValidator> validator)
    : sampler_(std::move(sampler)),
      propagator_(std::move(propagator)),
      validity_(std::move(validity)),
      goal_(std::move(goal)),
      evaluator_(std::move(evaluator)),
      validator_(std::move(validator)),
      config_(config) {
  if (!sampler_ || !propagator_ || !validity_ || !goal_ || !evaluator_) {
    throw std::invalid_argument("planner component missing");
  }
  const std::vector<ProgressKey>& keys = evaluator_->Keys();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i].name.empty()) throw std::invalid_argument("progress key " + std::to_string(i) + " has no name");
    for (std::size_t j = 0; j < i; ++j) {
      if (keys[j].name == keys[i].name) throw std::invalid_argument("progress key '" + keys[i].name + "' twice");
    }
  }
  if (!(config.settle_time_s >= 0)) throw std::invalid_argument("settle time must be >= 0");
  if (!(config.progress_bias >= 0 && config.progress_bias <= 1)) throw std::invalid_argument("progress bias in [0, 1]");
  if (config.progress_pool < 1) throw std::invalid_argument("progress pool must be >= 1");
  if (!(config.validation_bar >= 0 && config.validation_bar <= 1)) throw std::invalid_argument("validation bar in [0, 1]");
  if (config.validation_rounds < 0) throw std::invalid_argument("validation rounds must be >= 0");
  if (config.validation_add < 1) throw std::invalid_argument("validation must add >= 1 particle per round");
  if (!(config.max_plan_duration_s >= 0)) throw std::invalid_argument("max plan duration must be >= 0");
}

void ExpansiveTreePlanner::Summarize(const std::vector<PropagationResult>& results, BeliefNode* node) const {
  std::vector<Eigen::Vector3d> tips(results.size());
  std::vector<double> distances(results.size());
  std::vector<std::uint8_t> in_goal(results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    tips[i] = results[i].tip_position_m;
    distances[i] = results[i].goal_distance_m;
    in_goal[i] = goal_->Reached(results[i]);
  }
  SummarizeParticles(tips, distances, node);
  SetGoalMembership(std::move(in_goal), node);
  Evaluate(node);
}

void ExpansiveTreePlanner::Evaluate(BeliefNode* node) const {
  node->progress = evaluator_->Evaluate(*node);
  if (node->progress.size() != evaluator_->Keys().size()) {
    throw std::logic_error("NodeEvaluator::Evaluate gave " + std::to_string(node->progress.size()) + " values for " +
                           std::to_string(evaluator_->Keys().size()) + " progress keys");
  }
}

BeliefNode ExpansiveTreePlanner::MakeChild(int parent, const Control& u, Propagation&& p) const {
  const BeliefNode& from = nodes_[parent];
  BeliefNode child;
  child.parent = parent;
  child.control = u;
  child.q_reference_rad = u.q_target_rad;
  child.depth = from.depth + 1;
  child.time_s = from.time_s + p.reference.duration_s();
  Summarize(p.results, &child);
  child.particles.resize(from.particles.size());
  for (size_t i = 0; i < from.particles.size(); ++i) {
    child.particles[i].state = std::move(p.results[i].end_state);
    child.particles[i].params = from.particles[i].params;
  }
  return child;
}

Reference ExpansiveTreePlanner::PlanReference(int node) const {
  std::vector<int> path;
  for (int n = node; n > 0; n = nodes_[n].parent) path.push_back(n);
  Reference reference;
  reference.dt_s = propagator_->control_period_s();
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    reference.Append(propagator_->MakeReference(nodes_[nodes_[*it].parent], nodes_[*it].control));
  }
  return reference;
}

void ExpansiveTreePlanner::ExtractPlan(int node, PlannerResult* result) const {
  std::vector<int> path;
  for (int n = node; n > 0; n = nodes_[n].parent) path.push_back(n);
  result->controls.clear();
  for (auto it = path.rbegin(); it != path.rend(); ++it) result->controls.push_back(nodes_[*it].control);
  result->reference = PlanReference(node);
  result->metrics.goal_fraction = nodes_[node].goal_fraction;
}

// The progress ranking: the evaluator's keys in order, the first that differs decides by its sense
// (a NaN differs from every value, and decides that `a` is not better); ties go to the older node.
bool ExpansiveTreePlanner::Better(int a, int b) const {
  const std::vector<double>& ka = nodes_[a].progress;
  const std::vector<double>& kb = nodes_[b].progress;
  const std::vector<ProgressKey>& keys = evaluator_->Keys();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (ka[i] == kb[i]) continue;
    return keys[i].sense == ProgressKey::Sense::kLargerIsBetter ? ka[i] > kb[i] : ka[i] < kb[i];
  }
  return a < b;
}

void ExpansiveTreePlanner::AddToPool(int node) {
  if (config_.progress_bias <= 0.0) return;
  pool_.insert(std::upper_bound(pool_.begin(), pool_.end(), node, [&](int a, int b) { return Better(a, b); }), node);
  if (static_cast<int>(pool_.size()) > config_.progress_pool) pool_.pop_back();
}

bool ExpansiveTreePlanner::LeftGoal(const std::vector<std::uint8_t>& in_goal_before, std::size_t first,
                                    const std::vector<PropagationResult>& results) const {
  if (!config_.keep_goal) return false;
  for (std::size_t j = 0; j < results.size(); ++j) {
    if (in_goal_before.at(first + j) && !goal_->Reached(results[j])) return true;
  }
  return false;
}

void ExpansiveTreePlanner::RebuildSelection() {
  grid_ = std::make_unique<GridNodeSelector>(config_.grid_cell_m);
  pool_.clear();
  for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
    if (!nodes_[n].alive) continue;
    grid_->Add(n, evaluator_->Projection(nodes_[n]));
    if (config_.progress_bias > 0.0) AddToPool(n);
  }
  if (pool_.empty()) pool_.push_back(0);
}

std::int64_t ExpansiveTreePlanner::AddParticles(const std::vector<ModelParams>& params) {
  if (nodes_.empty()) throw std::logic_error("AddParticles before Solve");
  if (params.empty()) return 0;
  const std::size_t old_n = nodes_[0].particles.size();
  // states[n]: the added particles' states at node n (filled in tree order: parents come first).
  std::vector<std::vector<Particle>> states(nodes_.size());
  for (const ModelParams& p : params) states[0].push_back(Particle{nodes_[0].particles[0].state, p});
  auto extend = [&](BeliefNode& node, const std::vector<Particle>& added, std::vector<PropagationResult> results) {
    std::vector<PropagationResult> all(old_n);
    for (std::size_t i = 0; i < old_n; ++i) {
      all[i].tip_position_m = node.tips_m[i];
      all[i].goal_distance_m = node.goal_distances_m[i];
    }
    std::vector<std::uint8_t> in_goal = node.in_goal;
    for (std::size_t j = 0; j < added.size(); ++j) {
      in_goal.push_back(goal_->Reached(results[j]));
      all.push_back(results[j]);
    }
    std::vector<Eigen::Vector3d> tips;
    std::vector<double> distances;
    for (const PropagationResult& r : all) {
      tips.push_back(r.tip_position_m);
      distances.push_back(r.goal_distance_m);
    }
    SummarizeParticles(tips, distances, &node);
    SetGoalMembership(std::move(in_goal), &node);
    for (std::size_t j = 0; j < added.size(); ++j) node.particles.push_back(Particle{results[j].end_state, added[j].params});
    Evaluate(&node);
  };
  // The root: the added particles where they are (no motion).
  {
    Reference none;
    none.dt_s = propagator_->control_period_s();
    extend(nodes_[0], states[0], propagator_->Simulate(states[0], none));
  }
  std::int64_t pruned = 0;
  for (std::size_t n = 1; n < nodes_.size(); ++n) {
    BeliefNode& node = nodes_[n];
    const BeliefNode& parent = nodes_[node.parent];
    if (!node.alive || !parent.alive) {
      pruned += node.alive;
      node.alive = false;
      continue;
    }
    std::vector<PropagationResult> results =
        propagator_->Simulate(states[node.parent], propagator_->MakeReference(parent, node.control));
    if (validity_->Check(results) != Rejection::kNone || LeftGoal(parent.in_goal, old_n, results)) {
      node.alive = false;
      ++pruned;
      continue;
    }
    for (std::size_t j = 0; j < results.size(); ++j) states[n].push_back(Particle{results[j].end_state, params[j]});
    extend(node, states[n], std::move(results));
  }
  RebuildSelection();
  return pruned;
}

PlannerResult ExpansiveTreePlanner::Solve(const BeliefNode& root, RandomStream rng, const TerminationCondition& ptc,
                                          const ProgressCallback& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  nodes_.clear();
  nodes_.push_back(root);
  nodes_[0].parent = -1;
  nodes_[0].depth = 0;
  nodes_[0].alive = true;
  if (nodes_[0].tips_m.size() != nodes_[0].particles.size() || nodes_[0].in_goal.size() != nodes_[0].particles.size()) {
    // A root without its particles' summary: evaluate them where they are.
    Reference none;
    none.dt_s = propagator_->control_period_s();
    Summarize(propagator_->Simulate(nodes_[0].particles, none), &nodes_[0]);  // evaluates it too
  } else {
    Evaluate(&nodes_[0]);
  }
  RebuildSelection();

  PlannerResult result;
  PlannerMetrics& m = result.metrics;
  m.progress_keys = evaluator_->Keys();
  int best = 0;
  double last_report = 0.0;
  auto count_steps = [&](const std::vector<PropagationResult>& results) {
    for (const PropagationResult& r : results) m.simulated_steps += r.steps;
  };
  int lead = 0;  // the most advanced node so far
  // Restarts (config_.restart_after): nodes of cleared trees, and the iteration of the last failed
  // validation or restart, from which a stall is counted.
  std::int64_t discarded = 0;
  std::int64_t stall_from = 0;
  auto record = [&](int node) {
    const BeliefNode& n = nodes_[node];
    m.progress.push_back(ProgressRecord{m.iterations, elapsed(), node, n.progress});
  };
  record(0);
  // The node's particles as results (end states and goal distances), for the plan's record.
  auto node_results = [&](int node) {
    std::vector<PropagationResult> out(nodes_[node].particles.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
      out[i].end_state = nodes_[node].particles[i].state;
      out[i].goal_distance_m = nodes_[node].goal_distances_m[i];
      out[i].tip_position_m = nodes_[node].tips_m[i];
    }
    return out;
  };
  auto finish = [&](PlannerStatus status, int node) {
    if (status == PlannerStatus::kExactSolution && m.progress.back().node != node) record(node);
    result.status = status;
    result.plan_particles = static_cast<int>(nodes_[0].particles.size());
    ExtractPlan(node, &result);
    m.nodes = discarded + static_cast<std::int64_t>(nodes_.size());
    m.grid_cells = static_cast<std::int64_t>(grid_->cells());
    m.wall_time_s = elapsed();
    return result;
  };
  // The best node (the plan on timeout): the largest goal fraction; with the progress bias on,
  // ties go to the most advanced node.
  auto is_best = [&](int node) {
    const double fc = nodes_[node].goal_fraction, fb = nodes_[best].goal_fraction;
    return fc > fb || (config_.progress_bias > 0.0 && fc == fb && Better(node, best));
  };
  int round = 0;
  // The validated candidate with the best rate so far (the solution if the budget ends first).
  struct Candidate {
    double rate = -1.0;
    std::vector<Control> controls;
    Reference reference;
    std::vector<PropagationResult> final_results;
    double goal_fraction = 0.0;
    int particles = 0;
    int validation = -1;
  } kept;
  // A candidate goal node: confirm it by the settle hold, then validate it. True when it is the
  // solution; otherwise the search goes on (after augmenting the belief when validation failed).
  int pending = -1;
  int solution = -1;
  // After the belief or the tree changed (augmentation, restart): the lead, the best node and any
  // live node that holds the goal, found again.
  auto rank_again = [&] {
    lead = 0;
    best = 0;
    pending = -1;
    for (int n = 1; n < static_cast<int>(nodes_.size()); ++n) {
      if (!nodes_[n].alive) continue;
      if (Better(n, lead)) lead = n;
      if (is_best(n)) best = n;
      if (goal_->Satisfied(nodes_[n].goal_fraction) && !nodes_[n].control.settle && (pending < 0 || Better(n, pending))) {
        pending = n;
      }
    }
  };
  auto try_candidate = [&](int child) {
    int confirmed = child;
    if (config_.settle_time_s > 0.0) {
      Control hold;
      const Control& u = nodes_[child].control;
      hold.target_position_m = u.target_position_m;
      hold.target_rotation_vector = u.target_rotation_vector;
      hold.q_target_rad = u.q_target_rad;
      hold.duration_s = config_.settle_time_s;
      hold.settle = true;
      Propagation settled = propagator_->Propagate(nodes_[child], hold);
      count_steps(settled.results);
      if (validity_->Check(settled.results) != Rejection::kNone) return false;
      nodes_.push_back(MakeChild(child, hold, std::move(settled)));
      confirmed = static_cast<int>(nodes_.size()) - 1;
      if (!goal_->Satisfied(nodes_[confirmed].goal_fraction)) {
        nodes_.pop_back();  // not confirmed: keep growing from the unsettled child
        return false;
      }
    }
    if (validator_) {
      const int size = validator_->size();
      const int needed = static_cast<int>(std::ceil(config_.validation_bar * size - 1e-9));
      std::vector<ModelParams> belief;
      for (const Particle& p : nodes_[0].particles) belief.push_back(p.params);
      const PlanValidator::Result v = validator_->Validate(PlanReference(confirmed), round, belief);
      ValidationRecord rec{m.iterations, round, static_cast<int>(nodes_[0].particles.size()), v.successes, v.trials,
                           v.successes >= needed};
      m.validation.push_back(rec);
      if (!rec.passed && round < config_.validation_rounds && !v.counterexamples.empty()) {
        const double rate = v.trials > 0 ? static_cast<double>(v.successes) / v.trials : 0.0;
        if (rate > kept.rate) {
          PlannerResult plan;
          ExtractPlan(confirmed, &plan);
          kept = Candidate{rate, plan.controls, plan.reference, node_results(confirmed), nodes_[confirmed].goal_fraction,
                           static_cast<int>(nodes_[0].particles.size()), static_cast<int>(m.validation.size()) - 1};
        }
        if (confirmed != child) nodes_.pop_back();
        std::vector<ModelParams> add(v.counterexamples.begin(),
                                     v.counterexamples.begin() +
                                         std::min<std::size_t>(v.counterexamples.size(), config_.validation_add));
        m.particles_added += static_cast<std::int64_t>(add.size());
        m.nodes_pruned += AddParticles(add);
        ++round;
        stall_from = m.iterations;
        rank_again();  // the ranking changed with the new particles
        record(lead);
        return false;
      }
    }
    result.final_results = node_results(confirmed);
    m.solution_validation = static_cast<int>(m.validation.size()) - 1;
    solution = confirmed;
    return true;
  };

  for (;;) {
    if (pending >= 0) {
      const int candidate = pending;
      pending = -1;
      if (try_candidate(candidate)) return finish(PlannerStatus::kExactSolution, solution);
      continue;
    }
    if (ptc(m.iterations)) break;
    if (config_.restart_after > 0 && round > 0 && m.iterations - stall_from >= config_.restart_after) {
      // A stall: no validated candidate for restart_after iterations since the belief last grew.
      // The root keeps every particle; the tree grows anew from it.
      discarded += static_cast<std::int64_t>(nodes_.size()) - 1;
      nodes_.resize(1);
      RebuildSelection();
      rank_again();
      ++m.restarts;
      stall_from = m.iterations;
      record(lead);
    }
    ++m.iterations;
    if (progress && elapsed() - last_report >= 1.0) {
      last_report = elapsed();
      progress(SearchProgress{m.iterations, static_cast<std::int64_t>(nodes_.size()), last_report,
                              static_cast<int>(nodes_[0].particles.size()), round, nodes_[lead].goal_fraction});
    }
    int from = -1;
    if (config_.progress_bias > 0.0 && rng.Uniform01() < config_.progress_bias) {
      from = pool_[rng.Index(pool_.size())];
    } else {
      from = grid_->Select(rng);
    }
    Control u;
    if (!sampler_->Sample(nodes_[from], rng, &u)) {
      ++m.rejected[static_cast<int>(Rejection::kIkFailure)];
      continue;
    }
    if (config_.max_plan_duration_s > 0.0 &&
        nodes_[from].time_s + propagator_->MakeReference(nodes_[from], u).duration_s() + config_.settle_time_s >
            config_.max_plan_duration_s + 1e-9) {
      ++m.rejected[static_cast<int>(Rejection::kTooLong)];
      continue;
    }
    Propagation p = propagator_->Propagate(nodes_[from], u);
    count_steps(p.results);
    Rejection why = validity_->Check(p.results);
    if (why == Rejection::kNone && LeftGoal(nodes_[from].in_goal, 0, p.results)) why = Rejection::kLeftGoal;
    if (why != Rejection::kNone) {
      ++m.rejected[static_cast<int>(why)];
      continue;
    }
    nodes_.push_back(MakeChild(from, u, std::move(p)));
    const int child = static_cast<int>(nodes_.size()) - 1;
    grid_->Add(child, evaluator_->Projection(nodes_[child]));
    AddToPool(child);
    if (Better(child, lead)) {
      lead = child;
      record(child);
    }
    if (is_best(child)) best = child;
    if (!goal_->Satisfied(nodes_[child].goal_fraction)) continue;
    if (try_candidate(child)) return finish(PlannerStatus::kExactSolution, solution);
  }
  if (kept.rate >= 0.0) {  // the budget ended after a failed validation: the best candidate
    result.status = PlannerStatus::kExactSolution;
    result.controls = kept.controls;
    result.reference = kept.reference;
    result.final_results = kept.final_results;
    result.plan_particles = kept.particles;
    m.goal_fraction = kept.goal_fraction;
    m.solution_validation = kept.validation;
    m.nodes = discarded + static_cast<std::int64_t>(nodes_.size());
    m.grid_cells = static_cast<std::int64_t>(grid_->cells());
    m.wall_time_s = elapsed();
    return result;
  }
  result.final_results = best == 0 ? std::vector<PropagationResult>{} : node_results(best);
  return finish(PlannerStatus::kTimeout, best);
}

}  // namespace rcap
