#pragma once
#include <string>

#include "planner/sim/scenario.h"

namespace rcap {

/// The paper's Fig. 5 as a text table: one row per scenario with its dimensions and parameters.
std::string FormatScenarioTable(const std::vector<const Scenario*>& scenarios);

/// A human-readable summary of one validated scenario (for `rcap-scenario --check`).
std::string DescribeScenario(const Scenario& scenario);

}  // namespace rcap
