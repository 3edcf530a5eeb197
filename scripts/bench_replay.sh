#!/usr/bin/env bash
# Replay benchmark (docs/PERFORMANCE.md): rcap-evaluate's executions/s and simulated steps/s on 1 and 2
# threads, its peak memory on a 4000-replay run, and mujoco-testspeed on the same model for scale.
# usage: scripts/bench_replay.sh [SCENARIO] [EXECUTIONS_PER_PLAN]    (run on an otherwise idle machine)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build/release}
SCENARIO=${1:-peg}
M=${2:-1000}
OUT=${OUT:-out/bench_replay}
mkdir -p "$OUT"
plans="$OUT/${SCENARIO}_est.h5"
# Four EST plans from a fixed seed and iteration budget: the same plans on every machine.
"$BUILD/planner/rcap-plan" --scenario "$SCENARIO" --method est --trajectories 4 --seed 1 --time-budget 0 \
  --max-iterations 2000 --out "$plans" > /dev/null 2>&1
echo "## $(date -u +%Y-%m-%d) on $(nproc) cores: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo
echo "4 EST plans of $SCENARIO (seed 1, 2000 iterations), $M executions each = $((4 * M)) replays, --vary all"
echo
echo "| threads | executions/s | steps/s | steps/s per thread | peak RSS (MiB) | wall s |"
echo "|---|---|---|---|---|---|"
for t in 1 2; do
  /usr/bin/time -v "$BUILD/evaluator/rcap-evaluate" --plans "$plans" --vary all --executions "$M" --threads "$t" \
    --out "$OUT/outcomes_t$t.h5" > /dev/null 2> "$OUT/time_t$t.txt"
  line=$(grep "simulated steps in" "$OUT/time_t$t.txt")
  execs=$(echo "$line" | sed -E 's/.*: ([0-9.]+) executions\/s.*/\1/')
  steps=$(echo "$line" | sed -E 's/.* ([0-9]+) steps\/s.*/\1/')
  wall=$(echo "$line" | sed -E 's/.* in ([0-9.]+) s:.*/\1/')
  rss=$(grep "Maximum resident set size" "$OUT/time_t$t.txt" | awk '{print $NF}')
  echo "| $t | $execs | $steps | $((steps / t)) | $((rss / 1024)) | $wall |"
done
same=$(/usr/bin/python3 -c "import h5py, numpy as np, sys; a, b = (h5py.File(p, 'r')['outcomes'] for p in sys.argv[1:]); print('yes' if all(np.array_equal(a[k][:], b[k][:], equal_nan=True) for k in a) else 'NO')" "$OUT/outcomes_t1.h5" "$OUT/outcomes_t2.h5")
echo
echo "1- and 2-thread outcome files identical (every dataset): $same"
echo
xml="data/scenarios/$SCENARIO/$SCENARIO.xml"
for t in 1 2; do
  line=$(mujoco-testspeed "$xml" 20000 "$t" 0 | grep -E "Steps per second|Time per step" | tr -s ' ' | paste -sd' ')
  echo "- \`mujoco-testspeed $xml 20000 $t 0\`: $line"
done
