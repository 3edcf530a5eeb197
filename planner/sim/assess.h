#pragma once
// One verdict on a simulated particle or execution, for the planner (isValid, the goal) and the
// evaluator (an execution's outcome) alike.

#include <vector>

#include "planner/base/verdict.h"
#include "planner/sim/particles.h"
#include "planner/sim/scenario.h"

namespace rcap {

/// The first bound `r` violates, in the one precedence order: instability, torque
/// (max |tau_i|/tau_max_i > torque_ratio_max), penetration (> penetration_max_m), contact force
/// (> contact_force_max_N). kNone when valid.
Failure CheckValidity(const PropagationResult& r, const ValidityConfig& validity);

/// Whether a particle is in the goal: stable and dist(q) < d* at the end.
bool InGoal(const PropagationResult& r, const GoalConfig& goal);

/// The verdict: the validity failure if any, else kNotInserted unless InGoal, else kNone.
Failure Assess(const PropagationResult& r, const ValidityConfig& validity, const GoalConfig& goal);

/// The verdict on a set of particles' validity: the highest-precedence failure of any particle
/// (kNone when every particle is valid).
Failure CheckValidity(const std::vector<PropagationResult>& results, const ValidityConfig& validity);

}  // namespace rcap
