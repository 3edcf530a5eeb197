#include "planner/sim/ik.h"

#include <algorithm>
#include <vector>

#include <Eigen/Dense>

namespace rcap {

Eigen::Vector3d RotationError(const Eigen::Matrix3d& to, const Eigen::Matrix3d& from) {
  const Eigen::AngleAxisd aa(to * from.transpose());
  return aa.angle() * aa.axis();
}

Pose SitePoseAt(const mjModel& m, int site, const Vector7& q) {
  IkSolver fk(m, site);
  return fk.Forward(q);
}

IkSolver::IkSolver(const mjModel& m, int site_id, const IkConfig& config)
    : m_(m), site_(site_id), config_(config), d_(MakeData(m)) {
  for (int i = 0; i < kArmDof; ++i) {
    const bool limited = m.jnt_limited[i];
    lower_[i] = limited ? m.jnt_range[2 * i] : -1e9;
    upper_[i] = limited ? m.jnt_range[2 * i + 1] : 1e9;
  }
}

void IkSolver::SetConfiguration(const Vector7& q) {
  std::copy(m_.qpos0, m_.qpos0 + m_.nq, d_->qpos);
  std::copy(q.data(), q.data() + kArmDof, d_->qpos);
  mj_kinematics(&m_, d_.get());
  mj_comPos(&m_, d_.get());
}

Pose IkSolver::Forward(const Vector7& q) {
  SetConfiguration(q);
  Pose p;
  p.position_m = Eigen::Map<const Eigen::Vector3d>(d_->site_xpos + 3 * site_);
  p.rotation = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d_->site_xmat + 9 * site_);
  return p;
}

IkResult IkSolver::Solve(const Pose& target, const Vector7& seed) {
  IkResult r;
  r.q = seed.cwiseMax(lower_).cwiseMin(upper_);
  for (r.iterations = 0; r.iterations <= config_.max_iterations; ++r.iterations) {
    const Pose now = Forward(r.q);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = target.position_m - now.position_m;
    e.tail<3>() = RotationError(target.rotation, now.rotation);
    r.position_error_m = e.head<3>().norm();
    r.orientation_error_rad = e.tail<3>().norm();
    if (r.position_error_m < config_.position_tolerance_m &&
        r.orientation_error_rad < config_.orientation_tolerance_rad) {
      r.converged = true;
      return r;
    }
    if (r.iterations == config_.max_iterations) break;
    const Eigen::Matrix<double, 6, kArmDof> J = CurrentJacobian();  // Forward(r.q) set the configuration
    const double lambda2 = config_.damping * config_.damping;
    const Eigen::Matrix<double, 6, 6> A = J * J.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
    Vector7 dq = J.transpose() * A.ldlt().solve(e);
    const double step = dq.cwiseAbs().maxCoeff();
    if (step > config_.max_step_rad) dq *= config_.max_step_rad / step;
    r.q = (r.q + dq).cwiseMax(lower_).cwiseMin(upper_);
  }
  return r;
}

Eigen::Matrix<double, 6, kArmDof> IkSolver::Jacobian(const Vector7& q) {
  SetConfiguration(q);
  return CurrentJacobian();
}

Eigen::Matrix<double, 6, kArmDof> IkSolver::CurrentJacobian() {
  std::vector<double> jacp(3 * m_.nv), jacr(3 * m_.nv);
  mj_jacSite(&m_, d_.get(), jacp.data(), jacr.data(), site_);
  Eigen::Matrix<double, 6, kArmDof> J;
  for (int row = 0; row < 3; ++row) {
    for (int c = 0; c < kArmDof; ++c) {
      J(row, c) = jacp[row * m_.nv + c];
      J(row + 3, c) = jacr[row * m_.nv + c];
    }
  }
  return J;
}

Vector7 PressTarget(IkSolver& ik, const Vector7& q_contact, const Eigen::Vector3d& force_N,
                    const Vector7& stiffness_Nm_per_rad) {
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();
  wrench.head<3>() = force_N;
  const Vector7 tau = ik.Jacobian(q_contact).transpose() * wrench;
  return q_contact + tau.cwiseQuotient(stiffness_Nm_per_rad);
}

}  // namespace rcap
