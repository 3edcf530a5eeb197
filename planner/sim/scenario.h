#pragma once
// A scenario = an MJCF file (robot + grasped part + fixture) + an INI file (see docs/SCENARIOS.md).

#include <optional>
#include <stdexcept>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "planner/base/execution.h"
#include "planner/base/model_params.h"
#include "planner/sim/controller.h"
#include "planner/sim/mujoco_handle.h"
#include "planner/base/reference.h"
#include "planner/base/types.h"

namespace rcap {

/// A user-input error in a scenario: the message names the file and the field.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One uncertain model parameter: nominal value, planning interval, evaluation interval.
struct ParameterRange {
  double nominal = 1.0;
  double plan_min = 1.0 / 8.0, plan_max = 8.0;  ///< default nominal/8 ... 8*nominal
  double eval_min = 1.0 / 8.0, eval_max = 8.0;  ///< default nominal/8 ... 8*nominal
};

/// Bounds of the grasp offset of the part in its parent (grasp) frame's x and y.
struct GraspOffsetBounds {
  double x_min_m = -0.002, x_max_m = 0.002;
  double y_min_m = -0.002, y_max_m = 0.002;
};

struct GoalConfig {
  std::string site;                    ///< goal site: origin at the target tip position, +z out of the hole
  double threshold_m = 0.002;          ///< d*: the goal holds when dist(q) < d*
  double lateral_tolerance_m = 0.002;  ///< lateral slack of the tip around the goal axis
  double gamma = 0.9;                  ///< a belief is in the goal when > gamma of its particles are
  double settle_time_s = 0.5;          ///< hold time after a plan before success is judged (replays)
  /// Goal-held execution: once a particle's part is in the goal (dist < d*), its controller holds
  /// the reference position of that step at rest for the rest of the plan, in planning, validation,
  /// shortening and replays alike (a cell that senses the insertion and stops). Off: open loop.
  bool hold = false;
  /// Goal-held executions end at the insertion: once a particle has been held for settle_time_s
  /// and its part is in the goal, its execution is over (a cell that senses the insertion, confirms
  /// it for the settle time and stops; a part still settling back into the goal is held on), and
  /// its remaining steps are not simulated; its clock still advances to the reference's end. The
  /// verdict is the one at that step. False: held to the plan's end (rcap before 2026-12-21).
  bool end_when_held = true;
};

/// Whether executions under `goal` end at their confirmed insertion: goal-held and end_when_held.
/// What plans and outcomes files record as `execution_ends_at_insertion` (docs/FORMATS.md).
inline bool EndsAtInsertion(const GoalConfig& goal) { return goal.hold && goal.end_when_held; }

struct ValidityConfig {
  double torque_ratio_max = 1.0;       ///< reject when max_i |tau_i| / tau_max_i exceeds this
  double penetration_max_m = 0.001;    ///< reject when any contact penetrates deeper
  double contact_force_max_N = 200.0;  ///< reject when any contact's normal force exceeds this
  /// Planning only: reject a control after which a particle that was in the goal at its start is
  /// out of it (the plan must not undo an insertion while it serves the other particles).
  bool keep_goal = false;
  /// Planning only: the longest plan (s of motion, its settle hold included) the search may make;
  /// a control that would take a node's plan beyond it is rejected before it is simulated
  /// (Rejection::kTooLong). 0: no limit.
  double max_plan_duration_s = 0.0;
};

/// A box in the goal site's frame (m): min and max corners.
struct GoalFrameBox {
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();
};

/// One move primitive of the control sampler: a [move.NAME] section of the scenario INI
/// (docs/PLANNING.md). A move proposes a Cartesian tip target in the goal frame, an orientation and
/// a duration; the sampler picks one move per control with probability proportional to its weight,
/// and each move draws from its own counter stream (keyed by its name), so adding, removing or
/// reweighting one move changes no other move's draws.
struct MoveConfig {
  enum class Type {
    kUniform,  ///< target uniform in the task box, orientation within the tolerance
    kPlunge,   ///< on the goal axis, depth_m below the goal site, start orientation
    kLocal,    ///< the node's reference displaced by up to step_m, turned by up to rotation_rad
    kSearch,   ///< in one of boxes_m (or over the task box's lateral extent at height_m), tilted
    kAlign,    ///< aimed so that a particle outside the goal comes over the opening (endgame)
    kDescend,  ///< straight down from the node's reference tip to depth_m below the goal site
  };
  std::string name;
  Type type = Type::kUniform;
  double weight = 0.0;
  double depth_m = 0.003;                                      ///< plunge, descend
  Eigen::Vector3d step_m = Eigen::Vector3d(0.001, 0.001, 0.002);  ///< local
  double rotation_rad = 0.01;                                  ///< local
  double height_m = 0.0;                                       ///< search (without boxes), align
  std::vector<GoalFrameBox> boxes_m;                           ///< search: one picked uniformly
  /// search, align: the start orientation turned about the goal frame's x and y axes by angles
  /// uniform in +-tilt_rad, so an edge or corner leads.
  double tilt_rad = 0.0;
  int max_outside = 1;       ///< align: at nodes with 1..max_outside particles outside the goal
  double jitter_m = 0.0005;  ///< align: lateral jitter per axis
  /// plunge, descend, search, align: press with a pure force along the goal frame's -z instead of pulling the
  /// flange to the target: the target is then where the tip touches, and the joint reference is set
  /// so that the impedance balances this force, with no sideways force or moment, at that pose
  /// (rcap::PressTarget). Uniform in [min, max] N; 0 (the default) moves to the target itself.
  double press_force_min_N = 0.0;
  double press_force_max_N = 0.0;
  /// Durations uniform in [min, max] (NaN: the sampler's), at least distance / max tip speed.
  double duration_min_s = std::numeric_limits<double>::quiet_NaN();
  double duration_max_s = std::numeric_limits<double>::quiet_NaN();
};
const char* MoveTypeName(MoveConfig::Type t);  ///< "uniform", "plunge", "local", "search", "align", "descend"

/// How the planners sample controls in this scenario (docs/PLANNING.md).
struct SamplerConfig {
  /// Task box of Cartesian tip targets, in the goal site's frame (m): min and max corners.
  Eigen::Vector3d task_box_min_m = Eigen::Vector3d(-0.004, -0.004, -0.003);
  Eigen::Vector3d task_box_max_m = Eigen::Vector3d(0.004, 0.004, 0.035);
  /// Uniform moves' orientations: the start pose's tip orientation rotated by a random rotation
  /// vector whose components are uniform in +-this (rad); local moves stay within it.
  double orientation_tolerance_rad = 0.03;
  /// Segment durations are uniform in [min, max], and at least distance / max tip speed.
  double duration_min_s = 0.5;
  double duration_max_s = 2.0;
  double max_tip_speed_m_per_s = 0.02;
  /// The move primitives, in INI order. Without [move.*] sections: uniform 0.9, plunge 0.1 (3 mm).
  std::vector<MoveConfig> moves;
};

/// Node selection (the paper's sampleWeighted), the [selection] section.
struct SelectionConfig {
  /// Cell size of the coarse grid over the particles' mean tip position.
  double grid_cell_m = 0.002;
  /// Probability that a node is picked, instead of by the grid, among the progress_pool nodes with
  /// the most progress (entry plane, then progress_distance_m, then the goal fraction, then the
  /// smallest mean dist(q)). 0: the grid only.
  double progress_bias = 0.0;
  int progress_pool = 10;
  /// Progress ranking: how many particles have dist(q) below this (m); 0: unused.
  double progress_distance_m = 0.0;
  /// Progress ranking, a key ahead of progress_distance_m: how many particles' tips are below this
  /// height in the goal frame (e.g. through the first of several joins). NaN: unused.
  double progress_entry_height_m = std::numeric_limits<double>::quiet_NaN();
};

/// Which parameters vary across particles: EST (none), B-EST (grasp offset), MB-EST (all).
enum class Uncertainty { kNominal, kGraspOffset, kOffsetAndModel };

/// How model parameters are spread within their planning interval: uniformly, log2-uniformly (the
/// evaluation's scale), or the even mixture of the two (kMixed: half the density uniform, half
/// log2-uniform, so both ends of a wide interval get their share: DrawQuantile).
enum class DrawScale { kUniform, kLogUniform, kMixed };
const char* DrawScaleName(DrawScale s);           ///< "uniform", "log-uniform", "mixed"
DrawScale ParseDrawScale(const std::string& s);   ///< throws std::invalid_argument

/// How a particle set is placed in the planning box: independent random draws, or a maximin Latin
/// hypercube on the lattice that includes both ends of every interval (DesignPlanningParams).
enum class Design { kRandom, kLatinHypercube };
const char* DesignName(Design d);          ///< "random", "lhs"
Design ParseDesign(const std::string& s);  ///< throws std::invalid_argument

/// Which failing validation particles join the belief first (docs/PLANNING.md): those that ended
/// nearest the goal, or the novel ones, farthest from the belief in the planning box (FarthestFirst),
/// or the two alternating (NearestAndNovelAlternating).
enum class CounterexamplePick { kNearest, kNovel, kMixed };
const char* CounterexamplePickName(CounterexamplePick p);          ///< "nearest", "novel", "mixed"
CounterexamplePick ParseCounterexamplePick(const std::string& s);  ///< throws std::invalid_argument

/// The planning belief's particles (docs/PLANNING.md): how they are placed and spread.
struct BeliefConfig {
  /// N: the particles of a B-EST or MB-EST belief when rcap-plan is not given --particles.
  int particles = 10;
  Design design = Design::kRandom;
  DrawScale scale = DrawScale::kUniform;
};

/// Held-out validation of candidate plans, counterexample-guided augmentation and the robustness
/// estimate every plan carries (docs/PLANNING.md).
struct ValidationConfig {
  /// Validation set size M per round (drawn from the method's own belief distribution); 0: no
  /// validation (and no augmentation).
  int particles = 0;
  /// A candidate passes when at least this fraction of its validation set succeeds.
  double bar = 0.95;
  /// At most this many augmentation rounds (failing validation particles join the belief).
  int rounds = 0;
  /// Failing validation particles added to the belief per round.
  int add = 3;
  /// Which of them: nearest the goal first, or farthest from the belief (novel) first.
  CounterexamplePick pick = CounterexamplePick::kNearest;
  /// Once a validation has failed, a search that validates no further candidate for this many
  /// iterations restarts: its tree is cleared back to the root, which keeps the augmented belief, and
  /// grows anew (the best candidate so far is kept). 0: never.
  int restart_after = 0;
  /// How the validation (and shortening check) sets spread model parameters in their planning
  /// intervals; unset: as the belief ([belief] scale). A belief may start easy to plan for (uniform)
  /// and validate against the distribution it must cover (log-uniform).
  std::optional<DrawScale> scale;
  /// The robustness estimate: the final plan replayed on this many held-out draws of the evaluation
  /// distribution (every uncertain parameter log2-uniform over its evaluation interval); 0: none.
  int estimate_particles = 0;
};

/// The shortening pass after a search (docs/PLANNING.md): drop, merge and speed up the plan's
/// segments while the belief still reaches the goal and no more of a held-out check set fails.
struct ShortenConfig {
  int checks = 0;     ///< candidate plans to try (each a partial replay); 0: no shortening
  int particles = 20; ///< held-out check set (method's belief distribution), besides the belief itself
  /// The guard after the pass: the searched and the shortened plan replayed on this many fresh draws
  /// of the method's belief distribution; the shortened plan stands only if it succeeds for at least
  /// as many of them (0: no guard).
  int guard = 100;
};

/// The search budget of each trajectory, for rcap-plan's --max-iterations and --time-budget when
/// they are not given. An iteration budget gives the same plans on every machine whatever its
/// load; a wall-time budget does not.
struct BudgetConfig {
  int max_iterations = 6000;  ///< 0: none
  double time_s = 0.0;        ///< wall time, 0: none
};

struct ScenarioConfig {
  std::string name;
  std::string description;
  std::string ini_path;
  std::string ini_text;  ///< the INI file's content, for provenance
  std::string mjcf_path;
  double timestep_s = 0.005;
  ImpedanceConfig controller;
  JointMotionLimits joint_limits;
  Vector7 initial_q_rad = Vector7::Zero();
  std::string part_body;
  std::string tip_site;
  GoalConfig goal;
  ValidityConfig validity;
  GraspOffsetBounds grasp_offset;
  SamplerConfig sampler;
  SelectionConfig selection;
  BeliefConfig belief;
  ValidationConfig validation;
  ShortenConfig shorten;
  BudgetConfig budget;
  ParameterRange friction;
  std::optional<ParameterRange> stiffness_Nm_per_rad;  ///< elastic parts only
  std::optional<ParameterRange> damping_Nms_per_rad;   ///< elastic parts only
};

/// A loaded, validated scenario: the nominal model (immutable, shared by all threads) plus the
/// indices every simulation needs.
class Scenario {
 public:
  /// Loads the MJCF named by the config and validates the config against it.
  explicit Scenario(ScenarioConfig config);

