#include "planner/sim/assess.h"

namespace rcap {
namespace {

// Precedence rank of a validity failure (lower first); kNone last.
int Rank(Failure f) {
  switch (f) {
    case Failure::kInstability: return 0;
    case Failure::kTorqueLimit: return 1;
    case Failure::kPenetration: return 2;
    case Failure::kContactForce: return 3;
    default: return 4;
  }
}

}  // namespace

Failure CheckValidity(const PropagationResult& r, const ValidityConfig& v) {
  if (!r.stable()) return Failure::kInstability;
  if (r.peak_torque_ratio > v.torque_ratio_max) return Failure::kTorqueLimit;
  if (r.max_penetration_m > v.penetration_max_m) return Failure::kPenetration;
  if (r.peak_contact_force_N > v.contact_force_max_N) return Failure::kContactForce;
  return Failure::kNone;
}

bool InGoal(const PropagationResult& r, const GoalConfig& goal) {
  return r.stable() && r.goal_distance_m < goal.threshold_m;
}

Failure Assess(const PropagationResult& r, const ValidityConfig& validity, const GoalConfig& goal) {
  const Failure f = CheckValidity(r, validity);
  if (f != Failure::kNone) return f;
  return InGoal(r, goal) ? Failure::kNone : Failure::kNotInserted;
}

Failure CheckValidity(const std::vector<PropagationResult>& results, const ValidityConfig& validity) {
  Failure worst = Failure::kNone;
  for (const PropagationResult& r : results) {
    const Failure f = CheckValidity(r, validity);
    if (Rank(f) < Rank(worst)) worst = f;
  }
  return worst;
}

}  // namespace rcap
