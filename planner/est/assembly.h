#pragma once
// The planners' components for an assembly scenario, and the three methods.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "planner/est/assembly_progress.h"
#include "planner/est/planner.h"
#include "planner/est/shorten.h"
#include "planner/io/plan_file.h"
#include "planner/sim/assess.h"
#include "planner/sim/belief.h"
#include "planner/sim/ik.h"
#include "planner/sim/scenario.h"

namespace rcap {

/// EST: one particle, nominal parameters. B-EST: N particles over the grasp offset, nominal model.
/// MB-EST: N particles over the grasp offset and the model parameters.
enum class Method { kEst, kBest, kMbest };
const char* MethodName(Method m);          ///< "est", "best", "mbest"
Method ParseMethod(const std::string& s);  ///< throws std::invalid_argument

/// What to plan, in rcap-plan's terms. Unset options take the scenario's defaults ([belief],
/// [validation], [shorten], [budget] of its INI).
struct PlanRequest {
  Method method = Method::kMbest;
  std::optional<int> particles;  ///< N; unset: the scenario's belief.particles; EST: always 1
  std::uint64_t seed = 1;
  std::optional<double> time_budget_s;        ///< 0: none; unset: the scenario's budget.time_s
  std::optional<std::int64_t> max_iterations; ///< 0: none; unset: the scenario's budget.max_iterations
  std::optional<DrawScale> scale;   ///< how MB-EST spreads model parameters in their planning intervals
  std::optional<DrawScale> validation_scale;  ///< the same for the validation and shortening check sets
  std::optional<Design> design;     ///< how the particles are placed in the planning box
  std::optional<int> validation_particles;  ///< validation set size (0: no validation)
  std::optional<int> validation_rounds;     ///< augmentation rounds (0: validate only)
  std::optional<int> estimate_particles;    ///< robustness estimate size (0: none)
  std::optional<int> shorten_checks;        ///< shortening candidates (0: no shortening)
  std::optional<int> shorten_guard;         ///< the shortening guard's set size (0: no guard)
  int threads = 0;                        ///< OpenMP threads, 0: default
};

/// The request with every unset option filled in from the scenario (EST: no validation).
PlanRequest ResolveRequest(const Scenario& s, PlanRequest req);

/// A trajectory's search budget as run: the wall time (s, 0: none) and the iteration count (0: none).
struct SearchBudget {
  double time_s = 0.0;
  std::int64_t max_iterations = 0;
};

/// The budget given (rcap-plan's or rcap-ompl-est's --time-budget and --max-iterations), each unset
/// one the scenario's budget.time_s or budget.max_iterations: a given one overrides its own key only.
/// Throws std::invalid_argument when one is negative or both end 0 (no search has an end then).
SearchBudget ResolveBudget(const BudgetConfig& scenario_budget, std::optional<double> time_s,
                           std::optional<std::int64_t> max_iterations);

/// Uncertainty of a method's belief.
Uncertainty MethodUncertainty(Method m);

/// The particle parameters of trajectory `k` (counter stream (seed, 2k)), placed by the request's
/// design (a resolved request).
std::vector<ModelParams> MethodParticles(const Scenario& s, const PlanRequest& req, std::uint64_t k);

/// Counter streams of trajectory k's held-out draws: validation round r, the robustness estimate.
/// Apart from the planning particles' (seed, 2k) and the search's (seed, 2k+1), and from each other.
std::uint64_t ValidationStream(std::uint64_t k, int round);
std::uint64_t EstimateStream(std::uint64_t k);
std::uint64_t ShortenStream(std::uint64_t k);
std::uint64_t GuardStream(std::uint64_t k);  ///< the shortening guard's held-out set

/// Replays plans open loop from the shared initial state b0, with the settle hold, and gives the
/// verdict (rcap::Assess) of each parameter vector: what the evaluator does, for the planner.
class PlanReplayer {
 public:
  PlanReplayer(const Scenario& s, int threads);
  /// The verdict of executing `plan` (WithHold of the scenario's settle time) for each of `params`;
  /// with `goal_distances_m`, also each execution's final dist(q).
  std::vector<Failure> Replay(const Reference& plan, const std::vector<ModelParams>& params,
                              std::vector<double>* goal_distances_m = nullptr);
  std::int64_t simulated_steps() const { return steps_; }
  int threads() const { return propagator_.threads(); }

