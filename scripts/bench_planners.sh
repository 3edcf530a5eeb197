#!/usr/bin/env bash
# Planner benchmark on a scenario: K seeds per (method, N), then the summary table (docs/PERFORMANCE.md).
# usage: scripts/bench_planners.sh [SCENARIO] [K] [BUDGET_S]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build/release}
SCENARIO=${1:-peg}
K=${2:-10}
BUDGET=${3:-30}
OUT=${OUT:-out/bench_planners}
mkdir -p "$OUT"
files=()
for cfg in "est 1" "best 5" "best 10" "mbest 5" "mbest 10"; do
  set -- $cfg
  f="$OUT/${SCENARIO}_$1_N$2.h5"
  echo "\$ $BUILD/planner/rcap-plan --scenario $SCENARIO --method $1 --particles $2 --trajectories $K --seed 1 --time-budget $BUDGET --out $f" >&2
  "$BUILD/planner/rcap-plan" --scenario "$SCENARIO" --method "$1" --particles "$2" --trajectories "$K" --seed 1 \
    --time-budget "$BUDGET" --out "$f" > /dev/null
  files+=("$f")
done
/usr/bin/python3 reports/plan_summary.py "${files[@]}"
