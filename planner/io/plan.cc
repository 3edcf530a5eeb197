#include "planner/io/plan.h"

namespace rcap {

const char* RejectionName(Rejection r) {
  switch (r) {
    case Rejection::kNone: return "none";
    case Rejection::kTorque: return "torque";
    case Rejection::kInstability: return "instability";
    case Rejection::kPenetration: return "penetration";
    case Rejection::kContactForce: return "contact_force";
    case Rejection::kIkFailure: return "ik_failure";
    case Rejection::kLeftGoal: return "left_goal";
    case Rejection::kCount: break;
  }
  return "?";
}

const char* StatusName(PlannerStatus s) {
  switch (s) {
    case PlannerStatus::kExactSolution: return "exact";
    case PlannerStatus::kTimeout: return "timeout";
    case PlannerStatus::kInvalidStart: return "invalid_start";
  }
  return "?";
}

}  // namespace rcap
