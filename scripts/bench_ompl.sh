#!/usr/bin/env bash
# The cross-check against OMPL (docs/PERFORMANCE.md): rcap's EST (rcap-plan --method est) and OMPL's
# control::EST on rcap's components (rcap-ompl-est) over the same trajectories' streams and iteration
# budgets, one thread each, both logged in OMPL's benchmark format; prints a Markdown table.
#   scripts/bench_ompl.sh [SCENARIO] [SEED] [K] [BUDGETS...]     (defaults: peg 1 10 100 400)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BIN:-build/release}
SCENARIO=${1:-peg}; SEED=${2:-1}; K=${3:-10}
BUDGETS=("${@:4}"); [ ${#BUDGETS[@]} -gt 0 ] || BUDGETS=(100 400)
OUT=${OUT:-out/bench_ompl}
mkdir -p "$OUT"
for I in "${BUDGETS[@]}"; do
  "$BIN/planner/rcap-plan" --scenario "$SCENARIO" --method est --seed "$SEED" --trajectories "$K" \
    --max-iterations "$I" --time-budget 0 --validation 0 --estimate 0 --shorten 0 --threads 1 \
    --out "$OUT/rcap_est_$I.h5" --benchmark-log "$OUT/rcap_est_$I.log" > /dev/null 2>&1
  "$BIN/ompl_bridge/rcap-ompl-est" --scenario "$SCENARIO" --seed "$SEED" --trajectories "$K" \
    --max-iterations "$I" --time-budget 0 --threads 1 --benchmark-log "$OUT/ompl_est_$I.log" > /dev/null
done
/usr/bin/python3 - "$OUT" "${BUDGETS[@]}" <<'PY'
import statistics, sys

def runs(path):
    lines = open(path).read().split("\n")
    i = next(n for n, l in enumerate(lines) if l.endswith(" properties for each run"))
    count = int(lines[i].split()[0])
    names = [" ".join(l.split()[:-1]) for l in lines[i + 1:i + 1 + count]]
    nruns = int(lines[i + 1 + count].split()[0])
    rows = [l.split("; ")[:-1] for l in lines[i + 2 + count:i + 2 + count + nruns]]
    return [dict(zip(names, r)) for r in rows]

out, budgets = sys.argv[1], sys.argv[2:]
print("| budget (iterations) | planner | solved | confirmed by the settle hold | iterations, mean (solved: mean) | tree states, mean | particle steps, mean | time per run, mean (s) | time per iteration (ms) |")
print("|---|---|---|---|---|---|---|---|---|")
for b in budgets:
    for name, path in (("rcap EST", f"{out}/rcap_est_{b}.log"), ("OMPL control::EST", f"{out}/ompl_est_{b}.log")):
        r = runs(path)
        solved = [x for x in r if x["solved"] == "1"]
        conf = [x for x in r if x.get("confirmed", x["solved"]) == "1"]
        it = [int(x["iterations"]) for x in r]
        its = [int(x["iterations"]) for x in solved]
        t = [float(x["time"]) for x in r]
        print(f"| {b} | {name} | {len(solved)}/{len(r)} | {len(conf)}/{len(r)} | {statistics.mean(it):.1f} ({statistics.mean(its) if its else float('nan'):.1f}) "
              f"| {statistics.mean(int(x['graph states']) for x in r):.1f} | {statistics.mean(int(x['particle steps']) for x in r):.0f} "
              f"| {statistics.mean(t):.3f} | {1000 * sum(t) / sum(it):.2f} |")
PY
