#pragma once
// The expansive space tree over particle beliefs (the paper's Section IV): one engine for EST,
// B-EST and MB-EST. The engine sees the problem only through narrow interfaces, as OMPL's
// control::EST does: a node selector (sampleWeighted), a control sampler (sampleControl), a
// propagator (integrate), a validity checker (isValid), a goal, a node evaluator (the grid
// projection, as a ProjectionEvaluator, and the progress keys) and a termination condition.

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "planner/sim/particles.h"
#include "planner/base/random.h"
#include "planner/io/plan.h"
#include "planner/base/reference.h"

namespace rcap {

/// A belief node b_t: N particles, the reference's configuration at rest, and bookkeeping.
struct BeliefNode {
  int parent = -1;
  Control control;  ///< the action that led here from the parent
  std::vector<Particle> particles;
  Vector7 q_reference_rad = Vector7::Zero();  ///< the reference's end (at rest)
  Eigen::Vector3d mean_tip_m = Eigen::Vector3d::Zero();
  double goal_fraction = 0.0;
  /// The node's progress keys (NodeEvaluator::Evaluate, in the order of its Keys()): what the
  /// progress ranking compares.
  std::vector<double> progress;
  std::vector<Eigen::Vector3d> tips_m;   ///< each particle's tip position (world), in particle order
  std::vector<double> goal_distances_m;  ///< each particle's dist(q), in particle order
  std::vector<std::uint8_t> in_goal;     ///< each particle's Goal::Reached, in particle order
  int depth = 0;
  double time_s = 0.0;
  /// False once a particle added to the belief made this node's segment (or an ancestor's) invalid:
  /// the node stays in the tree (indices are stable) but is never expanded again.
  bool alive = true;
};

/// The outcome of integrating a control from a node.
struct Propagation {
  Reference reference;
  std::vector<PropagationResult> results;
};

class ControlSampler {
 public:
  virtual ~ControlSampler() = default;
  /// A random control from `from`; returns false if it has no joint-space solution.
  virtual bool Sample(const BeliefNode& from, RandomStream& rng, Control* u) = 0;
};

class StatePropagator {
 public:
  virtual ~StatePropagator() = default;
  /// Simulates every particle of `from` through the reference segment of `u`.
  virtual Propagation Propagate(const BeliefNode& from, const Control& u) = 0;
  /// Simulates the given particles through `reference` (e.g. particles added to a belief, through
  /// a segment the tree already has). An empty reference evaluates them where they are.
  virtual std::vector<PropagationResult> Simulate(const std::vector<Particle>& particles, const Reference& reference) = 0;
  /// The reference segment of `u` from `from` (what Propagate simulates).
  virtual Reference MakeReference(const BeliefNode& from, const Control& u) const = 0;
  /// The control period (s): the references' dt.
  virtual double control_period_s() const = 0;
};

class ValidityChecker {
 public:
  virtual ~ValidityChecker() = default;
  virtual Rejection Check(const std::vector<PropagationResult>& results) const = 0;
};

class Goal {
 public:
  virtual ~Goal() = default;
  /// Whether one particle is in the goal (dist(q) < d*, stable).
  virtual bool Reached(const PropagationResult& r) const = 0;
  /// More than gamma of the particles are in the goal.
  virtual bool Satisfied(double fraction) const = 0;
  /// The fraction of `results` that Reached the goal (0 for none).
  double Fraction(const std::vector<PropagationResult>& results) const;
};

/// What the engine knows of a node's place and progress (OMPL's ProjectionEvaluator and planner
/// progress properties): the point the selection grid files it under, and its progress keys. The
/// engine ranks nodes by the keys lexicographically, in order, each by its sense; it knows no key
/// by name. Evaluated once the node's particle summary and goal fraction are set.
class NodeEvaluator {
 public:
  virtual ~NodeEvaluator() = default;
  /// The node's point for the selection grid (GridNodeSelector).
  virtual Eigen::Vector3d Projection(const BeliefNode& node) const = 0;
  /// The progress keys, most significant first (fixed for the evaluator's life).
  virtual const std::vector<ProgressKey>& Keys() const = 0;
  /// The node's key values, one per key of Keys(), in that order.
  virtual std::vector<double> Evaluate(const BeliefNode& node) const = 0;
};

/// Replays a candidate plan on particles the belief did not plan with, drawn from the method's own
/// belief distribution: the test that a plan fits the distribution, not only its N particles.
class PlanValidator {
 public:
  struct Result {
    int successes = 0;
    int trials = 0;
    /// The failing particles' parameters, the most useful first (candidates to join the belief).
    std::vector<ModelParams> counterexamples;
  };
  virtual ~PlanValidator() = default;
  /// The size of each validation set.
  virtual int size() const = 0;
  /// Replays `plan` (the whole reference from the shared initial state b0) on every particle of
  /// validation set `round` (each round its own held-out draws). `belief` is the parameters of the
  /// particles the plan was made for, for ranking counterexamples against them.
  virtual Result Validate(const Reference& plan, int round, const std::vector<ModelParams>& belief) = 0;
};

/// Where the tree is sparse: a coarse grid over the particles' mean tip position. Selection picks
/// a uniformly random occupied cell, then a uniformly random node in it, so a node's chance is
/// inversely proportional to its cell's occupancy.
class GridNodeSelector {
 public:
  explicit GridNodeSelector(double cell_m);
  void Add(int node, const Eigen::Vector3d& position_m);
  int Select(RandomStream& rng) const;
  std::size_t cells() const { return cells_.size(); }

