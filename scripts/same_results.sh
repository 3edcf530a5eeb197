#!/usr/bin/env bash
# Checks that two builds give the same results: plans and outcomes files on fixed seeds and
# iteration budgets, compared dataset by dataset (reports/h5_compare.py; wall times and provenance
# excepted). For restructuring commits, which must change no result.
#   scripts/same_results.sh OLD_BUILD_DIR NEW_BUILD_DIR [WORK_DIR]
# e.g. git worktree add /tmp/old HEAD~1 && (cd /tmp/old && cmake --preset release && cmake --build build/release)
#      scripts/same_results.sh /tmp/old/build/release build/release
set -euo pipefail
old=${1:?old build dir} new=${2:?new build dir} work=${3:-$(mktemp -d)}
here=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$work"
run() {  # run BUILD TAG
  local b=$1 tag=$2 d="$work/$2"
  mkdir -p "$d"
  for m in est best mbest; do
    "$b/planner/rcap-plan" --scenario peg --method $m --particles 3 --trajectories 2 --seed 5 --time-budget 0 \
      --max-iterations 600 --out "$d/plans_$m.h5" > /dev/null 2>&1
    "$b/evaluator/rcap-evaluate" --plans "$d/plans_$m.h5" --executions 30 --vary friction --seed 3 \
      --include-unsolved --out "$d/outcomes_$m.h5" > /dev/null 2>&1
  done
  "$b/planner/rcap-plan" --scenario elastic --method mbest --particles 2 --trajectories 1 --seed 2 --time-budget 0 \
    --max-iterations 150 --out "$d/plans_elastic.h5" > /dev/null 2>&1
  "$b/evaluator/rcap-evaluate" --plans "$d/plans_elastic.h5" --executions 20 --vary all --seed 3 \
    --include-unsolved --out "$d/outcomes_elastic.h5" > /dev/null 2>&1
}
run "$old" old
run "$new" new
status=0
for f in plans_est plans_best plans_mbest outcomes_est outcomes_best outcomes_mbest plans_elastic outcomes_elastic; do
  if /usr/bin/python3 "$here/reports/h5_compare.py" "$work/old/$f.h5" "$work/new/$f.h5"; then
    echo "same: $f"
  else
    echo "DIFFERENT: $f"
    status=1
  fi
done
exit $status
