#include "planner/base/verdict.h"

namespace rcap {

const char* FailureName(Failure f) {
  switch (f) {
    case Failure::kNone: return "none";
    case Failure::kNotInserted: return "not_inserted";
    case Failure::kTorqueLimit: return "torque_limit";
    case Failure::kInstability: return "instability";
    case Failure::kPenetration: return "penetration";
    case Failure::kContactForce: return "contact_force";
  }
  return "?";
}

const char* FailureCodeList() {
  return "0 none, 1 not_inserted, 2 torque_limit, 3 instability, 4 penetration, 5 contact_force";
}

}  // namespace rcap
