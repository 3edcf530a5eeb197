#pragma once
// The verdict on one simulated execution or particle: why it failed, or that it did not. Stored as
// integer codes in outcomes files (docs/FORMATS.md).

#include <cstdint>

namespace rcap {

/// Why an execution failed (0: it did not).
enum class Failure : std::int64_t { kNone = 0, kNotInserted = 1, kTorqueLimit = 2, kInstability = 3, kPenetration = 4 };
const char* FailureName(Failure f);

}  // namespace rcap
