#!/usr/bin/env bash
# Propagation benchmark: rcap vs raw MuJoCo stepping on the same models (docs/PERFORMANCE.md).
# Prints Markdown. Run on an otherwise idle machine: 2-thread figures need both cores.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build/release}
echo "## $(date -u +%Y-%m-%d) on $(nproc) cores: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo
for scenario in ${SCENARIOS:-peg}; do
  echo '```'
  echo "\$ $BUILD/planner/rcap-bench-propagate --scenario $scenario"
  echo '```'
  "$BUILD/planner/rcap-bench-propagate" --scenario "$scenario"
  echo
  xml="data/scenarios/$scenario/$scenario.xml"
  for t in 1 2; do
    line=$(mujoco-testspeed "$xml" 20000 "$t" 0 | grep -E "Steps per second|Time per step" | tr -s ' ' | paste -sd' ')
    echo "- \`mujoco-testspeed $xml 20000 $t 0\`: $line"
  done
  echo
done