 private:
  const Scenario& scenario_;
  ParticlePropagator propagator_;
  std::int64_t steps_ = 0;
};

/// The guard of the shortening pass. The pass tries many candidates on a small check set, and a
/// change that costs robustness can pass it by luck; so the searched and the shortened plan are
/// replayed on the same fresh held-out draws (`set`), and the shortened plan stands only if it
/// succeeds for at least as many of them. Otherwise the searched plan (`searched_controls`,
/// `searched`) is put back into `controls` and `reference`, and the pass's record says so: its
/// `guard` is the verdict, and its `check_successes_after` becomes the restored plan's
/// (`check_successes_before`). An empty set changes nothing. Returns the verdict.
ShortenGuard GuardShortening(const Scenario& s, const std::vector<Control>& searched_controls, const Reference& searched,
                             std::vector<Control>* controls, Reference* reference, const std::vector<ModelParams>& set,
                             int threads, ShortenRecord* record);

/// Held-out draws 0..n-1 of the method's belief distribution (its uncertainty, the validation scale,
/// the planning intervals) keyed (resolved.seed, stream): the one source of the validation sets, the
/// shortening check set and the guard's set, which differ only in their stream.
std::vector<ModelParams> HeldOutDraws(const Scenario& s, const PlanRequest& resolved, std::uint64_t stream, int n);

/// The guard's set of trajectory k: HeldOutDraws keyed GuardStream(k); empty for EST (its belief is
/// the nominal particle, which the pass keeps in the goal).
std::vector<ModelParams> GuardSet(const Scenario& s, const PlanRequest& resolved, std::uint64_t k, int n);

/// The validation sets of trajectory k: round r's set is draws 0..size-1 of the method's belief
/// distribution (its uncertainty and scale, planning intervals) keyed (seed, ValidationStream(k, r)).
/// Counterexamples come in the scenario's `validation.pick` order. kNearest: the failing particles
/// that ended closest to the goal first (those that broke a validity bound last), ties in draw
/// order. kNovel: farthest first from the belief (FarthestFirst over the method's planning box).
/// kMixed: the two alternating, nearest first (NearestAndNovelAlternating).
class HeldOutValidator final : public PlanValidator {
 public:
  HeldOutValidator(const Scenario& s, const PlanRequest& resolved, std::uint64_t k, int threads);
  int size() const override { return size_; }
  Result Validate(const Reference& plan, int round, const std::vector<ModelParams>& belief) override;
  /// Round r's parameter vectors (for tests and tools).
  std::vector<ModelParams> Set(int round) const;

 private:
  const Scenario& scenario_;
  PlanRequest request_;
  std::uint64_t k_;
  int size_;
  PlanReplayer replayer_;
};

/// The robustness estimate of a plan: its executions (with the settle hold) for `n` held-out draws
/// of the evaluation distribution (every uncertain parameter log2-uniform over its evaluation
/// interval, the offset uniform) keyed (seed, EstimateStream(k)), and their Wilson 95 % interval.
RobustnessEstimate EstimateRobustness(const Scenario& s, const Reference& plan, int n, std::uint64_t seed,
                                      std::uint64_t k, int threads);

/// What a move primitive proposes: a tip target in the goal frame, the target orientation as a
/// world rotation vector applied to the start orientation, and a duration.
struct MoveProposal {
  Eigen::Vector3d local_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_vector = Eigen::Vector3d::Zero();
  double duration_s = 0.0;
  bool goal_biased = false;
  /// > 0: the target is a contact pose, pressed with this force along the goal frame's -z.
  double press_force_N = 0.0;
};

/// How many of `particles` a node may leave outside the goal and still satisfy `goal`: `particles`
/// minus the fewest in-goal particles whose fraction goal.Satisfied accepts; 0 when none are enough.
int GoalSlack(const Goal& goal, int particles);

/// sampleControl: one of the scenario's move primitives (sampler.moves, [move.NAME] sections: uniform
/// targets in the task box, plunges on the goal axis, local moves, search moves in search boxes,
/// aimed endgame moves), picked with probability proportional to its weight; its Cartesian target
/// solved by IK from the node's reference; a duration at least distance / max tip speed. Each call
/// takes one 64-bit key from the engine's stream; the pick and every move's draws come from counter
/// streams keyed by it (a move's own stream is keyed by its name too), so a move's proposals do not
/// depend on the other moves or their weights.
class CartesianControlSampler final : public ControlSampler {
 public:
  explicit CartesianControlSampler(const Scenario& s);
  bool Sample(const BeliefNode& from, RandomStream& rng, Control* u) override;

