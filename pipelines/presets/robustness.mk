# Robustness study (docs/ROBUSTNESS.md): 10 plans per method with the scenario's N for the belief
# planners (belief.particles: PEG, GEAR and PUZZLE 20, ELASTIC 10), 1000 replays per plan over the
# whole evaluation range, on a seed drawn at random (never used while tuning; 1795826931, drawn
# 2026-12-18 when PEG's defaults became the goal-held configuration; the N = 10 open-loop study of
# docs/ROBUSTNESS.md used 273586428). Iteration budgets, so the same plans on every machine: each
# scenario's own (its INI's [budget], as rcap-plan without flags: 6000 iterations, PUZZLE 10000 since
# 2026-12-25; before, this preset set 6000 for all). PEG on 2 cores (2026-12-24, peg.ini with 20
# shortening candidates): an MB-EST plan takes a median of 93 s in all, its 10000 replays about 6 min
# (about 30 executions/s: an execution ends at the confirmed insertion); the whole study has not been
# timed since (the open-loop N = 10 study took 1 h 56 min on a shared VM, 2026-12-16; with 60
# candidates MB-EST plans took about 4 min each).
SCENARIO ?= peg
TRAJECTORIES := 10
PARTICLES :=
TIME_BUDGET_S := 0
MAX_ITERATIONS :=
EXECUTIONS := 1000
VARY := friction
BINS := 24
BOOTSTRAP := 1000
SEED := 1795826931
CONDITIONS := data/conditions/peg_materials.csv
CONDITION_EXECUTIONS := 10
# On Slurm (SCHEDULER=slurm, docs/SCALE.md): shards per stage and minutes per task, sized from the
# measured costs (an MB-EST plan takes up to about 5 min on 2 cores; replays of long MB-EST plans
# about 10 executions/s).
PLAN_SHARDS := 10
EVAL_SHARDS := 4
RCAP_SLURM_TIME := 30
