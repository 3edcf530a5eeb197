#pragma once
// Drawing particle parameters theta for a belief (the paper's b0) and summarising outcomes.

#include <cstdint>
#include <string>
#include <vector>

#include "planner/sim/particles.h"
#include "planner/sim/scenario.h"

namespace rcap {

/// Which parameters vary across particles: EST (none), B-EST (grasp offset), MB-EST (all).
enum class Uncertainty { kNominal, kGraspOffset, kOffsetAndModel };

/// How model parameters are drawn within their planning interval.
enum class DrawScale { kUniform, kLogUniform };

/// Draws n parameter vectors from the scenario's planning intervals. Draw i uses only the counter
/// stream (seed, stream, i): the first particles are the same whatever n is. The grasp offset is
/// uniform within its bounds; friction, stiffness and damping follow `scale`.
std::vector<ModelParams> DrawPlanningParams(const Scenario& scenario, int n, std::uint64_t seed,
                                            Uncertainty uncertainty, DrawScale scale = DrawScale::kUniform,
                                            std::uint64_t stream = 0);

/// Particles sharing the scenario's initial state b0, one per parameter vector.
std::vector<Particle> MakeParticles(const Scenario& scenario, const std::vector<ModelParams>& params);

/// CSV (with a units header line) of per-particle parameters and outcomes.
std::string FormatOutcomesCsv(const Scenario& scenario, const std::vector<Particle>& particles,
                              const std::vector<PropagationResult>& results);

/// A short text of the instability flags ("stable", "nonfinite|contact_full", ...).
std::string InstabilityName(std::uint32_t flags);

}  // namespace rcap
