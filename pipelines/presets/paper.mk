# Paper scale: 50 plans per method, 4000 replays each (the paper's Section VI). Hours on 2 cores.
SCENARIO := peg
TRAJECTORIES := 50
PARTICLES := 10
TIME_BUDGET_S := 300
MAX_ITERATIONS := 0
MBEST_DRAW_SCALE := uniform
EXECUTIONS := 4000
VARY := friction
BINS := 200
BOOTSTRAP := 1000
SEED := 1
