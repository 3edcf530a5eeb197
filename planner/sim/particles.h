#pragma once
// Particles: full MuJoCo state snapshots with their own model parameters, simulated in parallel.

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include <mujoco/mujoco.h>

#include "planner/sim/controller.h"
#include "planner/sim/mujoco_handle.h"
#include "planner/base/reference.h"
#include "planner/sim/scenario.h"

namespace rcap {

/// A full simulation snapshot. MuJoCo 2.2.2 has no mj_getState: rcap saves exactly what
/// determines the next step, (time, qpos, qvel, act, qacc_warmstart, ctrl, qfrc_applied,
/// xfrc_applied, mocap_pos, mocap_quat), plus the impedance controller's state. Restoring it
/// reproduces the continuation bitwise.
struct SimState {
  std::vector<double> mj;  ///< the MuJoCo fields above, concatenated in that order
  ImpedanceState controller;

  static std::size_t Size(const mjModel& m);
  void Capture(const mjModel& m, const mjData& d, const ImpedanceState& c);
  void Restore(const mjModel& m, mjData* d, ImpedanceState* c) const;
  double time_s() const { return mj.empty() ? 0.0 : mj[0]; }
};

/// Bitwise equality of two snapshots (NaN-safe, -0 != +0).
bool BitwiseEqual(const SimState& a, const SimState& b);

struct Particle {
  SimState state;
  ModelParams params;
};

/// Instability reasons, as bit flags.
enum InstabilityFlags : std::uint32_t {
  kStable = 0,
  kNonFinite = 1u << 0,       ///< NaN/Inf in the state or torques (mjWARN_BADQPOS/BADQVEL)
  kBadAcceleration = 1u << 1,  ///< mjWARN_BADQACC (MuJoCo resets such data)
  kContactFull = 1u << 2,     ///< mjWARN_CONTACTFULL: contact buffer full
  kConstraintFull = 1u << 3,  ///< mjWARN_CNSTRFULL: constraint buffer full
};

struct PropagationResult {
  SimState end_state;
  double peak_torque_ratio = 0.0;      ///< max over steps and joints of |tau_i| / tau_max_i (pre-clip)
  double max_penetration_m = 0.0;      ///< deepest contact penetration seen
  double peak_contact_force_N = 0.0;   ///< largest contact normal force seen
  std::uint32_t instability = kStable;  ///< InstabilityFlags; the simulation stops at the first
  double goal_distance_m = std::numeric_limits<double>::infinity();  ///< dist(q) at the end
  /// World position of the part's tip site at the end (NaN if unstable).
  Eigen::Vector3d tip_position_m = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double first_goal_time_s = std::numeric_limits<double>::quiet_NaN();  ///< first dist < d*, or NaN
  int steps = 0;                       ///< steps simulated
  int ended_steps = 0;                 ///< steps not simulated after the execution ended (goal.end_when_held)
  bool stable() const { return instability == kStable; }
};

/// The shared initial state b0 of a scenario: the arm at robot.initial_q_rad at rest, the part at
/// its model pose, time 0, controller damping designed on the first step.
SimState InitialState(const Scenario& scenario);

/// One worker's scratch: its own copy of the scenario model (parameters are written here per
/// particle) and its own mjData. Not thread-safe; one per thread.
class ParticleSimulator {
 public:
  explicit ParticleSimulator(const Scenario& scenario);

  /// Called after every simulated step with the worker's model (the particle's parameters applied),
  /// its data and the number of steps done so far. The data's time, qpos and qvel are the state after
  /// the step; its kinematics (xpos, site_xpos) still those of the state before it (mj_step2 does not
  /// recompute them): an observer that needs positions runs mj_kinematics on its own mjData. It must not
  /// modify the simulation (it gets const references) and does not change any result.
  using StepObserver = std::function<void(const mjModel& m, const mjData& d, int steps)>;

  /// Simulates `particle` through `ref` in closed loop and returns what happened.
  PropagationResult Simulate(const Particle& particle, const Reference& ref);
  /// The same simulation, calling `observer` after every step (rendering, traces).
  PropagationResult Simulate(const Particle& particle, const Reference& ref, const StepObserver& observer);

  /// The data after the last Simulate() (for inspection in tests and tools).
  const mjData& data() const { return *data_; }
  const mjModel& model() const { return *model_; }

 private:
  const Scenario& scenario_;
  UniqueMjModel model_;
  UniqueMjData data_;
};

/// Propagates particle sets through a reference in parallel with OpenMP. Each particle's result
/// depends only on that particle and the reference, so results are bitwise identical for any
/// thread count.
class ParticlePropagator {
 public:
  /// threads <= 0: OpenMP's default (OMP_NUM_THREADS or all cores).
  explicit ParticlePropagator(const Scenario& scenario, int threads = 0);

  std::vector<PropagationResult> Propagate(const std::vector<Particle>& particles, const Reference& ref);

  int threads() const { return static_cast<int>(workers_.size()); }

 private:
  std::vector<std::unique_ptr<ParticleSimulator>> workers_;
};

}  // namespace rcap
