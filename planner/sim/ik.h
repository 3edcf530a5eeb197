#pragma once
// Cartesian target -> joint target: damped-least-squares inverse kinematics on MuJoCo Jacobians,
// kept within the joint limits.

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "planner/sim/mujoco_handle.h"
#include "planner/base/types.h"

namespace rcap {

struct Pose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

struct IkConfig {
  int max_iterations = 200;
  double damping = 1e-2;                    ///< DLS lambda (m, rad mixed units)
  double max_step_rad = 0.2;                ///< largest joint change per iteration
  double position_tolerance_m = 1e-5;
  double orientation_tolerance_rad = 1e-4;
};

struct IkResult {
  Vector7 q = Vector7::Zero();
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  int iterations = 0;
  bool converged = false;
};

/// World pose of a site with the robot at configuration q and every other joint at qpos0 (fixture
/// sites: their static pose).
Pose SitePoseAt(const mjModel& m, int site, const Vector7& q);

/// Rotation vector (world frame) that turns `from` into `to`.
Eigen::Vector3d RotationError(const Eigen::Matrix3d& to, const Eigen::Matrix3d& from);

/// IK for one site of a model. Holds its own scratch mjData: one solver per thread.
class IkSolver {
 public:
  /// `m` must outlive the solver. Non-robot joints stay at qpos0.
  IkSolver(const mjModel& m, int site_id, const IkConfig& config = {});

  /// Pose of the site at robot configuration q.
  Pose Forward(const Vector7& q);

  /// Solves for the site at `target`, starting from `seed`; joints clamped to their ranges.
  IkResult Solve(const Pose& target, const Vector7& seed);

  /// The site's 6x7 Jacobian at q (world frame; rows: translation, then rotation).
  Eigen::Matrix<double, 6, kArmDof> Jacobian(const Vector7& q);

 private:
  void SetConfiguration(const Vector7& q);
  Eigen::Matrix<double, 6, kArmDof> CurrentJacobian();  ///< at the last SetConfiguration

  const mjModel& m_;
  int site_;
  IkConfig config_;
  UniqueMjData d_;
  Vector7 lower_, upper_;
};

/// Joint reference that presses with a pure force: the joint impedance K (q_d - q) balances the wrench
/// (force_N at the site, no moment) exactly when the robot is at q_contact, so q_d = q_contact +
/// K^-1 J^T [force; 0]. A Cartesian target below a surface instead (the flange pulled straight down)
/// makes a joint impedance push sideways too, because K_cartesian = (J K^-1 J^T)^-1 couples its axes;
/// on a slippery surface the part then slides until that sideways force vanishes (about 0.47 mm per mm
/// of pressing depth on PEG), on a sticky one it does not: a friction-dependent result. Pressed this way,
/// the equilibrium on the surface is the same for every friction value. docs/PLANNING.md.
Vector7 PressTarget(IkSolver& ik, const Vector7& q_contact, const Eigen::Vector3d& force_N,
                    const Vector7& stiffness_Nm_per_rad);

}  // namespace rcap
