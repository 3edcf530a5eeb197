# Demo scale (make demo): PEG, three methods, a report in a few minutes on 2 cores.
# MB-EST draws its planning particles log-uniformly: uniform draws on [1/16, 4] make most particles
# high-friction, and those rarely solve on PEG's sharp rim (docs/PLANNING.md).
SCENARIO := peg
TRAJECTORIES := 4
PARTICLES := 3
TIME_BUDGET_S := 30
MAX_ITERATIONS := 0
MBEST_DRAW_SCALE := log-uniform
EXECUTIONS := 200
VARY := friction
BINS := 12
BOOTSTRAP := 500
SEED := 1
# Fig. 8 ablation: MB-EST with 1 and 5 particles next to the main N = 3 (2 plans each).
ABLATION_PARTICLES := 1 5
ABLATION_TRAJECTORIES := 2
# Table I: the four named PEG materials, 8 executions per plan and material.
CONDITIONS := data/conditions/peg_materials.csv
CONDITION_EXECUTIONS := 8