 private:
  double cell_m_;
  std::unordered_map<std::uint64_t, std::size_t> index_;  // cell key -> position in cells_
  std::vector<std::vector<int>> cells_;                     // in order of first occupation
};

/// Returns true when planning must stop (OMPL's PlannerTerminationCondition); gets the number of
/// iterations done so far.
using TerminationCondition = std::function<bool(std::int64_t iterations)>;

/// Wall-time and/or iteration budget; 0 disables a budget (at least one must be set).
class Budget {
 public:
  Budget(double wall_time_s, std::int64_t max_iterations);
  bool Exhausted(std::int64_t iterations) const;
  double elapsed_s() const;
  double wall_time_s() const { return wall_time_s_; }
  std::int64_t max_iterations() const { return max_iterations_; }

 private:
  double wall_time_s_;
  std::int64_t max_iterations_;
  std::chrono::steady_clock::time_point start_;
};

struct PlannerResult {
  PlannerStatus status = PlannerStatus::kTimeout;
  std::vector<Control> controls;  ///< from the root to the goal (or to the best node)
  Reference reference;            ///< the concatenated reference of `controls`
  std::vector<PropagationResult> final_results;  ///< the last node's particles' results
  PlannerMetrics metrics;
  /// The belief particles the plan was made for: the first plan_particles of the root's (fewer than
  /// the final belief when the plan is a validated candidate kept from before later additions).
  int plan_particles = 0;
};

struct PlannerConfig {
  double grid_cell_m = 0.002;
  /// Confirm a goal node by holding its reference this long; the hold becomes the plan's final
  /// control, so a replay ends exactly where the planner judged success. 0 disables.
  double settle_time_s = 0.5;
  /// With this probability a node is selected uniformly among the `progress_pool` nodes with the
  /// most progress instead of by the grid. Progress ranks nodes by the NodeEvaluator's keys (the
  /// first that differs decides; ties go to the older node). 0 disables (and draws nothing extra
  /// from the stream).
  double progress_bias = 0.0;
  int progress_pool = 10;
  // With progress_bias > 0, the timeout plan's node breaks goal-fraction ties by this ranking too.
  /// Held-out validation (with a PlanValidator): a confirmed goal node's plan passes when at least
  /// validation_bar of its validation set succeeds. Otherwise up to validation_add of the failing
  /// particles join the belief (every live node is re-simulated for them, nodes they make invalid
  /// are pruned with their subtrees) and the search goes on, for at most validation_rounds rounds;
  /// the candidate of the last round is accepted whatever its validation. 0 rounds: validate only.
  /// When the budget ends after a failed validation, the candidate with the best validation rate so
  /// far is the solution (status exact: it reached the goal for the belief it was planned with).
  double validation_bar = 0.95;
  /// Reject a control after which a particle that was in the goal at the control's start is out
  /// of it (Rejection::kLeftGoal), also for particles added by augmentation.
  bool keep_goal = false;
  int validation_rounds = 0;
  int validation_add = 3;
  /// Once a validation has failed: after this many iterations without a further validated
  /// candidate, the search restarts. The tree is cleared back to its root (which keeps the augmented
  /// belief) and grows anew from the same stream; the best candidate so far stays the fallback.
  /// 0: never. A stalled search is one whose nodes cannot take the added particles into the goal.
  std::int64_t restart_after = 0;
  /// The longest plan (s of motion, the settle hold included) the search may make: a control whose
  /// segment would end a node's plan later than this, less settle_time_s, is rejected before it is
  /// simulated (Rejection::kTooLong). 0: no limit.
  double max_plan_duration_s = 0.0;
};

/// Sets a node's particle tips and distances and its mean tip position from its particles' tip
/// positions and dist(q), in particle order.
void SummarizeParticles(const std::vector<Eigen::Vector3d>& tips_m, const std::vector<double>& goal_distances_m,
                        BeliefNode* node);

/// Sets a node's per-particle goal membership (Goal::Reached, in particle order) and its goal
/// fraction, the share of its particles in the goal.
void SetGoalMembership(std::vector<std::uint8_t> in_goal, BeliefNode* node);

/// Where a search stands, for progress lines.
struct SearchProgress {
  std::int64_t iterations = 0;
  std::int64_t nodes = 0;
  double elapsed_s = 0.0;
  int particles = 0;              ///< the belief's size (grows with augmentation)
  int round = 0;                  ///< validation rounds done
  double lead_goal_fraction = 0;  ///< goal fraction of the most advanced node
  /// After the search, in the shortening pass (-1 before it): candidates replayed so far, the most it
  /// replays, the changes kept and the pass's wall time so far.
  int shorten_checks = -1;
  int shorten_max_checks = 0;
  int shorten_accepted = 0;
  double shorten_elapsed_s = 0.0;
  /// After the pass, while its guard replays the searched and the shortened plan: the guard's set
  /// size (0 otherwise).
  int guard_trials = 0;
};
/// Reports progress; called about once a second.
using ProgressCallback = std::function<void(const SearchProgress&)>;

/// The expansive space tree search (the paper's MB-EST loop).
class ExpansiveTreePlanner {
 public:
  /// `validator` may be null: then every confirmed goal node is the solution.
  ExpansiveTreePlanner(std::unique_ptr<ControlSampler> sampler, std::unique_ptr<StatePropagator> propagator,
                       std::unique_ptr<ValidityChecker> validity, std::unique_ptr<Goal> goal,
                       std::unique_ptr<NodeEvaluator> evaluator, const PlannerConfig& config,
                       std::unique_ptr<PlanValidator> validator = nullptr);

