#pragma once
// The verdict on one simulated execution or particle: why it failed, or that it did not. Stored as
// integer codes in outcomes files (docs/FORMATS.md).

#include <cstdint>

namespace rcap {

/// Why an execution (or a particle's segment) failed; kNone: it did not. The codes are stored.
/// rcap::Assess (planner/sim/assess.h) gives the verdict, with one precedence for the planner and the
/// evaluator: instability, torque, penetration, contact force, then not inserted.
enum class Failure : std::int64_t {
  kNone = 0,
  kNotInserted = 1,   ///< valid, but dist(q) >= d* at the end
  kTorqueLimit = 2,   ///< a joint torque beyond the bound (before clipping)
  kInstability = 3,   ///< the simulation was unstable
  kPenetration = 4,   ///< a contact penetrated deeper than the bound
  kContactForce = 5,  ///< a contact's normal force beyond the bound
};
inline constexpr int kFailureCodes = 6;
const char* FailureName(Failure f);
/// "0 none, 1 not_inserted, ..." (stored next to the codes).
const char* FailureCodeList();

}  // namespace rcap
