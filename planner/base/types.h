#pragma once
#include <Eigen/Core>

namespace rcap {

/// The arm's joint count (KUKA iiwa 7 R800). Robot joints are the model's first kArmDof dofs.
inline constexpr int kArmDof = 7;

using Vector7 = Eigen::Matrix<double, kArmDof, 1>;
using Matrix7 = Eigen::Matrix<double, kArmDof, kArmDof>;

}  // namespace rcap
