# Smoke scale: about a minute, for CI. Smaller validation, estimate and shortening than the
# scenario's, so every method solves and replays within deterministic iteration budgets.
SCENARIO := peg
TRAJECTORIES := 2
PARTICLES := 3
TIME_BUDGET_S := 0
MAX_ITERATIONS := 4000
ROUNDS := 1
PLAN_FLAGS := --validation 8 --estimate 20 --shorten 8
EXECUTIONS := 40
VARY := friction
BINS := 8
BOOTSTRAP := 100
SEED := 1
ABLATION_PARTICLES := 1
ABLATION_TRAJECTORIES := 1
CONDITIONS := data/conditions/peg_materials.csv
CONDITION_EXECUTIONS := 3
# The report's execution videos at 2 frames per second (the default, 8, took about 40 s of the smoke
# report's rendering); the filmstrips still show 6 frames of each execution.
RENDER_FPS := 2
# On Slurm (SCHEDULER=slurm, docs/SCALE.md): shards per stage and minutes per task, sized from the
# measured costs (an MB-EST plan takes up to about 5 min on 2 cores; replays of long MB-EST plans
# about 10 executions/s).
PLAN_SHARDS := 2
EVAL_SHARDS := 2
RCAP_SLURM_TIME := 10
