# Demo scale (make demo): PEG, three methods, a report in about ten minutes on 2 cores. Iteration
# budgets, not wall time, so the numbers are the same on every machine whatever its load. B-EST and
# MB-EST plan with the same N and peg.ini's goal-held execution, validation (uniform, up to 8 rounds)
# and augmentation; MB-EST's particles also cover friction, drawn log-uniformly here (peg.ini's
# belief is uniform, for its N = 20; at N = 5 log-uniform particles solved 4/4 open-loop demo plans
# against 2/4, see docs/ROBUSTNESS.md).
SCENARIO := peg
TRAJECTORIES := 4
PARTICLES := 5
TIME_BUDGET_S := 0
MAX_ITERATIONS := 3000
EXECUTIONS := 200
VARY := friction
BINS := 12
BOOTSTRAP := 500
SEED := 1
MBEST_DRAW_SCALE := log-uniform
# No shortening pass (peg.ini's 20 candidates, 60 before 2026-12-24, and 100-draw guard): the demo shows the headline, and
# the pass with its guard took it from 9.0 to 12.4 min (20 candidates, 30 guard draws) or 14.4 min
# (guard 100). Without it the same searches gave MB-EST 91.5 %, B-EST 67.2 %, EST 18.2 % in 9 min;
# plans are longer (MB-EST median 122 s of motion). The robustness and benchmark presets keep the
# pass (docs/ROBUSTNESS.md, "The demo").
PLAN_FLAGS := --shorten 0
# Fig. 8 ablation: MB-EST with 1 and 3 particles next to the main N = 5 (2 plans each).
ABLATION_PARTICLES := 1 3
ABLATION_TRAJECTORIES := 2
# Table I: the four named PEG materials, 16 executions per plan and material.
CONDITIONS := data/conditions/peg_materials.csv
CONDITION_EXECUTIONS := 16
# On Slurm (SCHEDULER=slurm, docs/SCALE.md): shards per stage and minutes per task, sized from the
# measured costs (an MB-EST plan takes up to about 5 min on 2 cores; replays of long MB-EST plans
# about 10 executions/s).
PLAN_SHARDS := 4
EVAL_SHARDS := 2
RCAP_SLURM_TIME := 20
