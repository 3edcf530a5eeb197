#pragma once
// Joint impedance control with gravity compensation and inertia feed-forward (the paper's eq. 2):
//   tau = M(q) qdd_d + K (q_d - q) + D (qd_d - qd) + g(q),
// torques clipped at the joint limits.

#include <mujoco/mujoco.h>

#include "planner/base/reference.h"
#include "planner/base/types.h"

namespace rcap {

struct ImpedanceConfig {
  /// Joint stiffness K (diagonal), Nm/rad. The paper: 200 on every joint.
  Vector7 stiffness_Nm_per_rad = Vector7::Constant(200.0);
  /// Modal damping ratio of the double-diagonalization design.
  double damping_ratio = 0.7;
  /// D is redesigned from M(q) every this many control steps (1 = every step). A 7x7 generalized
  /// eigensolve costs ~3 us, a third of a simulation step, so the default refreshes every 50 ms.
  int damping_update_steps = 10;
};

/// The controller's own state, carried by every particle (and part of its snapshot).
struct ImpedanceState {
  Matrix7 damping_Nms_per_rad = Matrix7::Zero();
  /// Steps until D is redesigned; 0 redesigns at the next step.
  int steps_until_design = 0;
  /// Goal-held execution (goal.hold): set once the part reached the goal; from then on the
  /// controller holds `hold_q_rad`, the reference position commanded at that step, at rest.
  bool holding = false;
  Vector7 hold_q_rad = Vector7::Zero();
  /// Steps held so far; with goal.end_when_held the execution ends (`ended`) at the first step at
  /// which they span goal.settle_time_s and the part is in the goal (rcap::ParticleSimulator).
  int held_steps = 0;
  bool ended = false;
};

/// Immutable controller description; per-particle state lives in ImpedanceState.
class ImpedanceController {
 public:
  ImpedanceController(const ImpedanceConfig& config, const Vector7& torque_limits_Nm);

  /// Double-diagonalization damping design: with M = Q Q^T and K = Q diag(lambda) Q^T
  /// (the generalized eigenproblem K v = lambda M v), D = Q diag(2 zeta sqrt(lambda)) Q^T.
  Matrix7 DesignDamping(const Matrix7& inertia) const;

  /// Computes the torque for the state in `d` (call between mj_step1 and mj_step2, which provides
  /// M(q) and the bias forces), clips it at the limits and writes it to d->qfrc_applied[0..6].
  /// g(q) is MuJoCo's qfrc_bias (gravity plus Coriolis/centrifugal, one RNE pass that MuJoCo
  /// computes anyway). Returns max_i |tau_i| / tau_max_i before clipping.
  double Apply(const mjModel& m, mjData* d, const ReferencePoint& ref, ImpedanceState* state) const;

  const ImpedanceConfig& config() const { return config_; }
  const Vector7& torque_limits_Nm() const { return torque_limits_Nm_; }

 private:
  ImpedanceConfig config_;
  Vector7 torque_limits_Nm_;
};

/// The robot block (first kArmDof dofs) of MuJoCo's sparse joint-space inertia d->qM.
Matrix7 RobotInertia(const mjModel& m, const mjData& d);

}  // namespace rcap
