#include "planner/sim/controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace rcap {

ImpedanceController::ImpedanceController(const ImpedanceConfig& config,
                                         const Vector7& torque_limits_Nm)
    : config_(config), torque_limits_Nm_(torque_limits_Nm) {
  if (!(config.stiffness_Nm_per_rad.array() > 0.0).all() || !config.stiffness_Nm_per_rad.allFinite()) {
    throw std::invalid_argument("impedance stiffness must be positive and finite");
  }
  if (!(config.damping_ratio >= 0.0) || !std::isfinite(config.damping_ratio)) {
    throw std::invalid_argument("damping ratio must be finite and non-negative");
  }
  if (config.damping_update_steps < 1) throw std::invalid_argument("damping_update_steps must be >= 1");
  if (!(torque_limits_Nm.array() > 0.0).all()) throw std::invalid_argument("torque limits must be positive");
}

Matrix7 ImpedanceController::DesignDamping(const Matrix7& inertia) const {
  const Matrix7 K = config_.stiffness_Nm_per_rad.asDiagonal();
  // Generalized eigenvectors V satisfy V^T M V = I and V^T K V = diag(lambda); hence Q = V^{-T} = M V.
  Eigen::GeneralizedSelfAdjointEigenSolver<Matrix7> solver(K, inertia);
  if (solver.info() != Eigen::Success) throw std::runtime_error("damping design: eigensolver failed");
  const Matrix7 Q = inertia * solver.eigenvectors();
  const Vector7 modal = 2.0 * config_.damping_ratio * solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return Q * modal.asDiagonal() * Q.transpose();
}

Matrix7 RobotInertia(const mjModel& m, const mjData& d) {
  Matrix7 M;
  for (int i = 0; i < kArmDof; ++i) {
    int adr = m.dof_Madr[i];
    M(i, i) = d.qM[adr];
    for (int j = m.dof_parentid[i]; j >= 0; j = m.dof_parentid[j]) {
      ++adr;
      M(i, j) = M(j, i) = d.qM[adr];
    }
  }
  return M;
}

double ImpedanceController::Apply(const mjModel& m, mjData* d, const ReferencePoint& ref,
                                  ImpedanceState* state) const {
  const Matrix7 M = RobotInertia(m, *d);
  if (state->steps_until_design <= 0) {
    state->damping_Nms_per_rad = DesignDamping(M);
    state->steps_until_design = config_.damping_update_steps;
  }
  --state->steps_until_design;

  const Eigen::Map<const Vector7> q(d->qpos), qd(d->qvel), bias(d->qfrc_bias);
  const Vector7 tau = M * ref.qdd + config_.stiffness_Nm_per_rad.cwiseProduct(ref.q - q) +
                      state->damping_Nms_per_rad * (ref.qd - qd) + bias;
  double ratio = 0.0;
  for (int i = 0; i < kArmDof; ++i) {
    const double limit = torque_limits_Nm_[i];
    const double r = std::abs(tau[i]) / limit;
    ratio = std::isnan(r) ? r : std::max(ratio, r);
    d->qfrc_applied[i] = std::clamp(tau[i], -limit, limit);
  }
  return ratio;
}

}  // namespace rcap
