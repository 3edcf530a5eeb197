# Robustness study (docs/ROBUSTNESS.md): 10 plans per method with N = 10 for the belief planners,
# 1000 replays per plan over the whole evaluation range, on a seed drawn at random (never used while
# tuning). Iteration budgets: the same plans on every machine. About 1–2 hours per benchmark on 2 cores (PEG: 1 h 56 min on a shared VM, 2026-12-16).
SCENARIO ?= peg
TRAJECTORIES := 10
PARTICLES := 10
TIME_BUDGET_S := 0
MAX_ITERATIONS := 6000
EXECUTIONS := 1000
VARY := friction
BINS := 24
BOOTSTRAP := 1000
SEED := 273586428
CONDITIONS := data/conditions/peg_materials.csv
CONDITION_EXECUTIONS := 10
# On Slurm (SCHEDULER=slurm, docs/SCALE.md): shards per stage and minutes per task, sized from the
# measured costs (an MB-EST plan takes up to about 5 min on 2 cores; replays of long MB-EST plans
# about 10 executions/s).
PLAN_SHARDS := 10
EVAL_SHARDS := 4
RCAP_SLURM_TIME := 30
