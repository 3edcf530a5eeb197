#pragma once
// A hand-written nominal insertion: what a programmer would teach for a perfectly known model.

#include "planner/sim/ik.h"
#include "planner/base/reference.h"
#include "planner/sim/scenario.h"

namespace rcap {

struct NominalInsertionConfig {
  double approach_height_m = 0.003;   ///< stop above the goal's entry surface before the descent
  double press_depth_m = 0.003;       ///< target the tip this far below the goal site (presses)
  double approach_speed_m_per_s = 0.015;
  double insertion_speed_m_per_s = 0.010;
  double hold_s = 0.5;
};

/// Tip target positions above and at the goal along the goal site's axis, solved by IK with the
/// start pose's tip orientation, joined by rest-to-rest segments at the given tip speeds, then a
/// hold. `entry_height_m` is the height of the entry surface above the goal site (PEG: 0.02).
/// Throws std::runtime_error if IK does not converge.
Reference MakeNominalInsertion(const Scenario& scenario, double entry_height_m,
                               const NominalInsertionConfig& config = {});

}  // namespace rcap
