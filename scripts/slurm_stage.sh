#!/usr/bin/env bash
# Runs one pipeline stage on Slurm (pipelines/study.mk with SCHEDULER=slurm, docs/SCALE.md).
#
#   slurm_stage.sh array --shards N --merge RCAP_MERGE --logs DIR [--resume] -- COMMAND ... --out FILE ...
#     COMMAND (rcap-plan or rcap-evaluate) as an array of N tasks, task I running COMMAND --shard I/N
#     with --out FILE.shards/I.h5; then rcap-merge of the N shard files into FILE as a job that depends
#     on the array (afterok). Shards already finished are not submitted again, so after a failed task
#     a re-run of make submits only the missing ones; with --resume a killed replay shard continues
#     from its .tmp. Waits for the jobs and fails unless FILE was written.
#   slurm_stage.sh job --logs DIR -- COMMAND ...
#     COMMAND as one job (statistics, reports); waits for it and fails if it failed.
#
# Per-task resources come from RCAP_SLURM_CPUS (default 2), RCAP_SLURM_MEM (default 1G), RCAP_SLURM_TIME (default 60,
# minutes), RCAP_SLURM_PARTITION and RCAP_SLURM_ACCOUNT (optional); RCAP_SBATCH_FLAGS adds anything else.
set -euo pipefail
mode=${1:?array or job}
shift
shards=1 merge="" logs="" resume=0
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  case $1 in
    --shards) shards=$2; shift 2 ;;
    --merge) merge=$2; shift 2 ;;
    --logs) logs=$2; shift 2 ;;
    --resume) resume=1; shift ;;
    *) echo "slurm_stage.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[ "${1:-}" = "--" ] || { echo "slurm_stage.sh: expected -- COMMAND" >&2; exit 2; }
shift
[ -n "$logs" ] || { echo "slurm_stage.sh: --logs DIR is required" >&2; exit 2; }
mkdir -p "$logs"
logs=$(cd "$logs" && pwd)
flags=(--parsable --cpus-per-task="${RCAP_SLURM_CPUS:-2}" --mem="${RCAP_SLURM_MEM:-1G}" --time="${RCAP_SLURM_TIME:-60}"
       --kill-on-invalid-dep=yes)
[ -n "${RCAP_SLURM_PARTITION:-}" ] && flags+=(--partition="$RCAP_SLURM_PARTITION")
[ -n "${RCAP_SLURM_ACCOUNT:-}" ] && flags+=(--account="$RCAP_SLURM_ACCOUNT")
# shellcheck disable=SC2206
[ -n "${RCAP_SBATCH_FLAGS:-}" ] && flags+=($RCAP_SBATCH_FLAGS)

# A bash script holding the command with every word quoted (sbatch --wrap runs under dash).
script() {  # script FILE WORD...
  local file=$1
  shift
  {
    echo '#!/bin/bash'
    echo 'set -euo pipefail'
    echo "cd $(printf '%q' "$PWD")"
    echo 'export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-2}'
    printf '%q ' "$@"
    echo
  } > "$file"
  chmod +x "$file"
}

# The state of a finished job (COMPLETED, FAILED, CANCELLED, ...), as scontrol reports it.
state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u | tr '\n' ' '; }

name=$(basename "${logs}")
if [ "$mode" = job ]; then
  script "$logs/job.sh" "$@"
  id=$(sbatch "${flags[@]}" --job-name="rcap-$name" --output="$logs/job.log" --wait "$logs/job.sh") || {
    echo "slurm_stage.sh: job $id failed ($(state "$id")); log: $logs/job.log" >&2
    exit 1
  }
  echo "slurm_stage.sh: job $id done; log: $logs/job.log" >&2
  exit 0
fi
[ "$mode" = array ] || { echo "slurm_stage.sh: unknown mode '$mode' (array, job)" >&2; exit 2; }
[ -n "$merge" ] || { echo "slurm_stage.sh: --merge RCAP_MERGE is required" >&2; exit 2; }

# Split COMMAND at its --out FILE.
cmd=() out=""
while [ $# -gt 0 ]; do
  if [ "$1" = --out ]; then out=$2; shift 2; else cmd+=("$1"); shift; fi
done
[ -n "$out" ] || { echo "slurm_stage.sh: the command has no --out FILE" >&2; exit 2; }
dir=$out.shards
mkdir -p "$dir"
missing=()
for i in $(seq 1 "$shards"); do
  [ -f "$dir/$i.h5" ] || missing+=("$i")
done
# Each task: its shard into DIR/I.h5 (written as DIR/I.h5.tmp, then renamed by the command itself).
extra=()
[ "$resume" = 1 ] && extra+=(--resume)
script "$logs/task.sh" "${cmd[@]}" "${extra[@]}" --shard "@I@/$shards" --out "$dir/@I@.h5"
sed -i 's/@I@/${SLURM_ARRAY_TASK_ID}/g' "$logs/task.sh"
dependency=()
if [ ${#missing[@]} -gt 0 ]; then
  list=$(IFS=,; echo "${missing[*]}")
  array=$(sbatch "${flags[@]}" --job-name="rcap-$name" --array="$list" --output="$logs/task_%a.log" "$logs/task.sh")
  echo "slurm_stage.sh: submitted $array: ${#missing[@]} of $shards shards ($list), per task" \
       "${RCAP_SLURM_CPUS:-2} CPUs, ${RCAP_SLURM_MEM:-1G}, ${RCAP_SLURM_TIME:-60} min; logs: $logs/task_I.log" >&2
  dependency=(--dependency="afterok:$array")
fi
shard_files=()
for i in $(seq 1 "$shards"); do shard_files+=("$dir/$i.h5"); done
script "$logs/merge.sh" "$merge" --out "$out" "${shard_files[@]}"
merged=$(sbatch "${flags[@]}" --job-name="rcap-$name-merge" "${dependency[@]}" --output="$logs/merge.log" --wait \
  "$logs/merge.sh") || true
# sbatch --wait returns 0 for a job cancelled because a dependency failed: check the result itself.
if [ ! -f "$out" ]; then
  echo "slurm_stage.sh: $out was not written: array ${array:-none} ($( [ -n "${array:-}" ] && state "$array")), merge" \
       "$merged ($(state "$merged")); logs in $logs; finished shards stay in $dir, so running make again" \
       "submits only the missing ones" >&2
  exit 1
fi
echo "slurm_stage.sh: merged $shards shards into $out (job $merged)" >&2
