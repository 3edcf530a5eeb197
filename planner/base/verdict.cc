#include "planner/base/verdict.h"

namespace rcap {

const char* FailureName(Failure f) {
  switch (f) {
    case Failure::kNone: return "none";
    case Failure::kNotInserted: return "not_inserted";
    case Failure::kTorqueLimit: return "torque_limit";
    case Failure::kInstability: return "instability";
    case Failure::kPenetration: return "penetration";
  }
  return "?";
}

}  // namespace rcap
