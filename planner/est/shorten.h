#pragma once
// The shortening pass after a search: plans a robot can afford to run. Drops, merges and speeds up
// a solved plan's segments; every change is re-checked on the belief and on a held-out check set,
// so the plan's robustness does not fall.

#include <cstdint>
#include <functional>
#include <vector>

#include "planner/io/plan.h"
#include "planner/sim/scenario.h"

namespace rcap {

/// What the pass did.
struct ShortenStats {
  int checks = 0;    ///< candidate plans replayed
  int accepted = 0;  ///< changes kept
  double duration_before_s = 0.0;
  double duration_after_s = 0.0;
  int belief_successes_before = 0, belief_successes_after = 0;
  int check_successes_before = 0, check_successes_after = 0;
  /// Particle executions the pass ran (a candidate stops at the first batch that sinks it): its
  /// cost. The kept changes do not depend on the thread count; this count does (batches are
  /// one particle per thread).
  std::int64_t particle_executions = 0;
};

/// Reports the shortening pass's progress after every candidate: the stats so far and `max_checks`.
using ShortenProgress = std::function<void(const ShortenStats& so_far, int max_checks)>;

/// The order in which the shortening pass runs its particles. `kByLosses`: the order most likely to
/// sink a candidate soon, first the particles the current plan fails, then those that lost the most
/// earlier candidates (succeeded under the plan, failed under the candidate), then by index.
/// `kByIndex` (belief, then check set, as given) keeps the same changes at a higher cost
/// (ShortenStats::particle_executions).
enum class ShortenOrder { kByLosses, kByIndex };

/// The reference of a control sequence: rest-to-rest segments from the scenario's initial
/// configuration through each control's joint target with its duration (the search's segments).
Reference ControlsReference(const Scenario& s, const std::vector<Control>& controls);

/// Shortens a solved plan (`controls`, the last one the settle hold, which is kept) in place.
/// Candidates, in order: every segment at once sped up to the scenario's tip-speed bound
/// (sampler.max_tip_speed_m_per_s); shortcuts that join the start of control i directly to the target
/// of a later control j, for i = 0, 1, ..., each a binary search for the longest span that holds; then
/// each segment sped up on its own. A candidate
/// is executed (with the settle hold, rcap::Assess) for the belief's particles and the check set,
/// from the state before its first changed segment; it is kept when neither set has more failures
/// than the current plan, and the pass stops after `max_checks` candidates. Deterministic for any
/// thread count. `progress`, if set, is called after every candidate.
///
/// Particles run in batches, and a candidate stops at the batch that sinks it; `order` says in
/// which order (ShortenOrder).
ShortenStats ShortenPlan(const Scenario& s, const std::vector<ModelParams>& belief,
                         const std::vector<ModelParams>& check_set, int max_checks, int threads,
                         std::vector<Control>* controls, const ShortenProgress& progress = {},
                         ShortenOrder order = ShortenOrder::kByLosses);

}  // namespace rcap
