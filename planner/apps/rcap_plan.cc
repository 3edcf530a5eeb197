// rcap-plan: plan K trajectories with EST, B-EST or MB-EST and write them to an HDF5 plans file.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <tuple>

#include "planner/base/atomic_file.h"
#include "planner/base/benchmark_log.h"
#include "planner/base/cli.h"
#include "planner/base/execution.h"
#include "planner/base/progress.h"
#include "planner/base/utf8.h"
#include "planner/est/assembly.h"
#include "planner/io/plan_benchmark.h"
#include "planner/sim/model_source.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return rcap::cli::Run("rcap-plan", argc, argv, [&] {
    rcap::InstallMujocoHandlers();
    std::string scenario_name, method, out, config, scale, design, validation_scale, shard_text, benchmark_log;
    std::string execution;
    int particles = 0, trajectories = 0, threads = 0, validation = 0, rounds = 0, estimate = 0, shorten = 0, shorten_guard = 0;
    int stop_after = 0;
    bool resume = false;
    std::uint64_t seed = 0;
    double time_budget = 0;
    std::int64_t max_iterations = 0;
    po::options_description opts("Options (also accepted as keys of the --config INI file)");
    opts.add_options()("scenario", po::value(&scenario_name)->default_value("peg"), "scenario name, directory or INI")(
        "method", po::value(&method)->default_value("mbest"), "est | best | mbest")(
        "particles", po::value(&particles), "particles N (B-EST, MB-EST; EST uses 1; default: the scenario's belief.particles)")(
        "trajectories", po::value(&trajectories)->default_value(1), "trajectories K to plan (each its own seed stream)")(
        "seed", po::value(&seed)->default_value(1), "seed; trajectory k uses streams (seed, 2k) and (seed, 2k+1)")(
        "time-budget", po::value(&time_budget),
        "wall-time budget per trajectory, s, 0: none (default: the scenario's budget.time_s; a wall-time budget makes "
        "the plans depend on the machine's speed and load)")(
        "max-iterations", po::value(&max_iterations),
        "iteration budget per trajectory, 0: none (default: the scenario's budget.max_iterations)")(
        "draw-scale", po::value(&scale),
        "how MB-EST spreads model parameters in their planning intervals: uniform | log-uniform | mixed (default: the "
        "scenario's belief.scale)")(
        "design", po::value(&design), "how particles are placed in the planning box: random | lhs (default: the "
        "scenario's belief.design)")(
        "validation-scale", po::value(&validation_scale),
        "how the validation and shortening check sets spread model parameters: uniform | log-uniform | mixed (default: the "
        "scenario's validation.scale, else the draw scale)")(
        "validation", po::value(&validation),
        "validation particles per candidate plan, 0: none (default: the scenario's validation.particles)")(
        "rounds", po::value(&rounds), "augmentation rounds: failing validation particles join the belief "
        "(default: validation.rounds)")(
        "estimate", po::value(&estimate), "held-out executions of each solved plan for its robustness estimate, 0: "
        "none (default: validation.estimate_particles)")(
        "shorten", po::value(&shorten), "candidate changes the shortening pass tries on each solved plan, 0: none "
        "(default: shorten.checks)")(
        "shorten-guard", po::value(&shorten_guard), "held-out draws on which the shortened plan must succeed as often as "
        "the searched one, else the searched plan is kept, 0: no guard (default: shorten.guard)")(
        "execution", po::value(&execution),
        "how the plans will be executed, and so how every particle is simulated: open-loop | goal-held (held once "
        "its part is in the goal: docs/PLANNING.md); default: the scenario's goal.hold")(
        "threads", po::value(&threads)->default_value(0), "OpenMP threads (0: default)")(
        "shard", po::value(&shard_text)->default_value("1/1"),
        "plan only shard I of N (1-based) of the K trajectories: a contiguous range, each trajectory with its own "
        "streams, so rcap-merge of all N shard files equals the unsharded run (docs/SCALE.md)")(
        "out", po::value(&out)->default_value("plans.h5"),
        "output HDF5 file (written to OUT.tmp one trajectory at a time, renamed when complete)")(
        "resume", po::bool_switch(&resume),
        "continue an interrupted run from OUT.tmp: plans only the trajectories it lacks (refused if OUT.tmp was "
        "made with other settings)")(
        "stop-after", po::value(&stop_after)->default_value(0),
        "stop after planning this many trajectories, leaving OUT.tmp (testing)")(
        "benchmark-log", po::value(&benchmark_log),
        "also write the runs as an OMPL benchmark log (the format ompl_benchmark_statistics.py reads; written to "
        "FILE.tmp, then renamed; docs/PERFORMANCE.md)");
    po::options_description cli("Usage: rcap-plan [options]");
    cli.add_options()("help,h", "show this help")("config", po::value(&config), "INI file with the options below");
    cli.add(opts);
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, cli), vm);
    const po::variables_map from_command_line = vm;  // what the config file cannot override
    if (vm.count("help")) {
      std::cout << cli << "\n";
      return rcap::cli::kExitOk;
    }
    std::string config_text;
    if (vm.count("config")) {
      const std::string path = vm["config"].as<std::string>();
      std::ifstream in(path);
      if (!in) throw std::runtime_error(path + ": cannot open config file");
      std::stringstream buf;
      buf << in.rdbuf();
      config_text = buf.str();
      rcap::RequireUtf8(config_text, path);
      try {
        std::istringstream text(config_text);
        po::store(po::parse_config_file(text, opts, false), vm);
      } catch (const po::error& e) {
        throw std::runtime_error(path + ": " + e.what());
      }
    }
    // A bad value that came from the config file is named with the file and its key.
    auto named = [&](const po::error& e) {
      const std::string msg = e.what();
      if (config.empty() || msg.rfind("--", 0) != 0) return po::error(msg);
      const std::string key = msg.substr(2, msg.find_first_of(" :", 2) - 2);
      const bool on_command_line = from_command_line.count(key) && !from_command_line[key].defaulted();
      if (on_command_line || !vm.count(key) || vm[key].defaulted()) return po::error(msg);
      return po::error(config + ": field '" + key + "': " + msg);
    };
    rcap::Shard shard;
    std::int64_t first = 0, last = 0;
    rcap::PlanRequest req;
    try {
      po::notify(vm);
      if (vm.count("particles") && (particles < 1 || particles > 10000)) {
        throw po::error("--particles must be in [1, 10000]");
      }
      if (trajectories < 1 || trajectories > 100000) throw po::error("--trajectories must be in [1, 100000]");
      if (vm.count("time-budget")) rcap::cli::RequireInRange("--time-budget", time_budget, 0, 1e7);
      if (vm.count("max-iterations") && max_iterations < 0) throw po::error("--max-iterations must be >= 0");
      if (stop_after < 0) throw po::error("--stop-after must be >= 0");
      rcap::cli::RequireThreads(threads);
      rcap::cli::CheckOutputPath("--out", out, {{"--config", config}});
      if (vm.count("benchmark-log")) {
        rcap::cli::CheckOutputPath("--benchmark-log", benchmark_log, {{"--config", config}, {"--out", out}});
      }
      if (vm.count("time-budget") && vm.count("max-iterations") && time_budget == 0 && max_iterations == 0) {
        throw po::error("--time-budget and --max-iterations are both 0: a search needs a budget");
      }
      try {
        shard = rcap::ParseShard(shard_text);
      } catch (const std::invalid_argument& e) {
        throw po::error(std::string("--shard: ") + e.what());
      }
      std::tie(first, last) = rcap::ShardRange(trajectories, shard);

      req.method = rcap::ParseMethod(method);
      if (vm.count("particles")) req.particles = particles;
      req.seed = seed;
      if (vm.count("time-budget")) req.time_budget_s = time_budget;
      if (vm.count("max-iterations")) req.max_iterations = max_iterations;
      req.threads = threads;
      try {
        if (vm.count("draw-scale")) req.scale = rcap::ParseDrawScale(scale);
        if (vm.count("design")) req.design = rcap::ParseDesign(design);
        if (vm.count("validation-scale")) req.validation_scale = rcap::ParseDrawScale(validation_scale);
      } catch (const std::invalid_argument& e) {
        throw po::error(std::string("--design/--draw-scale/--validation-scale: ") + e.what());
      }
      if (vm.count("execution")) {
        try {
          rcap::ParseExecution(execution);
        } catch (const std::invalid_argument& e) {
          throw po::error(std::string("--execution ") + e.what());
        }
      }
      if (vm.count("validation")) {
        if (validation < 0 || validation > 100000) throw po::error("--validation must be in [0, 100000]");
        req.validation_particles = validation;
      }
      if (vm.count("rounds")) {
        if (rounds < 0 || rounds > 255) throw po::error("--rounds must be in [0, 255]");
        req.validation_rounds = rounds;
      }
      if (vm.count("shorten")) {
        if (shorten < 0 || shorten > 100000) throw po::error("--shorten must be in [0, 100000]");
        req.shorten_checks = shorten;
      }
      if (vm.count("shorten-guard")) {
        if (shorten_guard < 0 || shorten_guard > 100000) throw po::error("--shorten-guard must be in [0, 100000]");
        req.shorten_guard = shorten_guard;
      }
      if (vm.count("estimate")) {
        if (estimate < 0 || estimate > 1000000) throw po::error("--estimate must be in [0, 1000000]");
        req.estimate_particles = estimate;
      }
    } catch (const po::error& e) {
      throw named(e);
    }

    const rcap::Scenario s = rcap::LoadScenario(
        scenario_name, vm.count("execution") ? std::optional(rcap::ParseExecution(execution)) : std::nullopt);
    try {
      req = rcap::ResolveRequest(s, req);
    } catch (const std::invalid_argument& e) {  // e.g. no budget left once the scenario's fills the gaps
      throw po::error(e.what());
    }
    rcap::PlanFileHeader h;
    h.provenance.scenario = s.name();
    h.provenance.scenario_ini = s.config().ini_text;
    h.provenance.model = rcap::ScenarioModelSource(s);
    h.method = rcap::MethodName(req.method);
    h.particles = *req.particles;
    h.seed = seed;
    h.time_budget_s = *req.time_budget_s;
    h.max_iterations = *req.max_iterations;
    h.draw_scale = rcap::DrawScaleName(*req.scale);
    h.design = rcap::DesignName(*req.design);
    h.validation_scale = rcap::DrawScaleName(*req.validation_scale);
    h.validation_particles = *req.validation_particles;
    h.validation_rounds = *req.validation_rounds;
    h.estimate_particles = *req.estimate_particles;
    h.shorten_checks = *req.shorten_checks;
    h.shorten_guard = *req.shorten_guard;
    h.execution = rcap::ExecutionName(rcap::ExecutionOf(s.config().goal.hold));
    h.ends_at_insertion = rcap::EndsAtInsertion(s.config().goal) ? 1 : 0;
    for (int i = 0; i < argc; ++i) h.provenance.command_line += (i ? " " : "") + rcap::SanitizeUtf8(argv[i]);
    h.config_text = config_text;
    h.shard = shard;
    h.trajectories_total = trajectories;
    h.provenance.rcap_version = std::string(RCAP_VERSION) + " (" + RCAP_GIT_DESCRIBE + ")";
    h.provenance.mujoco_version = mj_versionString();

    // Each trajectory is written to OUT.tmp as it finishes; --resume reopens it (same run only) and
    // plans the trajectories it lacks, which gives the same file (each trajectory has its own streams).
    rcap::PlanWriter writer(out, h, resume);
    if (!writer.damaged_tmp().empty()) {
      std::fprintf(stderr, "rcap-plan: warning: %s (interrupted while it was written); starting over, which gives "
                           "the same plans\n", writer.damaged_tmp().c_str());
    } else if (writer.replaced_tmp()) {
      std::fprintf(stderr, "rcap-plan: warning: %s.tmp is left from an unfinished run; starting over (--resume "
                           "continues it)\n", out.c_str());
    }
    rcap::cli::ProgressLine progress("rcap-plan");
    std::vector<rcap::RunMeasures> measures;
    int solved = 0;
    // Resumed trajectories: their search's wall time, their memory not measured.
    for (const rcap::StoredPlan& p : writer.plans()) {
      solved += p.solved();
      measures.push_back(rcap::RunMeasures{p.metrics.wall_time_s, 0.0});
    }
    const int mine = static_cast<int>(last - first);
    const int resumed = static_cast<int>(writer.resumed());
    if (resume) {
      progress.Print(rcap::cli::Format("%s %s: resumed %d of %d trajectories from %s.tmp (%d solved); planning the "
                                       "other %d", s.name().c_str(), h.method.c_str(), resumed, mine, out.c_str(),
                                       solved, mine - resumed), /*force=*/true);
    }
    const std::string start_date = rcap::BenchmarkDate(std::chrono::system_clock::now());
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = static_cast<int>(writer.next()); k < last; ++k) {
      if (stop_after > 0 && k - static_cast<int>(first) - resumed >= stop_after) break;
      const int done = k - static_cast<int>(first);
      const int planned = done - resumed;  // in this run
      auto report = [&](const rcap::SearchProgress& sp) {
        const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // A trajectory's time: its wall-time budget, else the mean so far, else (the first) its iteration
        // budget at the rate so far.
        const double per_traj = *req.time_budget_s > 0 ? *req.time_budget_s
                                : planned > 0          ? total / planned
                                : *req.max_iterations > 0 && sp.iterations > 0
                                    ? sp.elapsed_s * static_cast<double>(*req.max_iterations) / static_cast<double>(sp.iterations)
                                    : sp.elapsed_s * 2;
        if (sp.guard_trials > 0) {  // the pass's guard (one replay of each plan on its set)
          progress.Print(rcap::cli::Format("%s %s: trajectory %d/%d, guarding the shortened plan: searched and "
                                           "shortened plans replayed on %d held-out particles, %d solved",
                                           s.name().c_str(), h.method.c_str(), done + 1, mine, sp.guard_trials, solved),
                         /*force=*/true);
          return;
        }
        if (sp.shorten_checks >= 0) {  // the shortening pass after a solved search
          const double rate = sp.shorten_checks / std::max(sp.shorten_elapsed_s, 1e-9);
          progress.Print(rcap::cli::Format(
              "%s %s: trajectory %d/%d, shortening the plan: %d of at most %d candidates replayed (%.2f/s), "
              "%d kept, %d solved, ETA %s",
              s.name().c_str(), h.method.c_str(), done + 1, mine, sp.shorten_checks, sp.shorten_max_checks, rate, sp.shorten_accepted, solved,
              rcap::cli::ProgressLine::Eta((sp.shorten_max_checks - sp.shorten_checks) / rate +
                                           per_traj * (mine - done - 1))
                  .c_str()),
              /*force=*/sp.shorten_checks == 1);  // the pass's start is a milestone
          return;
        }
        progress.Print(rcap::cli::Format(
            "%s %s: trajectory %d/%d, %lld iterations (%.0f/s), %lld nodes, %d particles, round %d, lead %.0f %% in "
            "goal, %d solved, ETA %s",
            s.name().c_str(), h.method.c_str(), done + 1, mine, static_cast<long long>(sp.iterations),
            sp.iterations / sp.elapsed_s, static_cast<long long>(sp.nodes), sp.particles, sp.round,
            100 * sp.lead_goal_fraction, solved,
            rcap::cli::ProgressLine::Eta(per_traj * (mine - done) - sp.elapsed_s).c_str()));
      };
      const double memory_before_mb = rcap::ResidentMemoryMb();
      const auto trajectory_t0 = std::chrono::steady_clock::now();
      writer.Append(rcap::ToStoredPlan(rcap::PlanTrajectory(s, req, k, report)));
      measures.push_back(rcap::RunMeasures{
          std::chrono::duration<double>(std::chrono::steady_clock::now() - trajectory_t0).count(),
          std::max(0.0, rcap::ResidentMemoryMb() - memory_before_mb)});
      const rcap::StoredPlan& p = writer.plans().back();
      solved += p.solved();
      std::string line = rcap::cli::Format("%s %s: trajectory %d/%d %s in %.1f s (%lld iterations, %lld nodes), %d solved",
                                           s.name().c_str(), h.method.c_str(), done + 1, mine,
                                           rcap::StatusName(p.status), p.metrics.wall_time_s,
                                           static_cast<long long>(p.metrics.iterations),
                                           static_cast<long long>(p.metrics.nodes), solved);
      if (p.solved()) {
        line += rcap::cli::Format("; plan %.1f s of motion", p.reference.duration_s());
        if (p.metrics.shorten.checks > 0) {
          const rcap::ShortenRecord& sh = p.metrics.shorten;
          line += rcap::cli::Format(" (searched %.1f s; %d of %d shortenings kept", sh.duration_before_s, sh.accepted,
                                    sh.checks);
          if (sh.guard.trials > 0) {
            line += rcap::cli::Format(sh.guard.reverted ? ", undone by the guard: %d/%d held-out against the searched %d/%d"
                                                  : ", guard %d/%d held-out against the searched %d/%d",
                                      sh.guard.shortened_successes, sh.guard.trials, sh.guard.searched_successes,
                                      sh.guard.trials);
          }
          line += ")";
        }
        if (p.metrics.solution_validation >= 0) {
          const rcap::ValidationRecord& v = p.metrics.validation[p.metrics.solution_validation];
          line += rcap::cli::Format("; validation %d/%d (candidate %d of %zu, %lld particles added)", v.successes,
                                    v.trials, p.metrics.solution_validation + 1, p.metrics.validation.size(),
                                    static_cast<long long>(p.metrics.particles_added));
          if (p.metrics.restarts > 0) {
            line += rcap::cli::Format(", restarted %lld time%s after a stall", static_cast<long long>(p.metrics.restarts),
                                      p.metrics.restarts == 1 ? "" : "s");
          }
        }
        if (p.estimate.trials > 0) {
          line += rcap::cli::Format("; robustness estimate %d/%d = %.1f %% (Wilson 95 %% [%.1f, %.1f] %%)",
                                    p.estimate.successes, p.estimate.trials, 100 * p.estimate.rate(),
                                    100 * p.estimate.lower, 100 * p.estimate.upper);
        }
        // The search's time is above; shortening and the estimate come after it.
        line += rcap::cli::Format("; %.1f s in all", measures.back().total_time_s);
      }
      progress.Print(line, /*force=*/true);
    }
    progress.Done();
    if (writer.next() < last) {
      std::printf("stopped after %lld of %d trajectories; continue with --resume (%s.tmp)\n",
                  static_cast<long long>(writer.next() - first), mine, out.c_str());
      return rcap::cli::kExitOk;
    }
    const std::vector<rcap::StoredPlan>& plans = writer.plans();
    // The log's text is made first, so a field it cannot hold fails before any output is written.
    std::string log_text;
    if (vm.count("benchmark-log")) {
      const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      log_text = rcap::FormatBenchmarkLog(rcap::PlanBenchmarkExperiment(h, plans, measures, start_date, total));
    }
    writer.Finish();
    if (vm.count("benchmark-log")) rcap::WriteFileAtomically(benchmark_log, log_text);
    if (shard.whole()) {
      std::printf("%d/%d trajectories solved%s; wrote %s%s\n", solved, trajectories,
                  resumed > 0 ? rcap::cli::Format(" (%d resumed from %s.tmp)", resumed, out.c_str()).c_str() : "",
                  out.c_str(), benchmark_log.empty() ? "" : (" and " + benchmark_log).c_str());
    } else {
      std::printf("%d/%d trajectories solved (shard %s: trajectories %lld to %lld of %d); wrote %s\n", solved, mine,
                  shard.Name().c_str(), static_cast<long long>(first), static_cast<long long>(last - 1), trajectories,
                  out.c_str());
      if (!benchmark_log.empty()) std::printf("wrote %s\n", benchmark_log.c_str());
    }
    return rcap::cli::kExitOk;
  }, mj_versionString());
}
