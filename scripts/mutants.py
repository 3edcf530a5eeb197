#!/usr/bin/env python3
"""Mutation check (make mutants, docs/TESTING.md): builds deliberately broken variants of rcap in a
scratch copy of the committed tree, runs the tests meant to catch each, and reports which mutants
survived. Every mutant must be killed; add one with each feature whose tests claim to guard it.

  scripts/mutants.sh [--work DIR] [--keep] [--only NAME...]

Exit 0: every mutant killed; 3: a mutant survived; 2: a mutant did not apply or did not build
(the list is out of date with the source); 1: set-up failed.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time

# name, file, exact text, replacement, build targets, ctest -R regex, what it breaks
MUTANTS = [
    ("evaluator-simulates-nominal", "evaluator/replay.cc",
     "    const PropagationResult r = workers_[thread]->Simulate(Particle{b0, params}, references_[plan]);",
     "    ModelParams nominal = params;\n    nominal.friction = scenario_.config().friction.nominal;\n"
     "    const PropagationResult r = workers_[thread]->Simulate(Particle{b0, nominal}, references_[plan]);",
     ["rcap_evaluator_tests"], r"ReplayTest\.",
     "records the drawn friction but simulates the nominal one"),
    ("settle-hold-dropped", "evaluator/replay.cc",
     "references_.push_back(ExecutedReference(p, config.settle_time_s));",
     "references_.push_back(ExecutedReference(p, 0.0));",
     ["rcap_evaluator_tests"], r"ReplayTest\.",
     "replays without the settle hold"),
    ("gate-never-fails", "stats/gate.cc",
     "row.regressed = f.p_less < alpha;", "row.regressed = false;",
     ["rcap_stats_tests"], r"GateTest\.",
     "the regression gate passes every drop"),
    ("fisher-sides-swapped", "stats/fisher.cc",
     "  r.p_less = std::exp(ln_p(log_less));\n  r.p_greater = std::exp(ln_p(log_greater));",
     "  r.p_less = std::exp(ln_p(log_greater));\n  r.p_greater = std::exp(ln_p(log_less));",
     ["rcap_stats_tests"], r"FisherTest\.",
     "one-sided Fisher answers the other alternative"),
    ("belief-of-one-particle", "planner/est/assembly.cc",
     "  return DesignPlanningParams(s, req.particles.value_or(s.config().belief.particles), req.seed, MethodUncertainty(req.method),\n"
     "                              req.scale.value_or(DrawScale::kUniform), 2 * k, req.design.value_or(Design::kRandom));",
     "  const int n = req.particles.value_or(s.config().belief.particles);\n"
     "  return std::vector<ModelParams>(static_cast<std::size_t>(n),\n"
     "      DesignPlanningParams(s, n, req.seed, MethodUncertainty(req.method),\n"
     "                           req.scale.value_or(DrawScale::kUniform), 2 * k, req.design.value_or(Design::kRandom))[0]);",
     ["rcap_evaluator_tests", "rcap_planner_tests"], r"RobustPlanningTest\.|RobustnessTest\.",
     "belief planners plan for copies of their first particle"),
    ("shorten-guard-never-undoes", "planner/est/assembly.cc",
     "  if (g.shortened_successes < g.searched_successes) {", "  if (false) {",
     ["rcap_planner_tests"], r"RobustnessTest\.TheShorteningGuard",
     "a shortened plan that fails more held-out draws than the searched one stands"),
    ("guard-keeps-pass-count", "planner/est/assembly.cc",
     "    record->check_successes_after = record->check_successes_before;\n", "",
     ["rcap_planner_tests"], r"RobustnessTest\.TheShorteningGuard",
     "an undone shortening pass still records its last candidate's check successes"),
    ("shorten-order-by-index", "planner/est/shorten.cc",
     "    if (!reorder_) return;\n", "    return;\n",
     ["rcap_planner_tests"], r"RobustnessTest\.Shortening",
     "the shortening pass runs its particles in index order, however often they sank candidates"),
    ("held-never-ends", "planner/sim/particles.cc",
     "if (was_holding && end_steps > 0 && ++ctrl.held_steps >= end_steps) {",
     "if (was_holding && false) {",
     ["rcap_sim_tests"], r"ParticlesTest\.",
     "a goal-held execution is simulated to the plan's end (goal.end_when_held ignored)"),
    ("held-ends-outside-goal", "planner/sim/particles.cc",
     "      if (scenario_.GoalDistance(*d) < threshold) {\n        ctrl.ended = true;",
     "      if (true) {\n        ctrl.ended = true;",
     ["rcap_sim_tests"], r"ParticlesTest\.|PegPhysicsTest\.",
     "a goal-held execution ends after the settle time even with its part lifted out of the goal"),
    ("resume-ignores-how-executions-end", "planner/io/outcome_file.cc",
     '    same(old.ends_at_insertion == h.ends_at_insertion, "execution_ends_at_insertion");\n', "",
     ["rcap_formats_tests"], r"OutcomeFileTest\.",
     "an outcomes run resumes a .tmp whose goal-held executions ended otherwise (held to the end)"),
    ("plans-say-held-to-the-end", "planner/apps/rcap_plan.cc",
     "    h.ends_at_insertion = rcap::EndsAtInsertion(s.config().goal) ? 1 : 0;",
     "    h.ends_at_insertion = 0;",
     ["rcap-plan"], r"MergeTest\.",
     "a plans file of executions that end at the insertion records them as held to the plan's end"),
    ("render-ignores-how-rows-were-replayed", "render/apps/rcap_render.cc",
     "rcap::ParseExecution(replayed ? replayed->execution : file.header.execution);",
     "rcap::ParseExecution(file.header.execution);",
     ["rcap-render"], r"RenderCliTest\.",
     "rcap-render --outcomes re-creates a row replayed open loop (rcap-evaluate --execution) goal-held"),
    ("render-plans-as-the-ini-says", "render/apps/rcap_render.cc",
     "rcap::ParseExecution(replayed ? replayed->execution : file.header.execution);",
     "rcap::ParseExecution(replayed ? replayed->execution : std::string(\"goal-held\"));",
     ["rcap-render"], r"RenderCliTest\.",
     "rcap-render --plans renders an open-loop plan goal-held (peg.ini's mode), not as it was made"),
    ("render-ignores-how-executions-ended", "render/apps/rcap_render.cc",
     "  if (replayed && replayed->ends_at_insertion >= 0 && replayed->ends_at_insertion != ends) {",
     "  if (ends < 0 && replayed && replayed->ends_at_insertion != ends) {",
     ["rcap-render"], r"RenderCliTest\.",
     "rcap-render --outcomes accepts a --scenario whose goal-held executions end otherwise than the rows'"),
    ("render-silent-on-unrecorded-endings", "render/apps/rcap_render.cc",
     "  if (replayed && replayed->ends_at_insertion < 0) {  // goal-held outcomes written before 2026-12-22",
     "  if (replayed && replayed->ends_at_insertion < -1) {  // goal-held outcomes written before 2026-12-22",
     ["rcap-render"], r"RenderCliTest\.",
     "rcap-render --outcomes says nothing when the rows' file does not record how its goal-held executions ended"),
    ("paired-bootstrap-unpaired", "stats/bootstrap.cc",
     "      kb += b[k].successes;\n      tb += b[k].trials;",
     "      kb += b[std::min(b.size() - 1, static_cast<std::size_t>(n * rng.Uniform01(r, a.size() + j)))].successes;\n"
     "      tb += b[std::min(b.size() - 1, static_cast<std::size_t>(n * rng.Uniform01(r, a.size() + j)))].trials;",
     ["rcap_stats_tests", "rcap-stats"], r"BootstrapTest\.|StatsCliTest\.",
     "the paired bootstrap resamples B's plans independently of A's"),
    ("paired-draws-unchecked", "stats/apps/rcap_stats.cc",
     "  if (paired) RequireSameDraws(inputs[0], tables[0], inputs[1], tables[1]);",
     "  if (false) RequireSameDraws(inputs[0], tables[0], inputs[1], tables[1]);",
     ["rcap-stats"], r"StatsCliTest\.",
     "rcap-stats difference --paired pairs runs that were not replayed on the same draws"),
    ("model-param-row-misnamed", "planner/base/model_params.h",
     '    {"friction", &ModelParams::friction},',
     '    {"friction", &ModelParams::offset_x_m},',
     ["rcap_base_tests"], r"ModelParamsTest\.",
     "the field table stores offset_x_m under 'friction' (writer and reader agree, so round trips pass)"),
    ("budget-default-ignored", "planner/est/assembly.cc",
     "  b.max_iterations = max_iterations.value_or(scenario_budget.max_iterations);",
     "  b.max_iterations = max_iterations.value_or(3000);",
     ["rcap_planner_tests", "rcap_formats_tests", "rcap-plan"],
     r"RobustnessTest\.AnUnsetBudget|RobustnessTest\.ResolveBudget|RcapPlanTest\.TheBudget",
     "rcap-plan's default iteration budget ignores the scenario's budget.max_iterations"),
    ("budget-time-overrides-both", "planner/est/assembly.cc",
     "  b.max_iterations = max_iterations.value_or(scenario_budget.max_iterations);",
     "  b.max_iterations = max_iterations.value_or(time_s ? 0 : scenario_budget.max_iterations);",
     ["rcap_planner_tests"], r"RobustnessTest\.",
     "a given wall-time budget also drops the scenario's iteration budget (each option must override its own key only)"),
    ("restart-keeps-the-tree", "planner/est/planner.cc",
     "      nodes_.resize(1);",
     "      nodes_.resize(nodes_.size());",
     ["rcap_planner_tests"], r"PlannerTest\.StalledSearch",
     "a stalled search's restart keeps its tree instead of growing a new one from the root"),
    ("restart-after-not-read", "planner/est/assembly.cc",
     "  config.restart_after = s.config().validation.restart_after;",
     "  config.restart_after = 0;",
     ["rcap_planner_tests"], r"RobustnessTest\.TheSearchConfig",
     "the scenario's validation.restart_after never reaches the search"),
    ("plan-duration-unchecked", "planner/est/planner.cc",
     "    if (config_.max_plan_duration_s > 0.0 &&",
     "    if (false && config_.max_plan_duration_s > 0.0 &&",
     ["rcap_planner_tests"], r"PlannerTest\.MaxPlanDuration",
     "validity.max_plan_duration_s never limits the search's plans"),
    ("plan-duration-simulates-rejected", "planner/est/planner.cc",
     "      ++m.rejected[static_cast<int>(Rejection::kTooLong)];",
     "      (void)propagator_->Propagate(nodes_[from], u);\n      ++m.rejected[static_cast<int>(Rejection::kTooLong)];",
     ["rcap_planner_tests"], r"PlannerTest\.MaxPlanDuration",
     "a control turned down as too long is simulated before it is turned down"),
    ("plan-duration-not-read", "planner/est/assembly.cc",
     "  config.max_plan_duration_s = s.config().validity.max_plan_duration_s;",
     "  config.max_plan_duration_s = 0.0;",
     ["rcap_planner_tests"], r"RobustnessTest\.TheSearchConfig",
     "the scenario's validity.max_plan_duration_s never reaches the search"),
    ("novel-pick-ignored", "planner/est/assembly.cc",
     "  if (pick != CounterexamplePick::kNearest) {",
     "  if (pick == CounterexamplePick::kMixed) {",
     ["rcap_planner_tests"], r"RobustnessTest\.EstimateAndValidation",
     "validation.pick = novel still adds the nearest failing particles"),
    ("farthest-first-forgets-chosen", "planner/sim/belief.cc",
     "      nearest[i] = std::min(nearest[i], dist2(cand[i], cand[static_cast<std::size_t>(best)]));",
     "      (void)dist2;",
     ["rcap_sim_tests"], r"BeliefTest\.FarthestFirst",
     "farthest-first ranks by the distance to the belief only, so two novel particles can be neighbours"),
    ("mixed-pick-is-novel", "planner/est/assembly.cc",
     "                                                    : NearestAndNovelAlternating(scenario_, uncertainty, belief, nearest)) {",
     "                                                    : FarthestFirst(scenario_, uncertainty, belief, nearest)) {",
     ["rcap_planner_tests"], r"RobustnessTest\.EstimateAndValidation",
     "validation.pick = mixed adds the novel order, never the nearest first"),
    ("alternating-forgets-taken", "planner/sim/belief.cc",
     "    covered.push_back(candidates[static_cast<std::size_t>(next)]);\n",
     "",
     ["rcap_sim_tests"], r"BeliefTest\.NearestAndNovel",
     "the alternating order's novel picks ignore the particles taken before them"),
    ("paired-draws-skip-stiffness", "stats/apps/rcap_stats.cc",
     "      if (x.params.*f.member != y.params.*f.member) fail(",
     "      if (f.member != &rcap::ModelParams::stiffness_Nm_per_rad && x.params.*f.member != y.params.*f.member) fail(",
     ["rcap-stats"], r"StatsCliTest\.",
     "rcap-stats difference --paired does not compare the draws' stiffness"),
    ("mixed-scale-misweighted", "planner/sim/belief.cc",
     "  auto cdf = [&](double x) { return 0.5 * (x - lo) / (hi - lo) + 0.5 * std::log(x / lo) / log_span; };",
     "  auto cdf = [&](double x) { return 0.3 * (x - lo) / (hi - lo) + 0.7 * std::log(x / lo) / log_span; };",
     ["rcap_sim_tests"], r"BeliefTest\.",
     "the mixed draw scale weights its log-uniform half 0.7 instead of 0.5"),
    ("plan-close-unchecked", "planner/io/plan_file.cc",
     "    file_->CloseFile();\n", "",
     ["rcap_reliability_tests"], r"FaultsTest\.",
     "a plans file is renamed into place without a checked close (a full disk leaves a corrupt file)"),
    ("output-may-be-input", "planner/base/cli.h",
     "    if (same) throw po::error(", "    if (same && false) throw po::error(",
     ["rcap_reliability_tests"], r"BadInputTest\.",
     "an output path that is one of the inputs is accepted (the input is overwritten)"),
    ("benchmark-log-motions-are-states", "planner/io/plan_benchmark.cc",
     "integer(m.nodes > 0 ? m.nodes - 1 : 0)", "integer(m.nodes)",
     ["rcap_formats_tests"], r"RcapPlanBenchmarkLogTest\.",
     "the OMPL benchmark log counts a tree's motions as its states"),
    ("ompl-validity-ignores-bounds", "ompl_bridge/est_bridge.cc",
     "return Reason(state) == Rejection::kNone; }", "return !codec_->IkFailure(state); }",
     ["rcap_ompl_bridge_tests"], r"OmplBridgeTest\.",
     "the OMPL adapter's validity checker ignores rcap's torque, penetration, force and stability bounds"),
    ("fisher-tail-cut-short", "stats/fisher.cc",
     "constexpr double kNegligibleLog = 700.0;", "constexpr double kNegligibleLog = 3.0;",
     ["rcap_stats_tests"], r"FisherTest\.",
     "Fisher's tail sums stop while their terms still matter"),
    ("grasp-offset-ignored", "planner/sim/scenario.cc",
     "part_body_pos_[0] + theta.offset_x_m;", "part_body_pos_[0];",
     ["rcap_sim_tests"], r"PegPhysicsTest\.|ParticlesTest\.|BeliefTest\.",
     "the grasp offset is never applied to the part"),
    ("model-mismatch-accepted", "evaluator/model_check.cc",
     "  if (made.fingerprint == current.fingerprint) return out;\n", "  return out;\n",
     ["rcap_evaluator_tests"], r"EvaluateCliTest\.PlansMadeOnAnotherModel",
     "plans made on another model are replayed without a word"),
    ("fingerprint-of-sizes-only", "planner/sim/model_source.cc",
     "HexDigest(Fnv1a64(buffer.data(), buffer.size()))", "HexDigest(Fnv1a64(buffer.data(), 64))",
     ["rcap_sim_tests"], r"ModelSourceTest\.",
     "the model fingerprint hashes the model's sizes, not its numbers"),
    ("stats-rebuild-ignored", "pipelines/study.mk",
     "STATS_BIN := $(wildcard $(BIN)/stats/rcap-stats)", "STATS_BIN :=",
     ["rcap-stats"], r"pipeline\.dependencies",
     "a rebuilt rcap-stats leaves the study's statistics and report as they were"),
    ("budget-flag-always", "pipelines/study.mk",
     "$(if $(MAX_ITERATIONS),--max-iterations $(MAX_ITERATIONS))", "--max-iterations $(MAX_ITERATIONS)",
     ["rcap-stats"], r"pipeline\.dependencies",
     "an empty MAX_ITERATIONS still passes --max-iterations, so the scenario's [budget] never holds"),
    ("robustness-preset-fixed-budget", "pipelines/presets/robustness.mk",
     "MAX_ITERATIONS :=\n", "MAX_ITERATIONS := 6000\n",
     ["rcap-stats"], r"pipeline\.dependencies",
     "the robustness preset plans every scenario with 6000 iterations, not its INI's budget"),
    ("cycle-without-hold", "reports/report.py",
     "        cycle = first + settle_s\n",
     "        cycle = first\n",
     ["rcap-plan", "rcap-merge", "rcap-evaluate", "rcap-stats", "rcap-render"], r"pipeline\.smoke_report$",
     "the report's success-within-a-cycle-time table ends a success at its first time in the goal, without the hold"),
]


def run(cmd, cwd, log, env=None):
    with open(log, "a") as out:
        out.write("$ " + " ".join(cmd) + "\n")
        out.flush()
        return subprocess.call(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT, env=env)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--work", help="scratch directory (default: a new temporary one)")
    ap.add_argument("--keep", action="store_true", help="keep the scratch directory")
    ap.add_argument("--only", nargs="+", help="run only these mutants")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    args = ap.parse_args()
    source = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    names = [m[0] for m in MUTANTS]
    for n in args.only or []:
        if n not in names:
            sys.exit(f"mutants: unknown mutant '{n}' (known: {', '.join(names)})")
    work = args.work or tempfile.mkdtemp(prefix="rcap-mutants-")
    tree = os.path.join(work, "tree")
    log = os.path.join(work, "mutants.log")
    if os.path.exists(tree):
        shutil.rmtree(tree)
    # The committed tree (HEAD), so the mutants apply to what the tests were written against.
    archive = subprocess.run(["git", "-C", source, "archive", "HEAD"], check=True, capture_output=True).stdout
    os.makedirs(tree)
    subprocess.run(["tar", "-x", "-C", tree], input=archive, check=True)
    build = os.path.join(tree, "build", "release")
    env = dict(os.environ, RCAP_DATA_DIR=os.path.join(tree, "data"), OMP_NUM_THREADS="2")
    print(f"mutants: scratch tree {tree}, log {log}", file=sys.stderr)
    if run(["cmake", "--preset", "release"], tree, log) != 0:
        sys.exit(f"mutants: configure failed (see {log})")
    targets = sorted({t for m in MUTANTS for t in m[4]})
    t0 = time.time()
    if run(["cmake", "--build", build, "-j", str(args.jobs), "--target"] + targets, tree, log) != 0:
        sys.exit(f"mutants: the unmutated build failed (see {log})")
    # The unmutated tree must pass every selected test, or a kill means nothing.
    for m in MUTANTS:
        if args.only and m[0] not in args.only:
            continue
        if run(["ctest", "-R", m[5], "-j", str(args.jobs)], build, log, env) != 0:
            sys.exit(f"mutants: the unmutated tree fails '{m[5]}' (see {log})")
    print(f"mutants: baseline built and passing in {time.time() - t0:.0f} s", file=sys.stderr)
    results = []
    for name, path, old, new, tgts, regex, what in MUTANTS:
        if args.only and name not in args.only:
            continue
        file = os.path.join(tree, path)
        original = open(file).read()
        if original.count(old) != 1:
            results.append((name, "NOT APPLIED", what))
            continue
        open(file, "w").write(original.replace(old, new))
        t = time.time()
        if run(["cmake", "--build", build, "-j", str(args.jobs), "--target"] + tgts, tree, log) != 0:
            verdict = "DID NOT BUILD"
        else:
            verdict = "killed" if run(["ctest", "-R", regex, "-j", str(args.jobs)], build, log, env) != 0 else "SURVIVED"
        open(file, "w").write(original)
        results.append((name, verdict, what))
        print(f"mutants: {name}: {verdict} ({time.time() - t:.0f} s)", file=sys.stderr)
    # Rebuild the restored tree so a kept scratch tree is usable.
    run(["cmake", "--build", build, "-j", str(args.jobs), "--target"] + targets, tree, log)
    width = max(len(r[0]) for r in results)
    for name, verdict, what in results:
        print(f"{name:<{width}}  {verdict:<13}  {what}")
    killed = sum(r[1] == "killed" for r in results)
    print(f"{killed}/{len(results)} mutants killed")
    if not args.keep and not args.work:
        shutil.rmtree(work)
    if any(r[1] in ("NOT APPLIED", "DID NOT BUILD") for r in results):
        return 2
    return 0 if killed == len(results) else 3


if __name__ == "__main__":
    sys.exit(main())
