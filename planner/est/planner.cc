#include "planner/est/planner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rcap {

bool PastEntry(const PlannerConfig& config, const Eigen::Vector3d& tip_m) {
  return config.progress_entry && (tip_m - config.progress_entry_point_m).dot(config.progress_entry_normal) < 0.0;
}

void SummarizeParticles(const PlannerConfig& config, const std::vector<Eigen::Vector3d>& tips_m,
                        const std::vector<double>& goal_distances_m, BeliefNode* node) {
  if (tips_m.empty() || tips_m.size() != goal_distances_m.size()) {
    throw std::invalid_argument("SummarizeParticles: one tip and one goal distance per particle");
  }
  node->mean_tip_m.setZero();
  node->mean_goal_distance_m = 0.0;
  node->entered_count = 0;
  node->near_count = 0;
  for (std::size_t i = 0; i < tips_m.size(); ++i) {
    node->mean_tip_m += tips_m[i];
    node->entered_count += PastEntry(config, tips_m[i]);
    node->mean_goal_distance_m += goal_distances_m[i];
    node->near_count += goal_distances_m[i] < config.progress_distance_m;
  }
  const double n = static_cast<double>(tips_m.size());
  node->mean_tip_m /= n;
  node->mean_goal_distance_m /= n;
  node->tips_m = tips_m;
  node->goal_distances_m = goal_distances_m;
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

ExpansiveTreePlanner::ExpansiveTreePlanner(std::unique_ptr<ControlSampler> sampler,
                                           std::unique_ptr<StatePropagator> propagator,
                                           std::unique_ptr<ValidityChecker> validity, std::unique_ptr<Goal> goal,
                                           const PlannerConfig& config)
    : sampler_(std::move(sampler)),
      propagator_(std::move(propagator)),
      validity_(std::move(validity)),
      goal_(std::move(goal)),
      config_(config) {
  if (!sampler_ || !propagator_ || !validity_ || !goal_) throw std::invalid_argument("planner component missing");
  if (!(config.settle_time_s >= 0)) throw std::invalid_argument("settle time must be >= 0");
  if (!(config.progress_bias >= 0 && config.progress_bias <= 1)) throw std::invalid_argument("progress bias in [0, 1]");
  if (config.progress_pool < 1) throw std::invalid_argument("progress pool must be >= 1");
}

BeliefNode ExpansiveTreePlanner::MakeChild(int parent, const Control& u, Propagation&& p) const {
  const BeliefNode& from = nodes_[parent];
  BeliefNode child;
  child.parent = parent;
  child.control = u;
  child.q_reference_rad = u.q_target_rad;
  child.depth = from.depth + 1;
  child.time_s = from.time_s + p.reference.duration_s();
  child.particles.resize(from.particles.size());
  std::vector<Eigen::Vector3d> tips(from.particles.size());
  std::vector<double> distances(from.particles.size());
  for (size_t i = 0; i < from.particles.size(); ++i) {
    child.particles[i].state = std::move(p.results[i].end_state);
    child.particles[i].params = from.particles[i].params;
    tips[i] = p.results[i].tip_position_m;
    distances[i] = p.results[i].goal_distance_m;
  }
  SummarizeParticles(config_, tips, distances, &child);
  child.goal_fraction = goal_->Fraction(p.results);
  return child;
}

void ExpansiveTreePlanner::ExtractPlan(int node, PlannerResult* result) const {
  std::vector<int> path;
  for (int n = node; n > 0; n = nodes_[n].parent) path.push_back(n);
  result->controls.clear();
  result->reference = Reference{};
  result->reference.dt_s = propagator_->control_period_s();
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const BeliefNode& n = nodes_[*it];
    result->controls.push_back(n.control);
    result->reference.Append(propagator_->MakeReference(nodes_[n.parent], n.control));
  }
  result->metrics.goal_fraction = nodes_[node].goal_fraction;
}

