#pragma once
// A planned trajectory as a run of OMPL's benchmark log (planner/base/benchmark_log.h): OMPL's own
// per-run properties (time, memory, status, solved, graph states and motions) and rcap's.

#include <map>
#include <string>
#include <vector>

#include "planner/base/benchmark_log.h"
#include "planner/io/plan.h"
#include "planner/io/plan_file.h"

namespace rcap {

/// OMPL's status for rcap's (exact solution, timeout, invalid start).
OmplStatus ToOmplStatus(PlannerStatus s);

/// What the run measured besides the plan: the whole trajectory's time (search, validation,
/// shortening, estimate) and the process's resident-memory growth over it.
struct RunMeasures {
  double total_time_s = 0.0;
  double memory_mb = 0.0;
};

/// The run's properties ("name TYPE" -> value): time (the search's wall time), total time, memory,
/// status, solved, graph states (tree nodes), graph motions (tree edges), iterations, trajectory,
/// particles (the final belief), particle steps, goal fraction, grid cells, rejected <reason> (one per
/// rcap::Rejection), validations, particles added, nodes pruned, solution segments and solution
/// duration (solved only), robustness estimate (with an estimate only).
std::map<std::string, std::string> PlanBenchmarkRun(const StoredPlan& plan, const RunMeasures& measures);

}  // namespace rcap

namespace rcap {

/// rcap-plan's runs as an OMPL benchmark experiment: one planner "rcap_<method>" (common properties:
/// the header's settings), one run per plan (`measures[i]` for `plans[i]`). The experiment is named
/// <scenario>_<method>_N<particles>; its properties are the particles, iteration budget, trajectories
/// and shard; the setup block holds the command line and versions; the seed line is the run's seed;
/// "seconds per run" is the time budget (0: none) and "MB per run" 0 (rcap sets no memory limit).
BenchmarkExperiment PlanBenchmarkExperiment(const PlanFileHeader& header, const std::vector<StoredPlan>& plans,
                                            const std::vector<RunMeasures>& measures, const std::string& date,
                                            double total_time_s);

}  // namespace rcap
