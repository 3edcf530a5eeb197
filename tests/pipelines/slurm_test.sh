#!/usr/bin/env bash
# The study pipeline on a real (one-node) Slurm cluster equals the local run (docs/SCALE.md): a smoke
# study (EST, named conditions) run locally and with SCHEDULER=slurm (planning in 2 shards, replays in
# 3, merged by dependent jobs) gives the same plans and outcomes files in every dataset
# (reports/h5_compare.py) and the same report tables (wall-time columns excepted). Then a failed shard
# is re-submitted alone. Needs root and Debian's slurm-wlm and munge (scripts/setup.sh).
# One method and no rendering: what is tested is the orchestration (shards, arrays, dependent merges,
# re-submission), which is the same for every method; each method's plans, replays and the report's
# renders are checked by pipeline.smoke_report. (Two methods with renders took 113 s of CI.)
#   tests/pipelines/slurm_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=${1:?source dir} bin=${2:?build dir}
cd "$src"
work=$(mktemp -d /tmp/rcap_slurm_test.XXXXXX)
cluster=$work/cluster
trap 'bash scripts/slurm_cluster.sh stop "$cluster" >/dev/null 2>&1 || true; rm -rf "$work"' EXIT
chmod 755 "$work"  # munged runs as user munge and must reach its socket below
started=$(bash scripts/slurm_cluster.sh start "$cluster")
eval "$started"
study=(-f pipelines/study.mk PRESET=smoke BIN="$bin" METHODS="est" ABLATION_PARTICLES= RENDER="$work/no-rcap-render")
t0=$(date +%s)
make --no-print-directory -s "${study[@]}" OUT="$work/local" > "$work/local.log" 2>&1 || { cat "$work/local.log"; exit 1; }
t1=$(date +%s)
make --no-print-directory -s "${study[@]}" OUT="$work/slurm" SCHEDULER=slurm PLAN_SHARDS=2 EVAL_SHARDS=3 \
  RCAP_SLURM_TIME=17 > "$work/slurm.log" 2>&1 || { cat "$work/slurm.log"; exit 1; }
t2=$(date +%s)
echo "local run $((t1 - t0)) s, Slurm run $((t2 - t1)) s"
status=0
files=0
for f in $(cd "$work/local" && ls ./*.h5); do
  files=$((files + 1))
  if ! /usr/bin/python3 reports/h5_compare.py "$work/local/$f" "$work/slurm/$f" > "$work/cmp.txt"; then
    echo "DIFFERENT: $f"; cat "$work/cmp.txt"; status=1
  fi
done
[ "$files" -eq 3 ] || { echo "expected the plans, outcomes and conditions files of EST, found $files"; exit 1; }
# Every shard ran as a task of an array job, and each stage was merged by its own job.
grep -q "submitted .*: 2 of 2 shards" "$work/slurm.log" || { echo "no planning array"; status=1; }
# The make variable reaches sbatch (the preset's RCAP_SLURM_TIME is 10; the command line's wins).
grep -q "per task 2 CPUs, 1G, 17 min" "$work/slurm.log" || { echo "RCAP_SLURM_TIME did not reach sbatch"; status=1; }
grep -q "merged 3 shards into $work/slurm/outcomes_est.h5" "$work/slurm.log" || { echo "no replay merge"; status=1; }
[ -s "$work/slurm/slurm/outcomes_est.h5/task_3.log" ] || { echo "no per-task log"; status=1; }
# The report's tables, except the planning table (wall times).
if ! diff <(grep '^|' "$work/local/report.md" | grep -v '^| peg |') \
          <(grep '^|' "$work/slurm/report.md" | grep -v '^| peg |'); then
  echo "DIFFERENT: report tables"; status=1
fi
grep -q '^| est_N1 | 2 | 80 (40 per plan)' "$work/slurm/report.md" || { echo "report lacks the EST row"; status=1; }
# A failed task is re-submitted alone: remove one replay shard and the merged file, make again.
rm "$work/slurm/outcomes_est.h5" "$work/slurm/outcomes_est.h5.shards/2.h5"
make --no-print-directory -s "${study[@]}" OUT="$work/slurm" SCHEDULER=slurm PLAN_SHARDS=2 EVAL_SHARDS=3 \
  "$work/slurm/outcomes_est.h5" > "$work/again.log" 2>&1 || { cat "$work/again.log"; exit 1; }
grep -q "submitted .*: 1 of 3 shards (2)" "$work/again.log" || { echo "the re-run did not submit shard 2 alone"; cat "$work/again.log"; status=1; }
/usr/bin/python3 reports/h5_compare.py "$work/local/outcomes_est.h5" "$work/slurm/outcomes_est.h5" > /dev/null ||
  { echo "DIFFERENT after the re-submitted shard"; status=1; }
[ $status = 0 ] && echo "Slurm run equals the local run: $files files, every dataset; report tables equal"
exit $status
