#pragma once
// How a plan is executed: open loop to its end, or held once the part is in the goal (scenario key
// goal.hold; docs/PLANNING.md "Goal-held execution"). Plans and outcomes files record it by name.

#include <stdexcept>
#include <string>

namespace rcap {

enum class Execution { kOpenLoop, kGoalHeld };

inline const char* ExecutionName(Execution e) { return e == Execution::kGoalHeld ? "goal-held" : "open-loop"; }
inline Execution ExecutionOf(bool goal_hold) { return goal_hold ? Execution::kGoalHeld : Execution::kOpenLoop; }

/// "open-loop" or "goal-held"; anything else throws std::invalid_argument saying what is accepted.
inline Execution ParseExecution(const std::string& s) {
  if (s == "open-loop") return Execution::kOpenLoop;
  if (s == "goal-held") return Execution::kGoalHeld;
  throw std::invalid_argument("must be open-loop or goal-held, got '" + s + "'");
}

}  // namespace rcap
