// rcap-evaluate: replay stored plans open loop under drawn model parameters, into HDF5.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <vector>

#include "evaluator/model_check.h"
#include "evaluator/replay.h"
#include "planner/base/hash.h"
#include "planner/base/cli.h"
#include "planner/base/execution.h"
#include "planner/base/progress.h"
#include "planner/base/utf8.h"
#include "planner/sim/model_source.h"

namespace po = boost::program_options;

int main(int argc, char** argv) {
  return rcap::cli::Run("rcap-evaluate", argc, argv, [&] {
    rcap::InstallMujocoHandlers();
    std::string plans_path, scenario_name, vary, out, conditions_path, shard_text, execution;
    std::int64_t executions = 0, block = 0, stop_after = 0;
    std::uint64_t seed = 0;
    int threads = 0;
    double settle = 0;
    bool resume = false, include_unsolved = false, allow_model_mismatch = false;
    po::options_description desc("Usage: rcap-evaluate --plans PLANS.h5 --out OUTCOMES.h5 [options]\nOptions");
    desc.add_options()("help,h", "show this help")("plans", po::value(&plans_path)->required(), "plans file (rcap-plan)")(
        "scenario", po::value(&scenario_name), "scenario (default: the one the plans were made for)")(
        "vary", po::value(&vary)->default_value("friction"),
        "parameters drawn per execution: friction | stiffness,damping | all | none (the grasp offset always varies)")(
        "executions", po::value(&executions)->default_value(4000), "executions M per plan (and condition)")(
        "conditions", po::value(&conditions_path),
        "named conditions CSV (condition,friction[,note]): M executions of every plan per condition, friction "
        "fixed to the condition's (e.g. data/conditions/peg_materials.csv; --vary then defaults to none)")(
        "seed", po::value(&seed)->default_value(1), "seed of the draw stream (same seed: same worlds for every plan)")(
        "settle-time", po::value(&settle), "hold after the plan before success is judged, s (default: goal.settle_time_s)")(
        "execution", po::value(&execution),
        "open-loop (every execution runs the whole plan) | goal-held (an execution holds once its part is in the "
        "goal: docs/PLANNING.md); default: as the plans file says they were planned")(
        "include-unsolved", po::bool_switch(&include_unsolved), "also replay plans that did not reach the goal")(
        "allow-model-mismatch", po::bool_switch(&allow_model_mismatch),
        "replay plans made on a different model (their file's model fingerprint differs from the scenario's); "
        "the outcomes record both fingerprints")(
        "threads", po::value(&threads)->default_value(0), "OpenMP threads (0: default)")(
        "block", po::value(&block)->default_value(1000), "executions per written (and resumable) block")(
        "resume", po::bool_switch(&resume), "continue an interrupted run from OUT.tmp")(
        "shard", po::value(&shard_text)->default_value("1/1"),
        "replay only shard I of N (1-based): a contiguous range of the (plan, execution) pairs; draws are keyed by "
        "execution index, so rcap-merge of all N shard files equals the unsharded run (docs/SCALE.md)")(
        "stop-after", po::value(&stop_after)->default_value(0), "stop after this many executions, leaving OUT.tmp (testing)")(
        "out", po::value(&out)->required(), "outcomes file (written to OUT.tmp, renamed when complete)");
    po::variables_map vm;
    if (!rcap::cli::ParseCommandLine(argc, argv, desc, &vm)) return rcap::cli::kExitOk;
    if (executions < 1 || executions > 1000000000) throw po::error("--executions must be in [1, 1e9]");
    if (block < 1 || block > 10000000) throw po::error("--block must be in [1, 1e7]");
    if (stop_after < 0) throw po::error("--stop-after must be >= 0");
    if (vm.count("settle-time")) rcap::cli::RequireInRange("--settle-time", settle, 0, 3600);
    if (vm.count("execution")) {
      try {
        rcap::ParseExecution(execution);
      } catch (const std::invalid_argument& e) {
        throw po::error(std::string("--execution ") + e.what());
      }
    }
    rcap::cli::RequireThreads(threads);
    rcap::cli::CheckOutputPath("--out", out, {{"--plans", plans_path}, {"--conditions", conditions_path}});
    rcap::Shard shard;
    try {
      shard = rcap::ParseShard(shard_text);
    } catch (const std::invalid_argument& e) {
      throw po::error(std::string("--shard: ") + e.what());
    }

    const rcap::PlanFile file = rcap::ReadPlanFile(plans_path);
    const rcap::Provenance& made = file.header.provenance;
    const bool explicit_scenario = vm.count("scenario") > 0;
    const std::string made_execution = file.header.execution;
    // As the plans were made to be executed, unless asked otherwise.
    const rcap::Scenario s =
        rcap::LoadScenario(explicit_scenario ? scenario_name : made.scenario,
                           rcap::ParseExecution(vm.count("execution") ? execution : made_execution));
    if (!explicit_scenario && s.config().ini_text != made.scenario_ini) {
      throw std::runtime_error(plans_path + ": the plans were made with a different version of scenario '" +
                               made.scenario + "' (its INI text differs); pass --scenario to evaluate anyway");
    }
    // Plans replayed on another model than they were made on would be judged on geometry they never
    // saw: refused before anything is written, unless asked for.
    const rcap::ModelSource model = rcap::ScenarioModelSource(s);
    const rcap::ModelCheck check = rcap::CheckPlansModel(plans_path, file.header, model);
    if (check.result == rcap::ModelCheck::Result::kDifferent) {
      if (!allow_model_mismatch) {
        throw std::runtime_error(check.message + "; re-run rcap-plan on this model, or pass --allow-model-mismatch to "
                                                 "replay the plans on it anyway");
      }
      std::fprintf(stderr, "rcap-evaluate: warning: %s; replaying them anyway (--allow-model-mismatch)\n",
                   check.message.c_str());
    } else if (check.result == rcap::ModelCheck::Result::kUnrecorded) {
      std::fprintf(stderr, "rcap-evaluate: warning: %s\n", check.message.c_str());
    }
    std::vector<rcap::StoredPlan> plans;
    for (const rcap::StoredPlan& p : file.plans) {
      if (p.solved() || include_unsolved) plans.push_back(p);
    }
    if (plans.empty()) {
      // An empty result is a result: pipelines go on and reports show "no solved plans".
      std::fprintf(stderr, "rcap-evaluate: warning: %s has no solved plans; writing an empty outcomes file "
                           "(see --include-unsolved)\n", plans_path.c_str());
    }

    rcap::EvaluationConfig config;
    config.executions_per_plan = executions;
    config.seed = seed;
    // With named conditions the friction is the condition's; --vary then defaults to none.
    if (!conditions_path.empty() && vm["vary"].defaulted()) vary = "none";
    config.vary = rcap::ParseVary(vary, s);
    if (!conditions_path.empty()) {
      config.conditions = rcap::ReadConditionsFile(conditions_path, s);
      if (config.vary.friction) {
        throw po::error("--conditions fixes the friction of each execution: pass --vary none (or stiffness,damping)");
      }
    }
    config.settle_time_s = vm.count("settle-time") ? settle : s.config().goal.settle_time_s;
    rcap::Evaluator evaluator(s, plans, config, threads);

    rcap::OutcomeFileHeader h;
    h.provenance.scenario = s.name();
    h.provenance.scenario_ini = s.config().ini_text;
    h.provenance.model = model;
    h.plans_file = plans_path;
    h.plans_hash = rcap::FileHash(plans_path);
    h.plans_model_fingerprint = made.model.fingerprint;
    h.method = file.header.method;
    h.particles = file.header.particles;
    h.seed = seed;
    h.vary = config.vary.Name();
    h.executions_per_plan = evaluator.draws_per_plan();
    if (!config.conditions.empty()) {
      h.conditions = rcap::FormatConditions(config.conditions);
      h.executions_per_condition = executions;
    }
    h.settle_time_s = config.settle_time_s;
    h.execution = rcap::ExecutionName(rcap::ExecutionOf(s.config().goal.hold));
    h.ends_at_insertion = rcap::EndsAtInsertion(s.config().goal) ? 1 : 0;
    // Goal-held both ways, but planned with executions that ended otherwise than they are replayed
    // (a scenario INI with another goal.end_when_held), or a plans file that does not say how they
    // ended (written before 2026-12-22): said, not refused.
    if (h.execution == file.header.execution && h.ends_at_insertion != file.header.ends_at_insertion) {
      const char* how = file.header.ends_at_insertion < 0
                            ? "does not record how its goal-held executions ended (a file written before 2026-12-22)"
                        : file.header.ends_at_insertion ? "was planned with goal-held executions that end at the confirmed insertion"
                                                        : "was planned with goal-held executions held to the plan's end";
      std::fprintf(stderr, "rcap-evaluate: warning: %s %s; replaying them with executions %s (goal.end_when_held = %s)\n",
                   plans_path.c_str(), how,
                   h.ends_at_insertion ? "that end at the confirmed insertion" : "held to the plan's end",
                   h.ends_at_insertion ? "true" : "false");
    }
    const auto [first, last] = rcap::ShardRange(evaluator.total(), shard);
    h.shard = shard;
    h.first_execution = first;
    h.executions_total = evaluator.total();
    h.total = last - first;
    for (int i = 0; i < argc; ++i) h.provenance.command_line += (i ? " " : "") + rcap::SanitizeUtf8(argv[i]);
    h.provenance.rcap_version = std::string(RCAP_VERSION) + " (" + RCAP_GIT_DESCRIBE + ")";
    h.provenance.mujoco_version = mj_versionString();
    h.intervals = rcap::EvaluationIntervals(s);

    rcap::OutcomeWriter writer(out, h, resume);
    if (!writer.damaged_tmp().empty()) {
      std::fprintf(stderr, "rcap-evaluate: warning: %s (interrupted while it was written); starting over, which "
                           "gives the same outcomes\n", writer.damaged_tmp().c_str());
    }
    rcap::cli::ProgressLine progress("rcap-evaluate");
    const auto t0 = std::chrono::steady_clock::now();
    // Row r of this file is execution first + r of the run (the whole run: first = 0).
    const std::int64_t start = writer.completed();
    const std::int64_t mine = h.total;
    std::int64_t successes = 0, steps = 0;
    std::vector<double> cycle_s;  // per successful execution of this run: its simulated time
    const double dt = s.model().opt.timestep;
    while (writer.completed() < mine) {
      const std::int64_t begin = writer.completed();
      std::int64_t end = std::min(mine, begin + block);
      if (stop_after > 0) end = std::min(end, start + stop_after);
      if (end <= begin) break;
      // A block is simulated in batches of a few executions per thread, so the progress line moves every
      // few seconds even when one execution takes seconds (long MB-EST plans); the rows and the file are
      // the same for any batch size (draws are keyed by execution index).
      std::vector<rcap::ExecutionOutcome> rows;
      const std::int64_t batch = 4 * std::max(1, evaluator.threads());
      for (std::int64_t b = begin; b < end; b += batch) {
        const std::vector<rcap::ExecutionOutcome> part = evaluator.Run(first + b, first + std::min(end, b + batch));
        for (const rcap::ExecutionOutcome& o : part) {
          successes += o.success;
          steps += o.steps;
          if (o.success) cycle_s.push_back(static_cast<double>(o.steps) * dt);
        }
        rows.insert(rows.end(), part.begin(), part.end());
        const std::int64_t done = begin + static_cast<std::int64_t>(rows.size());
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double rate = (done - start) / std::max(elapsed, 1e-9);
        progress.Print(rcap::cli::Format(
            "%s %s%s: %lld/%lld executions (%.1f/s), %.1f %% successful this run, ETA %s", s.name().c_str(),
            h.method.c_str(), shard.whole() ? "" : (" shard " + shard.Name()).c_str(), static_cast<long long>(done),
            static_cast<long long>(mine), rate, 100.0 * successes / std::max<std::int64_t>(1, done - start),
            rcap::cli::ProgressLine::Eta((mine - done) / rate).c_str()));
      }
      writer.Append(rows);
      if (stop_after > 0 && writer.completed() - start >= stop_after) break;
    }
    progress.Done();
    if (writer.completed() < mine) {
      std::printf("stopped after %lld of %lld executions; continue with --resume (%s.tmp)\n",
                  static_cast<long long>(writer.completed()), static_cast<long long>(mine), out.c_str());
      return rcap::cli::kExitOk;
    }
    writer.Finish();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (shard.whole()) {
      std::printf("%lld executions of %zu plans; wrote %s\n", static_cast<long long>(mine), plans.size(), out.c_str());
    } else {
      std::printf("%lld executions (shard %s: executions %lld to %lld of %lld, %zu plans); wrote %s\n",
                  static_cast<long long>(mine), shard.Name().c_str(), static_cast<long long>(first),
                  static_cast<long long>(last - 1), static_cast<long long>(evaluator.total()), plans.size(), out.c_str());
    }
    if (writer.completed() > start) {
      std::fprintf(stderr, "rcap-evaluate: %lld executions, %lld simulated steps in %.1f s: %.1f executions/s, "
                           "%.0f steps/s on %d threads\n",
                   static_cast<long long>(writer.completed() - start), static_cast<long long>(steps), seconds,
                   (writer.completed() - start) / std::max(seconds, 1e-9), steps / std::max(seconds, 1e-9),
                   evaluator.threads());
    }
    if (!cycle_s.empty()) {
      // What a cell spends per successful execution: a goal-held one ends at its confirmed insertion
      // (goal.end_when_held), an open-loop one runs the whole plan and its settle hold.
      auto quantile = [&](double q) {
        const std::size_t k = std::min(cycle_s.size() - 1, static_cast<std::size_t>(q * (cycle_s.size() - 1) + 0.5));
        std::nth_element(cycle_s.begin(), cycle_s.begin() + static_cast<std::ptrdiff_t>(k), cycle_s.end());
        return cycle_s[k];
      };
      const double median = quantile(0.5), p90 = quantile(0.9);
      std::printf("cycle time of this run's %zu successful executions (until each ended: %s): median %.1f s, 90th percentile "
                  "%.1f s\n",
                  cycle_s.size(),
                  rcap::EndsAtInsertion(s.config().goal) ? "at the confirmed insertion"
                                                                         : "the whole plan and its settle hold",
                  median, p90);
    }
    return rcap::cli::kExitOk;
  }, mj_versionString());
}
