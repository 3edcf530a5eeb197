#!/usr/bin/env bash
# Planner benchmark on a scenario: K seeds per (method, N), then the summary table (docs/PERFORMANCE.md).
# usage: scripts/bench_planners.sh [SCENARIO] [K] [BUDGET_S]
#   CONFIGS="est 1;best 3;mbest 3" (method and N per configuration, ';'-separated; default: issue 3's set)
#   DRAW_SCALE=log-uniform (MB-EST's planning draws; default uniform)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build/release}
SCENARIO=${1:-peg}
K=${2:-10}
BUDGET=${3:-30}
OUT=${OUT:-out/bench_planners}
mkdir -p "$OUT"
files=()
IFS=';' read -r -a configs <<< "${CONFIGS:-est 1;best 5;best 10;mbest 5;mbest 10}"
for cfg in "${configs[@]}"; do
  set -- $cfg
  f="$OUT/${SCENARIO}_$1_N$2.h5"
  echo "\$ $BUILD/planner/rcap-plan --scenario $SCENARIO --method $1 --particles $2 --trajectories $K --seed 1 --time-budget $BUDGET --max-iterations 0${DRAW_SCALE:+ (mbest: --draw-scale $DRAW_SCALE)} --out $f" >&2
  extra=()
  [ "$1" = mbest ] && extra=(--draw-scale "${DRAW_SCALE:-uniform}")
  "$BUILD/planner/rcap-plan" --scenario "$SCENARIO" --method "$1" --particles "$2" --trajectories "$K" --seed 1 \
    --time-budget "$BUDGET" --max-iterations 0 "${extra[@]}" --out "$f" > /dev/null
  files+=("$f")
done
/usr/bin/python3 reports/plan_summary.py "${files[@]}"