  /// What move `move` (index into sampler.moves) proposes from `from` for call key `key`.
  MoveProposal Propose(const BeliefNode& from, std::size_t move, std::uint64_t key);
  /// The move a call with `key` picks.
  std::size_t Pick(std::uint64_t key) const;
  /// Turns a proposal into a control (IK from the node's reference); false without a solution.
  bool Solve(const BeliefNode& from, const MoveProposal& p, Control* u);

 private:
  // The aimed move's goal-frame target for `from`, `pick` in [0, 1) choosing the particle; false
  // unless 1 to max_outside + GoalSlack particles are outside the goal (the node is 1 to max_outside
  // particles short of a goal node).
  bool AlignedTarget(const MoveConfig& m, const BeliefNode& from, const Eigen::Vector3d& here, double pick,
                     const Eigen::Vector2d& jitter_m, Eigen::Vector3d* local) const;

  const Scenario& scenario_;
  IkSolver ik_;
  Eigen::Vector3d goal_position_m_;
  Eigen::Matrix3d goal_rotation_;
  Eigen::Matrix3d start_rotation_;
  std::vector<double> cumulative_;     ///< normalized cumulative move weights
  std::vector<std::uint64_t> streams_;  ///< each move's stream id (a hash of its name)
};

/// integrate: the acceleration-limited reference segment of a control, simulated for every
/// particle in parallel.
class ParticleStatePropagator final : public StatePropagator {
 public:
  ParticleStatePropagator(const Scenario& s, int threads);
  Propagation Propagate(const BeliefNode& from, const Control& u) override;
  std::vector<PropagationResult> Simulate(const std::vector<Particle>& particles, const Reference& reference) override;
  Reference MakeReference(const BeliefNode& from, const Control& u) const override;
  double control_period_s() const override { return dt_s_; }

 private:
  ParticlePropagator propagator_;
  JointMotionLimits limits_;
  double dt_s_;
};

/// isValid: every particle stable and within the scenario's torque, penetration and contact-force
/// bounds (rcap::CheckValidity, the evaluator's verdict too).
class AssemblyValidityChecker final : public ValidityChecker {
 public:
  explicit AssemblyValidityChecker(const ValidityConfig& c) : config_(c) {}
  Rejection Check(const std::vector<PropagationResult>& results) const override;

 private:
  ValidityConfig config_;
};

/// The goal: more than gamma of the particles have dist(q) < d* (and are stable).
class AssemblyGoal final : public Goal {
 public:
  explicit AssemblyGoal(const GoalConfig& c) : config_(c) {}
  bool Reached(const PropagationResult& r) const override { return InGoal(r, config_); }
  bool Satisfied(double fraction) const override { return fraction > config_.gamma; }

 private:
  GoalConfig config_;
};

/// The search settings of a scenario: grid, settle hold, progress bias, validation bar, augmentation
/// and the stalled-search restart ([selection], [goal], [validation]).
PlannerConfig AssemblyPlannerConfig(const Scenario& s);

/// The progress keys of a scenario's [selection]: progress_distance_m, and the entry plane
/// (progress_entry_height_m, in world coordinates).
AssemblyProgressConfig MakeAssemblyProgressConfig(const Scenario& s);

/// The planner for a scenario, wired with the components above and an AssemblyProgressEvaluator of
/// MakeAssemblyProgressConfig; with a validator, its config takes the validation bar, rounds and
/// additions from the scenario's [validation].
std::unique_ptr<ExpansiveTreePlanner> MakeAssemblyPlanner(const Scenario& s, int threads,
                                                          std::unique_ptr<PlanValidator> validator = nullptr,
                                                          int validation_rounds = 0);

/// The root belief b0 for the given particle parameters (shared initial state).
BeliefNode MakeRootNode(const Scenario& s, const std::vector<ModelParams>& params);

/// Whether b0 is valid: no particle starts penetrating deeper than the validity bound.
bool StartIsValid(const Scenario& s, const BeliefNode& root);

/// One planned trajectory and what it was planned with.
struct PlannedTrajectory {
  std::uint64_t index = 0;
  /// The final belief's parameters: the design's particles, then those added by augmentation.
  std::vector<ModelParams> particles;
  PlannerResult result;
  RobustnessEstimate estimate;  ///< trials 0: none
};

/// Plans trajectory k of a request: particles from stream (seed, 2k), search from (seed, 2k+1).
PlannedTrajectory PlanTrajectory(const Scenario& s, const PlanRequest& req, std::uint64_t k,
                                 const ProgressCallback& progress = {});

/// The plans-file record of a planned trajectory.
StoredPlan ToStoredPlan(const PlannedTrajectory& t);

}  // namespace rcap
