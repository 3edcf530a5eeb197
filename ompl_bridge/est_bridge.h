#pragma once
// rcap's EST problem in OMPL (docs/PERFORMANCE.md, "Cross-check against OMPL"): rcap's propagator,
// control sampler, validity checker and goal wrapped in ompl::control::StatePropagator,
// ControlSampler / DirectedControlSampler, ompl::base::StateValidityChecker and Goal, for a
// one-particle (EST) belief, solved by ompl::control::EST with rcap's grid projection (the part
// tip's position in cells of the scenario's selection.grid_cell_m).
//
// An OMPL state is a real vector: the particle's SimState (MuJoCo fields, controller damping,
// redesign counter and goal hold), the node's reference configuration at rest, and what rcap's validity checker
// and goal read from a propagation (tip position, dist(q), peak torque ratio, deepest penetration,
// largest contact force, instability flags, an IK-failure flag), plus depth and time. A control is
// a real vector: rcap::Control's tip target, rotation vector, joint target, duration, goal-bias flag,
// and a no-solution flag (rcap's sampler found no IK solution; the propagation is then invalid).

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/control/SpaceInformation.h>

#include "planner/est/assembly.h"
#include "planner/sim/scenario.h"

namespace rcap::ompl_bridge {

/// Maps rcap nodes and controls to OMPL's real vectors and back (bitwise: doubles are copied).
class Codec {
 public:
  explicit Codec(const Scenario& s);
  unsigned state_dimension() const { return static_cast<unsigned>(state_dim_); }
  static constexpr unsigned kControlDimension = 3 + 3 + 7 + 1 + 1 + 1;

  /// A one-particle node (its particle's parameters: nominal) from an OMPL state, and back; the
  /// result's validity and goal fields are those of `r` (none for the root).
  BeliefNode Node(const ompl::base::State* state) const;
  void Encode(const SimState& end, const Vector7& q_reference_rad, const PropagationResult* r, bool ik_failure,
              int depth, double time_s, ompl::base::State* state) const;
  /// The propagation the state records (end state, tip, dist(q), peaks, instability): what rcap's
  /// validity checker and goal see.
  PropagationResult Result(const ompl::base::State* state) const;
  bool IkFailure(const ompl::base::State* state) const;
  Eigen::Vector3d Tip(const ompl::base::State* state) const;

  Control DecodeControl(const ompl::control::Control* c, bool* no_solution = nullptr) const;
  void EncodeControl(const Control& u, bool no_solution, ompl::control::Control* c) const;

 private:
  const Scenario& scenario_;
  ModelParams nominal_;
  std::size_t mj_size_, state_dim_;
};

/// What the adapter counts during a solve.
struct Counters {
  std::int64_t iterations = 0;  ///< DirectedControlSampler::sampleTo calls (one per EST iteration)
  std::int64_t particle_steps = 0;
  std::array<std::int64_t, static_cast<int>(Rejection::kCount)> rejected{};
};

/// The OMPL problem for one scenario and one trajectory's streams: the control space information
/// with rcap's components, the problem definition (start b0, rcap's goal), the projection.
struct Problem {
  std::shared_ptr<Codec> codec;
  std::shared_ptr<Counters> counters;
  ompl::control::SpaceInformationPtr si;
  ompl::base::ProblemDefinitionPtr pdef;
  ompl::base::ProjectionEvaluatorPtr projection;
  BeliefNode root;
};
/// Control draws come from rcap's stream (seed, 2k+1), as rcap-plan's trajectory k; `threads` as
/// rcap-plan's --threads.
Problem MakeProblem(const Scenario& s, std::uint64_t seed, std::uint64_t k, int threads);

struct Config {
  std::uint64_t seed = 1;
  std::uint64_t trajectory = 0;
  double time_budget_s = 0.0;       ///< 0: none
  std::int64_t max_iterations = 0;  ///< 0: none (at least one budget)
  int threads = 0;
};

struct Result {
  bool solved = false;       ///< OMPL's exact solution (rcap's goal satisfied at a tree state)
  bool approximate = false;  ///< OMPL's approximate solution (the closest state in dist(q))
  /// The solution confirmed as rcap confirms a goal node: the settle hold from its end state is valid
  /// and ends in the goal (only for solved).
  bool confirmed = false;
  std::int64_t tree_states = 0, tree_motions = 0;  ///< PlannerData vertices and edges
  double time_s = 0.0;                             ///< the solve's wall time
  Counters counters;
  std::vector<Control> controls;  ///< the solution path's controls (solved or approximate)
  SimState final_state;           ///< the path's last state
  double goal_distance_m = 0.0;   ///< dist(q) there
};

/// A result as a run of OMPL's benchmark log (planner/base/benchmark_log.h), with the properties
/// rcap-plan's log has where they mean the same: time, memory, status, solved, approximate solution,
/// graph states, graph motions, iterations, trajectory, particles (1), particle steps, rejected
/// <reason>, and confirmed (rcap's settle hold), solution segments.
std::map<std::string, std::string> BenchmarkRun(const Result& r, std::uint64_t trajectory, double memory_mb);

/// ompl::control::EST on the scenario's EST problem (one particle, nominal parameters), its planner
/// random generator seeded from (seed, trajectory).
Result SolveWithOmplEst(const Scenario& s, const Config& config);

}  // namespace rcap::ompl_bridge
