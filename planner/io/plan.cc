#include "planner/io/plan.h"

#include <cstddef>

namespace rcap {

namespace {

constexpr bool InEnumOrder() {
  for (std::size_t i = 0; i < kRejectionReasons.size(); ++i) {
    if (static_cast<std::size_t>(kRejectionReasons[i].reason) != i + 1) return false;
  }
  return true;
}
static_assert(InEnumOrder(), "kRejectionReasons must list every reason after kNone once, in enum order");

}  // namespace

const char* RejectionName(Rejection r) {
  if (r == Rejection::kNone) return "none";
  const int i = static_cast<int>(r) - 1;
  return i >= 0 && i < static_cast<int>(kRejectionReasons.size()) ? kRejectionReasons[i].name : "?";
}

const char* StatusName(PlannerStatus s) {
  switch (s) {
    case PlannerStatus::kExactSolution: return "exact";
    case PlannerStatus::kTimeout: return "timeout";
    case PlannerStatus::kInvalidStart: return "invalid_start";
  }
  return "?";
}

int PlannerMetrics::ProgressKeyIndex(const std::string& name) const {
  for (std::size_t i = 0; i < progress_keys.size(); ++i) {
    if (progress_keys[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace rcap
