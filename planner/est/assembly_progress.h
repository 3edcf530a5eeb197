#pragma once
// The assembly scenarios' node evaluator: the selection grid over the particles' mean tip position,
// and the progress keys of the scenario's [selection] (docs/PLANNING.md, "Progress bias").

#include <vector>

#include <Eigen/Core>

#include "planner/est/planner.h"

namespace rcap {

/// Which progress keys an assembly search ranks by, ahead of the goal fraction and the mean dist(q).
struct AssemblyProgressConfig {
  /// The key `near_count`: particles with dist(q) below this. 0: not a key.
  double near_distance_m = 0.0;
  /// The key `entered_count`, ahead of every other: particles whose tip is past this plane (on the
  /// side opposite its normal, e.g. below an entry surface, through the first join of a multi-join
  /// task). Off (default): not a key.
  bool entry = false;
  Eigen::Vector3d entry_point_m = Eigen::Vector3d::Zero();  ///< world frame
  Eigen::Vector3d entry_normal = Eigen::Vector3d::UnitZ();  ///< world frame, pointing back
};

/// Whether a tip position is past the config's entry plane (false when the plane is off).
bool PastEntry(const AssemblyProgressConfig& config, const Eigen::Vector3d& tip_m);

/// Projection: the node's mean tip position. Keys, most significant first: `entered_count` (with the
/// entry plane), `near_count` (with near_distance_m > 0), `goal_fraction`, all larger is better, and
/// `mean_goal_distance_m` (the particles' mean dist(q)), smaller is better.
class AssemblyProgressEvaluator final : public NodeEvaluator {
 public:
  explicit AssemblyProgressEvaluator(const AssemblyProgressConfig& config);
  Eigen::Vector3d Projection(const BeliefNode& node) const override { return node.mean_tip_m; }
  const std::vector<ProgressKey>& Keys() const override { return keys_; }
  std::vector<double> Evaluate(const BeliefNode& node) const override;

 private:
  AssemblyProgressConfig config_;
  std::vector<ProgressKey> keys_;
};

}  // namespace rcap
