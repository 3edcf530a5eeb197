# Paper scale: 50 plans per method, 4000 replays each (the paper's Section VI). Hours on 2 cores;
# iteration budgets, so the study is the same on every machine.
SCENARIO := peg
TRAJECTORIES := 50
PARTICLES := 10
TIME_BUDGET_S := 0
MAX_ITERATIONS := 10000
EXECUTIONS := 4000
VARY := friction
BINS := 200
BOOTSTRAP := 1000
SEED := 1
# Fig. 8 ablation: MB-EST with N = 1, 3, 5 next to the main N = 10.
ABLATION_PARTICLES := 1 3 5
ABLATION_TRAJECTORIES := 50
# Table I: every plan runs each material once, 50 executions per material and method (the paper's
# robot ran 30).
CONDITIONS := data/conditions/peg_materials.csv
CONDITION_EXECUTIONS := 1
# On Slurm (SCHEDULER=slurm, docs/SCALE.md): shards per stage and minutes per task, sized from the
# measured costs (an MB-EST plan takes up to about 5 min on 2 cores; replays of long MB-EST plans
# about 10 executions/s).
PLAN_SHARDS := 50
EVAL_SHARDS := 40
RCAP_SLURM_TIME := 30
