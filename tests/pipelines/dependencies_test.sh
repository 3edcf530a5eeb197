#!/usr/bin/env bash
# pipelines/study.mk's prerequisites (pipelines/README.md): once every target of a study is up to
# date, an edited MJCF file of the scenario or of the robot, or a rebuilt binary, re-runs exactly what
# depends on it. make -t creates the targets (empty, in order); make -q asks whether a target is up to
# date and -W FILE pretends FILE was just modified, so no input is touched.
#   tests/pipelines/dependencies_test.sh SOURCE_DIR BUILD_DIR
set -uo pipefail
src=${1:?source dir} bin=${2:?build dir}
out=$(mktemp -d "${TMPDIR:-/tmp}/rcap_pipeline_deps.XXXXXX")
trap 'rm -rf "$out"' EXIT
cd "$src" || exit 1
data=${RCAP_DATA_DIR:-data}
make_study() { make --no-print-directory -f pipelines/study.mk PRESET=smoke OUT="$out" BIN="$bin" "$@"; }
failures=0
# expect STALE|FRESH TARGET [WHAT-IF FILE]: whether TARGET would be remade if FILE were new.
expect() {
  local want=$1 target=$2 file=${3:-} code
  if [ -n "$file" ]; then make_study -q -W "$file" "$out/$target"; else make_study -q "$out/$target"; fi
  code=$?
  if { [ "$want" = STALE ] && [ $code -ne 1 ]; } || { [ "$want" = FRESH ] && [ $code -ne 0 ]; }; then
    echo "FAIL: $target should be ${want,,} after a change of ${file:-nothing} (make -q exit $code)"
    failures=$((failures + 1))
  fi
}
for f in "$data/scenarios/peg/peg.xml" "$data/scenarios/peg/payload.xml" "$data/robots/iiwa7/arm.xml" \
         "$bin/planner/rcap-plan" "$bin/evaluator/rcap-evaluate" "$bin/stats/rcap-stats"; do
  [ -e "$f" ] || { echo "FAIL: $f does not exist"; exit 1; }
done
mkdir -p "$out/ablation"
make_study -t all > /dev/null || { echo "FAIL: make -t all"; exit 1; }

expect FRESH report.md
# The scenario's MJCF, the payload it includes through the arm, the robot's MJCF: plans and all after.
for f in "$data/scenarios/peg/peg.xml" "$data/scenarios/peg/payload.xml" "$data/robots/iiwa7/arm.xml"; do
  expect STALE plans_est.h5 "$f"
  expect STALE ablation/plans_mbest_N1.h5 "$f"
  expect STALE outcomes_mbest.h5 "$f"
  expect STALE report.md "$f"
done
# Each binary: what it makes, not what comes before.
expect STALE plans_best.h5 "$bin/planner/rcap-plan"
expect FRESH plans_best.h5 "$bin/evaluator/rcap-evaluate"
expect STALE outcomes_best.h5 "$bin/evaluator/rcap-evaluate"
expect STALE conditions_best.h5 "$bin/evaluator/rcap-evaluate"
expect FRESH outcomes_best.h5 "$bin/stats/rcap-stats"
expect STALE curve_friction.csv "$bin/stats/rcap-stats"
expect STALE ablation_friction.csv "$bin/stats/rcap-stats"
expect STALE table_conditions.md "$bin/stats/rcap-stats"
expect STALE report.md "$bin/stats/rcap-stats"
# Another scenario's model is not this study's input.
expect FRESH plans_est.h5 "$data/scenarios/gear/gear.xml"

# EXECUTION reaches every plan set (main and ablation), and nothing else; empty: no flag.
dry=$(make_study -n -B EXECUTION=goal-held ABLATION_PARTICLES=1 all 2>/dev/null | grep -E '^[^ ]*rcap-(plan|evaluate) ')
plans=$(grep -c 'rcap-plan ' <<< "$dry"); held=$(grep 'rcap-plan ' <<< "$dry" | grep -c -- '--execution goal-held')
if [ "$plans" -lt 4 ] || [ "$held" -ne "$plans" ]; then
  echo "FAIL: EXECUTION=goal-held reached $held of $plans rcap-plan commands"; failures=$((failures + 1))
fi
if grep 'rcap-evaluate ' <<< "$dry" | grep -q -- '--execution '; then
  echo "FAIL: the replays must follow the plans file, not get --execution"; failures=$((failures + 1))
fi
if make_study -n -B all 2>/dev/null | grep -q -- '--execution '; then
  echo "FAIL: without EXECUTION no command may get --execution"; failures=$((failures + 1))
fi

# The budget: a preset's MAX_ITERATIONS and TIME_BUDGET_S reach every plan set; empty passes no flag,
# so each scenario's [budget] holds (the robustness preset leaves MAX_ITERATIONS empty).
dry=$(make_study -n -B MAX_ITERATIONS=123 TIME_BUDGET_S=4.5 ABLATION_PARTICLES=1 all 2>/dev/null | grep -E '^[^ ]*rcap-plan ')
plans=$(grep -c 'rcap-plan ' <<< "$dry")
both=$(grep -- '--max-iterations 123 ' <<< "$dry" | grep -c -- '--time-budget 4.5 ')
if [ "$plans" -lt 4 ] || [ "$both" -ne "$plans" ]; then
  echo "FAIL: MAX_ITERATIONS=123 TIME_BUDGET_S=4.5 reached $both of $plans rcap-plan commands"; failures=$((failures + 1))
fi
dry=$(make_study -n -B MAX_ITERATIONS= TIME_BUDGET_S= all 2>/dev/null | grep -E '^[^ ]*rcap-plan ')
if [ -z "$dry" ] || grep -q -e '--max-iterations' -e '--time-budget' <<< "$dry"; then
  echo "FAIL: empty MAX_ITERATIONS and TIME_BUDGET_S must pass no budget flag"; failures=$((failures + 1))
fi
dry=$(make --no-print-directory -f pipelines/study.mk PRESET=robustness SCENARIO=puzzle CONDITIONS= OUT="$out/r" \
  BIN="$bin" -n -B "$out/r/plans_mbest.h5" 2>/dev/null | grep -E '^[^ ]*rcap-plan ')
if [ -z "$dry" ] || grep -q -- '--max-iterations' <<< "$dry" || ! grep -q -- '--time-budget 0 ' <<< "$dry"; then
  echo "FAIL: the robustness preset must plan with the scenario's max_iterations: $dry"; failures=$((failures + 1))
fi

if [ $failures -ne 0 ]; then echo "$failures failed"; exit 1; fi
echo "pipeline dependencies: ok"
