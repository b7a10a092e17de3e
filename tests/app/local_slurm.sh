#!/usr/bin/env bash
# A private single-node Slurm cluster on this machine for the `dropd batch --scheduler slurm`
# test (docs/benchmarking.md): munged, slurmctld and slurmd, all state, sockets and logs in DIR,
# on ports of their own, so neither a system Slurm nor another copy of this test is touched.
#
#   local_slurm.sh start DIR PORT [OWNER_PID]  # SLURM_CONF=DIR/slurm.conf; ports PORT, PORT+1
#   local_slurm.sh stop DIR                    # cancels its jobs, stops the daemons
#
# With OWNER_PID a watchdog stops the cluster and removes DIR once that process is gone, so a
# test killed by its timeout leaves no daemons behind.
#
# Needs root (slurmd starts the jobs as their user). DIR must be short: munge's and slurmd's unix
# sockets live in it and socket paths are limited to 107 bytes.
# Made for containers: no systemd, no cgroups (proctrack/linuxproc, task/none, no accounting).
set -euo pipefail
export PATH="$PATH:/usr/sbin:/sbin"  # the daemons live there, often not on a user's PATH

readonly kReadyTimeoutS=30  # slurmd registers within a second or two; 30 s means it never will

usage() { echo "usage: $0 start DIR PORT [OWNER_PID] | stop DIR" >&2; exit 2; }

log_tails() {
  for f in "$dir"/log/*.log; do
    [ -f "$f" ] || continue
    echo "--- last lines of $f ---" >&2
    tail -n 15 "$f" >&2
  done
}

write_conf() {
  local host port mem_mb
  host=$(hostname -s)
  port=$1
  # Without RealMemory a node has 1 MB and every --mem request is refused; leave 10% to the OS.
  mem_mb=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
  cat > "$dir/slurm.conf" <<CONF
# Written by $0 for a test; see the comments there.
ClusterName=dropdtest
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
MpiDefault=none
# No cgroups in a container: track job processes by parent pid, bind no CPUs, gather nothing.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
# Trust this file's node size over what slurmd detects (containers often report odd topologies).
SlurmdParameters=config_overrides
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
NodeName=$host CPUs=$(nproc) RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
}

start() {
  [ "$(id -u)" -eq 0 ] || { echo "local_slurm.sh: needs root (slurmd)" >&2; exit 1; }
  mkdir -p "$dir"/{munge,spool,state,log}
  chmod 711 "$dir/munge"  # munged: others may reach the socket, not read the key
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 600 "$dir/munge/munge.key"
  # --force: munged refuses some (here harmless) ownership setups of a temporary folder otherwise.
  munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/munged.seed"
  write_conf "$1"
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -f "$SLURM_CONF" || { log_tails; exit 1; }
  slurmd -f "$SLURM_CONF" || { log_tails; exit 1; }
  for _ in $(seq "$kReadyTimeoutS"); do
    if [ "$(sinfo --noheader --format=%t 2>/dev/null)" = "idle" ]; then
      echo "local_slurm.sh: node $(hostname -s) idle (SLURM_CONF=$SLURM_CONF)"
      return 0
    fi
    sleep 1
  done
  echo "local_slurm.sh: the node did not become idle within ${kReadyTimeoutS} s;" \
    "sinfo says: $(sinfo --noheader 2>&1 || true)" >&2
  log_tails
  exit 1
}

# SIGTERM to every daemon at once, then up to 10 s for them to exit before SIGKILL.
stop_daemons() {
  local pids=() pid
  for pid_file in "$@"; do
    [ -f "$pid_file" ] && pids+=("$(cat "$pid_file")")
  done
  [ ${#pids[@]} -gt 0 ] || return 0
  kill "${pids[@]}" 2>/dev/null || true
  for _ in $(seq 100); do
    local alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ "$alive" -eq 0 ] && return 0
    sleep 0.1
  done
  kill -9 "${pids[@]}" 2>/dev/null || true
}

stop() {
  if [ -f "$dir/slurm.conf" ]; then
    SLURM_CONF="$dir/slurm.conf" scancel --user="$(id -un)" 2>/dev/null || true
  fi
  stop_daemons "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"
}

watch_owner() {
  local owner=$1
  while [ -d "$dir" ]; do  # the owner's own stop removes DIR: then there is nothing to do
    if ! kill -0 "$owner" 2>/dev/null; then
      stop
      rm -rf "$dir"
      return 0
    fi
    sleep 1
  done
}

[ $# -ge 2 ] || usage
dir=$(realpath -m "$2")
case "$1" in
  start)
    [ $# -ge 3 ] && [ $# -le 4 ] || usage
    if [ $# -eq 4 ]; then (watch_owner "$4") < /dev/null > /dev/null 2>&1 & fi
    start "$3"
    ;;
  stop) stop ;;
  *) usage ;;
esac
