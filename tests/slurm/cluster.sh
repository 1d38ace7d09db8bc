#!/usr/bin/env bash
# A one-node SLURM on this machine, for tests and trials (run as root):
#
#   tests/slurm/cluster.sh start DIR   # munged, slurmctld, slurmd; prints SLURM_CONF=DIR/slurm.conf
#   tests/slurm/cluster.sh stop DIR    # stops the daemons started in DIR (by their pid files)
#   tests/slurm/cluster.sh restart-controller DIR   # stops slurmctld, waits 3 s, starts it again
#
# Everything lives in DIR (config, munge key and socket, state, logs, pid
# files), so it touches no system configuration and a second cluster in another
# DIR does not meet this one (ports PFC_SLURM_PORT, default 16817, and +1).
# Clients need SLURM_CONF=DIR/slurm.conf in their environment.
set -euo pipefail
die() { echo "cluster.sh: error: $*" >&2; exit 1; }
[ $# -eq 2 ] || die "usage: cluster.sh start|stop DIR"
cmd=$1
mkdir -p "$2"
dir=$(cd "$2" && pwd)

stop() {
  local f pid
  for f in slurmd slurmctld munged; do
    [ -s "$dir/$f.pid" ] || continue
    pid=$(cat "$dir/$f.pid")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$dir/$f.pid"
  done
}

start() {
  [ "$(id -u)" -eq 0 ] || die "must run as root (slurmd and munged)"
  local p
  for p in munged slurmctld slurmd sbatch scontrol; do
    command -v "$p" >/dev/null || [ -x "/usr/sbin/$p" ] || die "'$p' not found (apt-get install slurm-wlm munge)"
  done
  export PATH=$PATH:/usr/sbin
  local port=${PFC_SLURM_PORT:-16817}
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
  chmod 700 "$dir/munge"
  [ -s "$dir/munge/munge.key" ] || { dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none; }
  chmod 400 "$dir/munge/munge.key"
  munged --force --socket="$dir/munge/munge.sock" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/seed" \
    || die "munged did not start (see $dir/log/munged.log)"
  local cpus mem host
  cpus=$(nproc)
  # RealMemory a little under the machine's, as slurmd -C reports it (MiB).
  mem=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' | head -1)
  mem=$(( mem * 95 / 100 ))
  host=$(hostname -s)
  cat > "$dir/slurm.conf" <<EOF
ClusterName=pfc
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MinJobAge=3600
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
SchedulerParameters=sched_interval=1
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=pfc Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -i -f "$dir/slurm.conf" || die "slurmctld did not start (see $dir/log/slurmctld.log)"
  slurmd -f "$dir/slurm.conf" || die "slurmd did not start (see $dir/log/slurmd.log)"
  # Ready when the node takes jobs.
  local state=
  for _ in $(seq 150); do
    state=$(sinfo -h -N -o %t 2>/dev/null | head -1)
    case $state in idle|mix|alloc) echo "SLURM_CONF=$dir/slurm.conf"; return 0 ;; esac
    sleep 0.2
  done
  die "the node did not come up (state '${state:-none}'; see $dir/log/)"
}

restart_controller() {
  local pid
  export PATH=$PATH:/usr/sbin SLURM_CONF=$dir/slurm.conf
  pid=$(cat "$dir/slurmctld.pid") || die "no slurmctld in $dir"
  kill "$pid"
  for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  sleep 3
  slurmctld -f "$dir/slurm.conf" || die "slurmctld did not start again (see $dir/log/slurmctld.log)"
}

case $cmd in
  start) start ;;
  restart-controller) restart_controller ;;
  stop) stop ;;
  *) die "unknown command '$cmd' (start|stop)" ;;
esac
