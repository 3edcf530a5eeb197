// rcap-ompl-est: rcap's EST problem solved by OMPL's control::EST (ompl_bridge/est_bridge.h), over the
// same trajectories' streams and budgets as `rcap-plan --method est`, for the cross-check of
// docs/PERFORMANCE.md.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>

#include <ompl/util/Console.h>

#include "planner/base/atomic_file.h"
#include "planner/base/benchmark_log.h"
#include "planner/base/cli.h"
#include "planner/base/utf8.h"
#include "planner/sim/model_source.h"
#include "planner/sim/mujoco_handle.h"
#include "ompl_bridge/est_bridge.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return rcap::cli::Run("rcap-ompl-est", argc, argv, [&] {
    rcap::InstallMujocoHandlers();
    std::string scenario_name, benchmark_log;
    int trajectories = 1, threads = 0;
    std::uint64_t seed = 1;
    double time_budget = 0;
    std::int64_t max_iterations = 0;
    po::options_description cli("Usage: rcap-ompl-est [options]");
    cli.add_options()("help,h", "show this help")(
        "scenario", po::value(&scenario_name)->default_value("peg"), "scenario name, directory or INI")(
        "trajectories", po::value(&trajectories)->default_value(1),
        "trajectories K: trajectory k draws controls from rcap-plan's stream (seed, 2k+1)")(
        "seed", po::value(&seed)->default_value(1), "seed, as rcap-plan's")(
        "time-budget", po::value(&time_budget),
        "wall-time budget per trajectory, s, 0: none (default: the scenario's budget.time_s, as rcap-plan's)")(
        "max-iterations", po::value(&max_iterations),
        "iteration budget per trajectory: EST iterations, one control sampled each, 0: none (default: the "
        "scenario's budget.max_iterations, as rcap-plan's)")(
        "threads", po::value(&threads)->default_value(0), "OpenMP threads (0: default)")(
        "benchmark-log", po::value(&benchmark_log),
        "write the runs as an OMPL benchmark log (planner control_EST; written to FILE.tmp, then renamed)");
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, cli), vm);
    if (vm.count("help")) {
      std::cout << cli << "\n";
      return rcap::cli::kExitOk;
    }
    po::notify(vm);
    if (trajectories < 1 || trajectories > 100000) throw po::error("--trajectories must be in [1, 100000]");
    if (vm.count("time-budget")) rcap::cli::RequireInRange("--time-budget", time_budget, 0, 1e7);
    if (vm.count("max-iterations") && max_iterations < 0) throw po::error("--max-iterations must be >= 0");
    rcap::cli::RequireThreads(threads);
    if (vm.count("benchmark-log")) rcap::cli::CheckOutputPath("--benchmark-log", benchmark_log);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

    const rcap::Scenario s = rcap::LoadScenario(scenario_name);
    try {
      const rcap::SearchBudget budget = rcap::ResolveBudget(
          s.config().budget, vm.count("time-budget") ? std::optional<double>(time_budget) : std::nullopt,
          vm.count("max-iterations") ? std::optional<std::int64_t>(max_iterations) : std::nullopt);
      time_budget = budget.time_s;
      max_iterations = budget.max_iterations;
    } catch (const std::invalid_argument& e) {
      throw po::error(e.what());
    }
    rcap::BenchmarkPlanner planner;
    planner.name = "control_EST";
    planner.common = {{"goal_bias", "0 (rcap's goal is not sampleable)"},
                      {"max_iterations", std::to_string(max_iterations)},
                      {"projection", "part tip position, cells of selection.grid_cell_m"},
                      {"scenario", s.name()},
                      {"time_budget_s", rcap::BenchmarkReal(time_budget)}};
    const std::string start_date = rcap::BenchmarkDate(std::chrono::system_clock::now());
    const auto t0 = std::chrono::steady_clock::now();
    int solved = 0, confirmed = 0;
    const unsigned state_dimension = rcap::ompl_bridge::Codec(s).state_dimension();
    std::printf("%s: OMPL states of %u doubles, controls of %u\n", s.name().c_str(), state_dimension,
                rcap::ompl_bridge::Codec::kControlDimension);
    std::printf("trajectory status iterations tree_states time_s confirmed\n");
    for (int k = 0; k < trajectories; ++k) {
      const double memory_before = rcap::ResidentMemoryMb();
      const rcap::ompl_bridge::Result r =
          rcap::ompl_bridge::SolveWithOmplEst(s, {seed, static_cast<std::uint64_t>(k), time_budget, max_iterations, threads});
      solved += r.solved;
      confirmed += r.confirmed;
      std::printf("%d %s %lld %lld %.3f %d\n", k, r.solved ? "exact" : (r.approximate ? "approximate" : "timeout"),
                  static_cast<long long>(r.counters.iterations), static_cast<long long>(r.tree_states), r.time_s,
                  r.confirmed ? 1 : 0);
      std::fflush(stdout);
      planner.runs.push_back(rcap::ompl_bridge::BenchmarkRun(r, k, std::max(0.0, rcap::ResidentMemoryMb() - memory_before)));
    }
    std::printf("%d/%d solved by OMPL's EST (%d confirmed by rcap's settle hold)\n", solved, trajectories, confirmed);
    if (vm.count("benchmark-log")) {
      rcap::BenchmarkExperiment e;
      e.library = "OMPL";
      e.version = RCAP_OMPL_VERSION;
      e.name = s.name() + "_ompl_est";
      e.properties["particles INTEGER"] = "1";
      e.properties["max_iterations INTEGER"] = std::to_string(max_iterations);
      e.properties["trajectories INTEGER"] = std::to_string(trajectories);
      e.host = rcap::BenchmarkHostName();
      e.date = start_date;
      std::string command;
      for (int i = 0; i < argc; ++i) command += (i ? " " : "") + rcap::SanitizeUtf8(argv[i]);
      e.setup = "scenario " + s.name() + "\nstate dimension " + std::to_string(state_dimension) +
                "\nmodel fingerprint " + rcap::ScenarioModelSource(s).fingerprint +
                "\ncommand line " + command + "\nrcap " + RCAP_VERSION + " (" + RCAP_GIT_DESCRIBE + ")\n";
      e.cpuinfo = rcap::BenchmarkCpuInfo();
      e.seed = std::to_string(seed);
      e.time_limit_s = time_budget;
      e.runs_per_planner = trajectories;
      e.total_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      e.planners.push_back(std::move(planner));
      rcap::WriteFileAtomically(benchmark_log, rcap::FormatBenchmarkLog(e));
      std::printf("wrote %s\n", benchmark_log.c_str());
    }
    return rcap::cli::kExitOk;
  }, mj_versionString());
}
