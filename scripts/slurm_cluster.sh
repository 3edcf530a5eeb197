#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for tests and trials (docs/SCALE.md): munged, slurmctld and
# slurmd as plain daemons (no systemd), every file under DIR. Needs root and Debian's slurmctld, slurmd,
# slurm-client and munge (scripts/setup.sh installs them).
#   scripts/slurm_cluster.sh start DIR    # prints: export SLURM_CONF=DIR/slurm.conf
#   scripts/slurm_cluster.sh stop DIR
set -euo pipefail
cmd=${1:?start or stop} dir=${2:?state directory}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
conf=$dir/slurm.conf
host=$(hostname -s)

stop() {
  if [ -f "$conf" ]; then
    SLURM_CONF=$conf scancel --quiet --user="$(id -un)" 2>/dev/null || true
    SLURM_CONF=$conf scontrol shutdown 2>/dev/null || true
  fi
  local pids=()
  for p in slurmd slurmctld; do
    if [ -f "$dir/$p.pid" ]; then pids+=("$(cat "$dir/$p.pid")"); fi
  done
  # The daemons read SLURM_CONF from their environment, not their command line: find them by it.
  for pid in $(pgrep -x slurmctld; pgrep -x slurmd); do
    if tr '\0' '\n' < "/proc/$pid/environ" 2>/dev/null | grep -qx "SLURM_CONF=$conf"; then pids+=("$pid"); fi
  done
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for _ in $(seq 1 50); do  # slurmctld saves its state on the way down: wait for it
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ $alive = 0 ] && break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -9 "$pid" 2>/dev/null || true; done
  # slurmstepd of cancelled jobs may ignore SIGTERM (PLATFORM_NOTES): kill those started from this conf.
  pkill -9 -f "slurmstepd.*$dir" 2>/dev/null || true
  if [ -f "$dir/munged.pid" ]; then kill "$(cat "$dir/munged.pid")" 2>/dev/null || true; fi
  rm -f "$dir"/*.pid
}

case $cmd in
  stop) stop; exit 0 ;;
  start) ;;
  *) echo "slurm_cluster.sh: unknown command '$cmd' (start, stop)" >&2; exit 2 ;;
esac

for exe in munged slurmctld slurmd sbatch scontrol; do
  command -v "$exe" >/dev/null || { echo "slurm_cluster.sh: $exe not found: run scripts/setup.sh" >&2; exit 1; }
done
[ "$(id -u)" = 0 ] || { echo "slurm_cluster.sh: needs root (slurmd runs jobs as their user)" >&2; exit 1; }
stop
mkdir -p "$dir/state" "$dir/spool" "$dir/log" "$dir/munge"
chmod 755 "$dir"
if ! runuser -u munge -- test -x "$dir"; then
  echo "slurm_cluster.sh: user munge cannot reach $dir (a parent directory is not searchable)" >&2
  exit 1
fi
chown munge:munge "$dir/munge"
[ -f /etc/munge/munge.key ] || { echo "slurm_cluster.sh: /etc/munge/munge.key is missing" >&2; exit 1; }
runuser -u munge -- /usr/sbin/munged --socket="$dir/munge/munge.socket" --pid-file="$dir/munge/munged.pid" \
  --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" --force
cp "$dir/munge/munged.pid" "$dir/munged.pid"
cpus=$(nproc)
mem=$(( $(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo) * 9 / 10 ))
cat > "$conf" <<EOF
ClusterName=rcap
SlurmctldHost=$host(127.0.0.1)
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SlurmUser=root
ReturnToService=2
MpiDefault=none
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MailProg=/bin/true
SchedulerParameters=batch_sched_delay=0
DependencyParameters=kill_invalid_depend
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=$((6817 + RANDOM % 1000 * 2))
SlurmdPort=$((7818 + RANDOM % 1000 * 2))
EOF
SLURM_CONF=$conf /usr/sbin/slurmctld -c
SLURM_CONF=$conf /usr/sbin/slurmd -c -N "$host"
for _ in $(seq 1 100); do
  if SLURM_CONF=$conf sinfo -h -o %t 2>/dev/null | grep -q idle; then
    echo "export SLURM_CONF=$conf"
    exit 0
  fi
  sleep 0.2
done
echo "slurm_cluster.sh: the node did not become idle; logs in $dir/log" >&2
exit 1
