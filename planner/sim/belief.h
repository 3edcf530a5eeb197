#pragma once
// Particle parameters theta for a belief (the paper's b0) and for executions: random draws and
// space-filling designs over the planning box, draws from the evaluation distribution, and
// summaries of outcomes.

#include <cstdint>
#include <string>
#include <vector>

#include "planner/base/random.h"
#include "planner/sim/particles.h"
#include "planner/sim/scenario.h"

namespace rcap {

/// Parameter p of draw i is Uniform01(i, slot p) of a counter key; slots are fixed per parameter so
/// adding a parameter never shifts another's draws.
enum DrawSlot : std::uint64_t { kSlotOffsetX = 0, kSlotOffsetY = 1, kSlotFriction = 2, kSlotStiffness = 3, kSlotDamping = 4 };

/// The u-quantile (u in [0, 1]) of `scale`'s distribution on [lo, hi] (0 < lo on the log2 scales): lo + u (hi - lo)
/// uniform, lo (hi/lo)^u log2-uniform; kMixed inverts the mixture's distribution function
/// F(x) = (x - lo) / (2 (hi - lo)) + log(x / lo) / (2 log(hi / lo)) by bisection (to the last bit
/// when hi/lo < 2^100). The
/// ends map to lo and hi exactly. What a kMixed draw and a design's lattice on any scale use.
double DrawQuantile(DrawScale scale, double lo, double hi, double u);

/// Draw i of the planning distribution of `uncertainty` from `rng`: the grasp offset uniform within
/// its bounds, model parameters (kOffsetAndModel) in their planning intervals by `scale`, the rest
/// nominal.
ModelParams PlanningParams(const Scenario& scenario, Uncertainty uncertainty, DrawScale scale, const CounterRng& rng,
                           std::uint64_t i);

/// Draws n parameter vectors from the scenario's planning intervals. Draw i uses only the counter
/// stream (seed, stream, i): the first particles are the same whatever n is.
std::vector<ModelParams> DrawPlanningParams(const Scenario& scenario, int n, std::uint64_t seed,
                                            Uncertainty uncertainty, DrawScale scale = DrawScale::kUniform,
                                            std::uint64_t stream = 0);

/// n particles over the planning box of `uncertainty`. kRandom: DrawPlanningParams. kLatinHypercube:
/// every varied dimension (offset x, offset y; friction, stiffness, damping for kOffsetAndModel, at the
/// lattice's quantiles of `scale`: DrawQuantile) takes each of the n lattice values k / (n - 1),
/// k = 0..n-1, exactly once (both ends included; n = 1 takes the middle); of 64 random permutation
/// sets keyed by (seed, stream), the one whose closest pair of points (unit-cube coordinates) is
/// farthest apart. Deterministic; independent of threads.
std::vector<ModelParams> DesignPlanningParams(const Scenario& scenario, int n, std::uint64_t seed,
                                              Uncertainty uncertainty, DrawScale scale, std::uint64_t stream,
                                              Design design);

/// The unit-cube coordinates of `p` in the planning box of `uncertainty`: the grasp offset linear over
/// its bounds; friction (and an elastic part's stiffness and damping, for kOffsetAndModel) log2 over
/// its planning interval, the evaluation's scale. Dimensions that do not vary for `uncertainty`, or
/// whose interval is a single value, are left out (kNominal: none).
std::vector<double> PlanningBoxCoordinates(const Scenario& scenario, Uncertainty uncertainty, const ModelParams& p);

/// Greedy farthest-first order of `candidates` (indices): each next one is the candidate whose
/// Euclidean distance (PlanningBoxCoordinates) to the belief and to the candidates before it is the
/// largest; ties go to the earlier candidate. With an empty belief the first candidate leads.
/// Deterministic; the order counterexample augmentation adds novel particles in (validation.pick).
std::vector<int> FarthestFirst(const Scenario& scenario, Uncertainty uncertainty, const std::vector<ModelParams>& belief,
                               const std::vector<ModelParams>& candidates);

/// Alternating order of `candidates` (indices; given nearest-the-goal first): positions 0, 2, 4, ...
/// take the first candidate not yet taken in input order, positions 1, 3, 5, ... the one farthest
/// (as in FarthestFirst) from the belief and every candidate taken before it. With augmentation's
/// add = 2: one nearest and one novel particle per round (validation.pick = mixed).
std::vector<int> NearestAndNovelAlternating(const Scenario& scenario, Uncertainty uncertainty,
                                            const std::vector<ModelParams>& belief,
                                            const std::vector<ModelParams>& candidates);

/// Which model parameters vary across executions; the rest stay nominal. The grasp offset always
/// varies (uniform within its bounds).
struct VarySpec {
  bool friction = false;
  bool stiffness = false;
  bool damping = false;
  std::string Name() const;  ///< "friction", "stiffness,damping", "all", "none"
};
/// "friction", "stiffness,damping", "all", "none" or any comma list; throws std::invalid_argument.
/// Stiffness/damping need an elastic scenario.
VarySpec ParseVary(const std::string& text, const Scenario& scenario);
/// Every uncertain model parameter of the scenario ("all").
VarySpec VaryAll(const Scenario& scenario);

/// Draw i of the evaluation distribution from `rng`: varied parameters log2-uniform over their
/// evaluation intervals, the offset uniform within its bounds, the rest nominal.
ModelParams EvaluationParams(const Scenario& s, const VarySpec& vary, const CounterRng& rng, std::uint64_t i);

/// Particles sharing the scenario's initial state b0, one per parameter vector.
std::vector<Particle> MakeParticles(const Scenario& scenario, const std::vector<ModelParams>& params);

/// CSV (with a units header line) of per-particle parameters and outcomes.
std::string FormatOutcomesCsv(const Scenario& scenario, const std::vector<Particle>& particles,
                              const std::vector<PropagationResult>& results);

/// A short text of the instability flags ("stable", "nonfinite|contact_full", ...).
std::string InstabilityName(std::uint32_t flags);

}  // namespace rcap