PlannerResult ExpansiveTreePlanner::Solve(const BeliefNode& root, RandomStream rng, const TerminationCondition& ptc,
                                          const ProgressCallback& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  nodes_.clear();
  nodes_.push_back(root);
  nodes_[0].parent = -1;
  nodes_[0].depth = 0;
  GridNodeSelector grid(config_.grid_cell_m);
  grid.Add(0, root.mean_tip_m);
  // The progress pool: the nodes with the most progress, best first (a short sorted list).
  auto better = [&](int a, int b) {
    const BeliefNode& na = nodes_[a];
    const BeliefNode& nb = nodes_[b];
    if (na.entered_count != nb.entered_count) return na.entered_count > nb.entered_count;
    if (na.near_count != nb.near_count) return na.near_count > nb.near_count;
    if (na.goal_fraction != nb.goal_fraction) return na.goal_fraction > nb.goal_fraction;
    if (na.mean_goal_distance_m != nb.mean_goal_distance_m) return na.mean_goal_distance_m < nb.mean_goal_distance_m;
    return a < b;
  };
  std::vector<int> pool{0};
  auto add_to_pool = [&](int node) {
    if (config_.progress_bias <= 0.0) return;
    pool.insert(std::upper_bound(pool.begin(), pool.end(), node, better), node);
    if (static_cast<int>(pool.size()) > config_.progress_pool) pool.pop_back();
  };

  PlannerResult result;
  PlannerMetrics& m = result.metrics;
  int best = 0;
  std::vector<PropagationResult> best_results;
  double last_report = 0.0;
  auto count_steps = [&](const Propagation& p) {
    for (const PropagationResult& r : p.results) m.simulated_steps += r.steps;
  };
  int lead = 0;  // the most advanced node so far
  auto record = [&](int node) {
    const BeliefNode& n = nodes_[node];
    m.progress.push_back(ProgressRecord{m.iterations, elapsed(), node, n.entered_count, n.near_count, n.goal_fraction,
                                        n.mean_goal_distance_m});
  };
  record(0);
  auto finish = [&](PlannerStatus status, int node) {
    if (status == PlannerStatus::kExactSolution && m.progress.back().node != node) record(node);
    result.status = status;
    ExtractPlan(node, &result);
    m.nodes = static_cast<std::int64_t>(nodes_.size());
    m.grid_cells = static_cast<std::int64_t>(grid.cells());
    m.wall_time_s = elapsed();
    return result;
  };

  while (!ptc(m.iterations)) {
    ++m.iterations;
    if (progress && elapsed() - last_report >= 1.0) {
      last_report = elapsed();
      progress(m.iterations, static_cast<std::int64_t>(nodes_.size()), last_report);
    }
    int from = -1;
    if (config_.progress_bias > 0.0 && rng.Uniform01() < config_.progress_bias) {
      from = pool[rng.Index(pool.size())];
    } else {
      from = grid.Select(rng);
    }
    Control u;
    if (!sampler_->Sample(nodes_[from], rng, &u)) {
      ++m.rejected[static_cast<int>(Rejection::kIkFailure)];
      continue;
    }
    Propagation p = propagator_->Propagate(nodes_[from], u);
    count_steps(p);
    const Rejection why = validity_->Check(p.results);
    if (why != Rejection::kNone) {
      ++m.rejected[static_cast<int>(why)];
      continue;
    }
    std::vector<PropagationResult> results = p.results;  // kept for the plan's final outcome
    nodes_.push_back(MakeChild(from, u, std::move(p)));
    const int child = static_cast<int>(nodes_.size()) - 1;
    grid.Add(child, nodes_[child].mean_tip_m);
    add_to_pool(child);
    if (better(child, lead)) {
      lead = child;
      record(child);
    }
    // The best node (the plan on timeout): the largest goal fraction; with the progress bias on,
    // ties go to the most advanced node.
    const double fc = nodes_[child].goal_fraction, fb = nodes_[best].goal_fraction;
    if (fc > fb || (config_.progress_bias > 0.0 && fc == fb && better(child, best))) {
      best = child;
      best_results = results;
    }
    if (!goal_->Satisfied(nodes_[child].goal_fraction)) continue;
    if (config_.settle_time_s <= 0.0) {
      result.final_results = std::move(results);
      return finish(PlannerStatus::kExactSolution, child);
    }
    // Confirm: hold the reference for the settle time; the goal must still hold, validly.
    Control hold;
    hold.target_position_m = u.target_position_m;
    hold.target_rotation_vector = u.target_rotation_vector;
    hold.q_target_rad = u.q_target_rad;
    hold.duration_s = config_.settle_time_s;
    hold.settle = true;
    Propagation settled = propagator_->Propagate(nodes_[child], hold);
    count_steps(settled);
    if (validity_->Check(settled.results) != Rejection::kNone) continue;
    std::vector<PropagationResult> settled_results = settled.results;
    nodes_.push_back(MakeChild(child, hold, std::move(settled)));
    const int confirmed = static_cast<int>(nodes_.size()) - 1;
    if (goal_->Satisfied(nodes_[confirmed].goal_fraction)) {
      result.final_results = std::move(settled_results);
      return finish(PlannerStatus::kExactSolution, confirmed);
    }
    nodes_.pop_back();  // not confirmed: keep growing from the unsettled child
  }
  result.final_results = best == 0 ? std::vector<PropagationResult>{} : best_results;
  return finish(PlannerStatus::kTimeout, best);
}

}  // namespace rcap