  const ScenarioConfig& config() const { return config_; }
  const std::string& name() const { return config_.name; }
  /// The nominal model: INI timestep and nominal parameters applied. Never written after load.
  const mjModel& model() const { return *model_; }
  const ImpedanceController& controller() const { return controller_; }
  const Vector7& torque_limits_Nm() const { return controller_.torque_limits_Nm(); }

  int part_body() const { return part_body_; }
  int tip_site() const { return tip_site_; }
  int goal_site() const { return goal_site_; }
  const std::vector<int>& part_geoms() const { return part_geoms_; }
  const std::vector<int>& part_joints() const { return part_joints_; }
  const std::vector<int>& part_dofs() const { return part_dofs_; }

  int robot_dof() const { return kArmDof; }
  int object_dof() const { return static_cast<int>(part_dofs_.size()); }
  int actuation_dim() const { return kArmDof; }
  int state_dim() const { return 2 * (kArmDof + object_dof()); }
  bool elastic() const { return !part_joints_.empty(); }

  ModelParams NominalParams() const;
  /// Writes theta into `target` (a copy of model()): body_pos of the part body (nominal + offset),
  /// geom_friction[0] of every part geom, jnt_stiffness and dof_damping of every part joint.
  void ApplyParams(const ModelParams& theta, mjModel* target) const;

