# Smoke scale on ELASTIC for CI (CTest pipeline.smoke_heatmap): EST and MB-EST, replays varying the
# wire's stiffness and damping, success curve over stiffness and the stiffness x damping heat map.
SCENARIO := elastic
METHODS := est mbest
TRAJECTORIES := 2
PARTICLES := 3
TIME_BUDGET_S := 0
MAX_ITERATIONS := 600
MBEST_DRAW_SCALE := log-uniform
EXECUTIONS := 40
VARY := stiffness,damping
CURVE_PARAM := stiffness
BINS := 6
BOOTSTRAP := 100
SEED := 1
HEATMAP := stiffness damping
HEATMAP_BINS := 4
