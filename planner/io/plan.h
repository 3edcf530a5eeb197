#pragma once
// The vocabulary of a plan: a control action, why an expansion was rejected, the search's status
// and metrics. The search engine produces them; the plans file stores them (docs/FORMATS.md).

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "planner/base/types.h"

namespace rcap {

/// One control action u: a Cartesian tip target, its joint-space solution, and a duration.
struct Control {
  Eigen::Vector3d target_position_m = Eigen::Vector3d::Zero();  ///< world frame
  Eigen::Vector3d target_rotation_vector = Eigen::Vector3d::Zero();  ///< relative to the start orientation
  Vector7 q_target_rad = Vector7::Zero();
  double duration_s = 0.0;  ///< requested; the segment may be longer (joint limits)
  bool goal_biased = false;
  bool settle = false;  ///< a final hold that confirms the goal (not sampled)
};

/// Why a candidate child was rejected (isValid and friends).
enum class Rejection : int {
  kNone = 0,
  kTorque,        ///< a particle exceeded the torque bound
  kInstability,   ///< a particle's simulation was unstable
  kPenetration,   ///< a contact penetrated beyond the bound
  kContactForce,  ///< a contact force beyond the bound
  kIkFailure,     ///< the control's Cartesian target had no IK solution
  kLeftGoal,      ///< a particle in the goal at the segment's start was out of it at its end (keep_goal)
  kTooLong,       ///< the control would take the plan beyond its longest duration (max_plan_duration_s)
  kCount
};

/// A rejection reason that counts (every one but kNone) and its name.
struct RejectionReason {
  Rejection reason;
  const char* name;
};
/// The counted rejection reasons in enum order, with their names: the one place the names live.
/// RejectionName, the plans file's `rejected_NAME` columns and the benchmark logs' "rejected NAME"
/// properties derive from it.
inline constexpr std::array<RejectionReason, static_cast<int>(Rejection::kCount) - 1> kRejectionReasons = {{
    {Rejection::kTorque, "torque"},
    {Rejection::kInstability, "instability"},
    {Rejection::kPenetration, "penetration"},
    {Rejection::kContactForce, "contact_force"},
    {Rejection::kIkFailure, "ik_failure"},
    {Rejection::kLeftGoal, "left_goal"},
    {Rejection::kTooLong, "too_long"},
}};
/// "none" for kNone, else the name in kRejectionReasons.
const char* RejectionName(Rejection r);

enum class PlannerStatus { kExactSolution, kTimeout, kInvalidStart };
const char* StatusName(PlannerStatus s);

/// A progress key of the search (OMPL's planner progress properties): a name, and which of two
/// values is better. The engine ranks nodes by their keys in order; it knows no key by name.
struct ProgressKey {
  enum class Sense { kLargerIsBetter, kSmallerIsBetter };
  std::string name;
  Sense sense = Sense::kLargerIsBetter;
};

/// A step of the search's progress: the most advanced node so far (the progress ranking by
/// PlannerMetrics::progress_keys) changed.
struct ProgressRecord {
  std::int64_t iteration = 0;  ///< 0: the root
  double elapsed_s = 0.0;
  std::int64_t node = 0;
  std::vector<double> keys;  ///< the node's progress keys, in PlannerMetrics::progress_keys' order
};

/// One validation of a candidate plan on held-out particles (PlannerConfig::validation_*).
struct ValidationRecord {
  std::int64_t iteration = 0;  ///< the iteration that found the candidate
  int round = 0;               ///< 0 for the first candidate; +1 after each augmentation
  int particles = 0;           ///< the belief's particle count when the candidate was found
  int successes = 0;
  int trials = 0;              ///< validation particles replayed (fewer than the set once it cannot pass)
  bool passed = false;
};

/// A plan's predicted success under the evaluation distribution: successes of `trials` held-out
/// executions and their Wilson 95 % interval (trials 0: no estimate; the bounds are then NaN).
struct RobustnessEstimate {
  int successes = 0;
  int trials = 0;
  double lower = std::numeric_limits<double>::quiet_NaN();
  double upper = std::numeric_limits<double>::quiet_NaN();
  double rate() const { return trials > 0 ? static_cast<double>(successes) / trials : std::numeric_limits<double>::quiet_NaN(); }
};

/// The shortening guard's verdict (scenario shorten.guard): its held-out set's size (0: no guard
/// ran), the successes of the searched and of the shortened plan on it, and whether the searched
/// plan was restored.
struct ShortenGuard {
  int trials = 0;
  int searched_successes = 0;
  int shortened_successes = 0;
  bool reverted = false;
};

/// What the shortening pass did to a solved plan (checks 0: it did not run). When the guard undid
/// the pass, check_successes_after is the restored (searched) plan's, check_successes_before.
struct ShortenRecord {
  int checks = 0;
  int accepted = 0;
  double duration_before_s = 0.0;     ///< the search's plan
  int check_trials = 0;               ///< the held-out check set's size
  int check_successes_before = 0;
  int check_successes_after = 0;
  ShortenGuard guard;
};

struct PlannerMetrics {
  double wall_time_s = 0.0;
  std::int64_t iterations = 0;
  std::int64_t nodes = 0;
  std::int64_t simulated_steps = 0;  ///< particle-steps, over all propagations
  std::array<std::int64_t, static_cast<int>(Rejection::kCount)> rejected{};
  double goal_fraction = 0.0;  ///< of the best node (the goal node when solved)
  std::int64_t grid_cells = 0;
  /// The progress ranking's keys, most significant first (empty: no search ran).
  std::vector<ProgressKey> progress_keys;
  /// Where the search spent its iterations: one record each time the most advanced node changed,
  /// from the root on (the confirmed goal node last, when solved).
  std::vector<ProgressRecord> progress;
  /// Every validated candidate, in order (empty without validation).
  std::vector<ValidationRecord> validation;
  /// The validation of the plan returned (index into `validation`; -1: none).
  int solution_validation = -1;
  std::int64_t particles_added = 0;  ///< counterexamples that joined the belief
  std::int64_t nodes_pruned = 0;     ///< nodes invalid for an added particle (with their subtrees)
  std::int64_t restarts = 0;         ///< stalled searches restarted from the root (restart_after)
  ShortenRecord shorten;

  /// The index of the progress key `name` in progress_keys and each record's keys; -1: none.
  int ProgressKeyIndex(const std::string& name) const;
};

}  // namespace rcap