  /// Grows a tree from `root` until the goal or `ptc`. Deterministic for a given stream and
  /// iteration budget, whatever the thread count.
  PlannerResult Solve(const BeliefNode& root, RandomStream rng, const TerminationCondition& ptc,
                      const ProgressCallback& progress = {});

  /// The tree of the last Solve (for tests and tools).
  const std::vector<BeliefNode>& tree() const { return nodes_; }

  /// Adds particles with these parameters (at the root's shared initial state) to every node of
  /// the tree: each live node's segment is simulated for them from its parent's states, in tree
  /// order; a node whose segment they make invalid is pruned with its subtree. Then the selection
  /// grid and the progress pool are rebuilt. Used by Solve after a failed validation; public for
  /// tests. Returns the number of nodes pruned.
  std::int64_t AddParticles(const std::vector<ModelParams>& params);

 private:
  BeliefNode MakeChild(int parent, const Control& u, Propagation&& p) const;
  void Summarize(const std::vector<PropagationResult>& results, BeliefNode* node) const;
  /// Sets the node's progress keys (the evaluator's, checked for their count).
  void Evaluate(BeliefNode* node) const;
  void ExtractPlan(int node, PlannerResult* result) const;
  Reference PlanReference(int node) const;
  bool Better(int a, int b) const;
  void AddToPool(int node);
  void RebuildSelection();
  /// With keep_goal: whether a particle in the goal before (in_goal_before[first + j]) is out of
  /// it in results[j].
  bool LeftGoal(const std::vector<std::uint8_t>& in_goal_before, std::size_t first,
                const std::vector<PropagationResult>& results) const;

  std::unique_ptr<ControlSampler> sampler_;
  std::unique_ptr<StatePropagator> propagator_;
  std::unique_ptr<ValidityChecker> validity_;
  std::unique_ptr<Goal> goal_;
  std::unique_ptr<NodeEvaluator> evaluator_;
  std::unique_ptr<PlanValidator> validator_;
  PlannerConfig config_;
  std::vector<BeliefNode> nodes_;
  std::unique_ptr<GridNodeSelector> grid_;
  std::vector<int> pool_;  ///< the progress pool: the most advanced live nodes, best first
};

}  // namespace rcap