  /// dist(q): remaining insertion depth of the tip below the goal site along the site's z axis,
  /// combined with the tip's lateral excess beyond the tolerance: sqrt(max(0,z)^2 + max(0,r-tol)^2)
  /// in the goal frame. Needs current kinematics (site_xpos/site_xmat) in `d`.
  double GoalDistance(const mjData& d) const;
  bool InGoal(const mjData& d) const { return GoalDistance(d) < config_.goal.threshold_m; }

 private:
  ScenarioConfig config_;
  UniqueMjModel model_;
  ImpedanceController controller_;
  int part_body_ = -1, tip_site_ = -1, goal_site_ = -1;
  std::vector<int> part_geoms_, part_joints_, part_dofs_;
  double part_body_pos_[3] = {0, 0, 0};
};

/// Parses and validates an INI file (fields only; the model is checked by Scenario's constructor).
ScenarioConfig LoadScenarioConfig(const std::string& ini_path);

/// Checks every field of a config against its bounds, and the fields against each other, as the INI
/// loader does: throws ScenarioError naming the config's file (ini_path, or "scenario config" for a
/// config built in code) and the field. The Scenario constructor runs it, so an edited or hand-built
/// config is checked like a loaded one.
void ValidateScenarioConfig(const ScenarioConfig& c);

/// The config as INI text, every field written (defaults included, the MJCF path absolute), which
/// LoadScenarioConfig reads back to the same config. `rcap-scenario --dump` prints it.
std::string ScenarioConfigIni(const ScenarioConfig& c);

/// Every key of the scenario INI's fixed sections, "section.key", in the field list's order (the
/// [move.NAME] sections are open-ended: docs/SCENARIOS.md).
std::vector<std::string> ScenarioKeys();

/// Loads a scenario by name (data/scenarios/NAME/NAME.ini), directory or INI path.
Scenario LoadScenario(const std::string& name_or_path);

/// Loads a scenario whose plans are executed as `execution` (goal.hold set to match), or as its INI
/// says when empty; the INI text stays the scenario's (plans and outcomes files record the execution
/// apart). What rcap-plan's and rcap-evaluate's --execution do.
Scenario LoadScenario(const std::string& name_or_path, std::optional<Execution> execution);

/// NAME -> DATA/scenarios/NAME/NAME.ini; a directory -> DIR/<basename>.ini; a file -> itself.
std::string ResolveScenarioPath(const std::string& name_or_path);

/// The scenario names under DataDir()/scenarios, sorted.
std::vector<std::string> ListScenarioNames();

/// The data directory: $RCAP_DATA_DIR if set, else the source tree's data/.
std::string DataDir();

}  // namespace rcap
