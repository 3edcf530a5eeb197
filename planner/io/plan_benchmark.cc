#include "planner/io/plan_benchmark.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace rcap {

OmplStatus ToOmplStatus(PlannerStatus s) {
  switch (s) {
    case PlannerStatus::kExactSolution: return OmplStatus::kExactSolution;
    case PlannerStatus::kTimeout: return OmplStatus::kTimeout;
    case PlannerStatus::kInvalidStart: return OmplStatus::kInvalidStart;
  }
  return OmplStatus::kUnknown;
}

std::map<std::string, std::string> PlanBenchmarkRun(const StoredPlan& p, const RunMeasures& measures) {
  const PlannerMetrics& m = p.metrics;
  auto integer = [](long long v) { return std::to_string(v); };
  std::map<std::string, std::string> run;
  run["time REAL"] = BenchmarkReal(m.wall_time_s);
  run["total time REAL"] = BenchmarkReal(measures.total_time_s);
  run["memory REAL"] = BenchmarkReal(measures.memory_mb);
  run["status ENUM"] = integer(static_cast<int>(ToOmplStatus(p.status)));
  run["solved BOOLEAN"] = p.solved() ? "1" : "0";
  run["graph states INTEGER"] = integer(m.nodes);
  run["graph motions INTEGER"] = integer(m.nodes > 0 ? m.nodes - 1 : 0);  // a tree: one edge per non-root node
  run["iterations INTEGER"] = integer(m.iterations);
  run["trajectory INTEGER"] = integer(static_cast<long long>(p.index));
  run["particles INTEGER"] = integer(static_cast<long long>(p.particles.size()));
  run["particle steps INTEGER"] = integer(m.simulated_steps);
  run["goal fraction REAL"] = BenchmarkReal(m.goal_fraction);
  run["grid cells INTEGER"] = integer(m.grid_cells);
  for (int r = 1; r < static_cast<int>(Rejection::kCount); ++r) {
    std::string name = RejectionName(static_cast<Rejection>(r));
    for (char& c : name) {
      if (c == '_') c = ' ';
    }
    run["rejected " + name + " INTEGER"] = integer(m.rejected[r]);
  }
  run["validations INTEGER"] = integer(static_cast<long long>(m.validation.size()));
  run["particles added INTEGER"] = integer(m.particles_added);
  run["nodes pruned INTEGER"] = integer(m.nodes_pruned);
  run["restarts INTEGER"] = integer(m.restarts);
  run["solution segments INTEGER"] = p.solved() ? integer(static_cast<long long>(p.controls.size())) : "";
  run["solution duration REAL"] = p.solved() ? BenchmarkReal(p.reference.duration_s()) : "";
  run["robustness estimate REAL"] = p.estimate.trials > 0 ? BenchmarkReal(p.estimate.rate()) : "";
  return run;
}

}  // namespace rcap

namespace rcap {

BenchmarkExperiment PlanBenchmarkExperiment(const PlanFileHeader& h, const std::vector<StoredPlan>& plans,
                                            const std::vector<RunMeasures>& measures, const std::string& date,
                                            double total_time_s) {
  if (measures.size() != plans.size()) throw std::invalid_argument("PlanBenchmarkExperiment: one measure per plan");
  BenchmarkExperiment e;
  e.library = "rcap";
  std::string version = h.provenance.rcap_version;  // "0.1.0 (describe)" -> "0.1.0+describe"
  for (char& c : version) {
    if (c == ' ') c = '+';
  }
  version.erase(std::remove(version.begin(), version.end(), '('), version.end());
  version.erase(std::remove(version.begin(), version.end(), ')'), version.end());
  e.version = version.empty() ? "unknown" : version;
  e.name = h.provenance.scenario + "_" + h.method + "_N" + std::to_string(h.particles);
  for (char& c : e.name) {
    if (c == ' ' || c == '\t') c = '_';
  }
  e.properties["particles INTEGER"] = std::to_string(h.particles);
  e.properties["max_iterations INTEGER"] = std::to_string(h.max_iterations);
  e.properties["trajectories INTEGER"] = std::to_string(h.trajectories_total > 0 ? h.trajectories_total
                                                                                   : static_cast<std::int64_t>(plans.size()));
  e.properties["shard_index INTEGER"] = std::to_string(h.shard.index);
  e.properties["shard_count INTEGER"] = std::to_string(h.shard.count);
  e.host = BenchmarkHostName();
  e.date = date;
  std::string command = h.provenance.command_line;
  for (char& c : command) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  e.setup = "scenario " + h.provenance.scenario + "\nmethod " + h.method + "\nmodel fingerprint " +
            h.provenance.model.fingerprint + "\ncommand line " + command + "\nrcap " + h.provenance.rcap_version +
            "\nMuJoCo " + h.provenance.mujoco_version + "\n";
  e.cpuinfo = BenchmarkCpuInfo();
  e.seed = std::to_string(h.seed);
  e.time_limit_s = h.time_budget_s;
  e.memory_limit_mb = 0.0;
  e.runs_per_planner = static_cast<int>(plans.size());
  e.total_time_s = total_time_s;
  BenchmarkPlanner p;
  p.name = "rcap_" + h.method;
  p.common = {{"design", h.design},
              {"draw_scale", h.draw_scale},
              {"estimate_particles", std::to_string(h.estimate_particles)},
              {"max_iterations", std::to_string(h.max_iterations)},
              {"particles", std::to_string(h.particles)},
              {"scenario", h.provenance.scenario},
              {"time_budget_s", BenchmarkReal(h.time_budget_s)},
              {"validation_particles", std::to_string(h.validation_particles)},
              {"validation_rounds", std::to_string(h.validation_rounds)},
              {"validation_scale", h.validation_scale}};
  for (std::size_t i = 0; i < plans.size(); ++i) p.runs.push_back(PlanBenchmarkRun(plans[i], measures[i]));
  e.planners.push_back(std::move(p));
  return e;
}

}  // namespace rcap
