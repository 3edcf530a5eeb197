#include "planner/est/assembly_progress.h"

#include <stdexcept>

namespace rcap {

bool PastEntry(const AssemblyProgressConfig& config, const Eigen::Vector3d& tip_m) {
  return config.entry && (tip_m - config.entry_point_m).dot(config.entry_normal) < 0.0;
}

AssemblyProgressEvaluator::AssemblyProgressEvaluator(const AssemblyProgressConfig& config) : config_(config) {
  if (!(config.near_distance_m >= 0.0)) throw std::invalid_argument("progress near distance must be >= 0");
  constexpr ProgressKey::Sense kLarger = ProgressKey::Sense::kLargerIsBetter;
  if (config.entry) keys_.push_back({"entered_count", kLarger});
  if (config.near_distance_m > 0.0) keys_.push_back({"near_count", kLarger});
  keys_.push_back({"goal_fraction", kLarger});
  keys_.push_back({"mean_goal_distance_m", ProgressKey::Sense::kSmallerIsBetter});
}

std::vector<double> AssemblyProgressEvaluator::Evaluate(const BeliefNode& node) const {
  if (node.tips_m.empty() || node.tips_m.size() != node.goal_distances_m.size()) {
    throw std::invalid_argument("AssemblyProgressEvaluator: a node with one tip and one goal distance per particle");
  }
  int entered = 0, near = 0;
  double mean_distance_m = 0.0;
  for (std::size_t i = 0; i < node.tips_m.size(); ++i) {
    entered += PastEntry(config_, node.tips_m[i]);
    mean_distance_m += node.goal_distances_m[i];
    near += node.goal_distances_m[i] < config_.near_distance_m;
  }
  mean_distance_m /= static_cast<double>(node.tips_m.size());
  std::vector<double> keys;
  if (config_.entry) keys.push_back(entered);
  if (config_.near_distance_m > 0.0) keys.push_back(near);
  keys.push_back(node.goal_fraction);
  keys.push_back(mean_distance_m);
  return keys;
}

}  // namespace rcap
