# Scheduled robustness benchmark (make robustness-benchmark, .github/workflows/robustness.yml):
# PEG, three methods, iteration budgets instead of wall time so the plans do not depend on the
# machine's speed, and enough executions for the regression gate (rcap-stats gate) to see a drop.
# A few minutes on 2 cores. The gate's baseline is data/baselines/benchmark_peg.csv.
SCENARIO := peg
TRAJECTORIES := 6
PARTICLES := 5
TIME_BUDGET_S := 0
MAX_ITERATIONS := 3000
EXECUTIONS := 300
VARY := friction
BINS := 16
BOOTSTRAP := 500
SEED := 1
# N = 5 belief planners: log-uniform MB-EST draws, as in the demo (pipelines/presets/demo.mk).
MBEST_DRAW_SCALE := log-uniform
# 20 shortening candidates per plan, peg.ini's since 2026-12-24 (given here so that the baseline's
# plans stay the same whatever the INI says).
PLAN_FLAGS := --shorten 20
CONDITIONS := data/conditions/peg_materials.csv
CONDITION_EXECUTIONS := 10
# On Slurm (SCHEDULER=slurm, docs/SCALE.md): shards per stage and minutes per task, sized from the
# measured costs (an MB-EST plan takes up to about 5 min on 2 cores; replays of long MB-EST plans
# about 10 executions/s).
PLAN_SHARDS := 6
EVAL_SHARDS := 2
RCAP_SLURM_TIME := 20
