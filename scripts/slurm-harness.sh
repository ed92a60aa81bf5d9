#!/usr/bin/env bash
# A throwaway single-node Slurm cluster for the tests (tests/slurm/): munged, slurmctld and
# slurmd with every file under one directory and nothing in /etc (/work/shared/scaleout-recipe.md
# has the facts this follows). Loopback only, own ports.
#
#   scripts/slurm-harness.sh start   start it (a no-op when it runs); prints the SLURM_CONF path
#   scripts/slurm-harness.sh conf    prints the SLURM_CONF path (exit 1: not running)
#   scripts/slurm-harness.sh stop    stops the daemons and removes every file (a no-op when stopped)
#
# State in ${EELAB_SLURM_DIR:-/tmp/eelab-slurm-<uid>}. Clients (sbatch, squeue, scancel) need
# SLURM_CONF=<that path>. Every wait is bounded. Needs slurmctld, slurmd, slurm-client and munge
# (scripts/install-deps.sh) and root (slurmd runs the jobs).
set -euo pipefail
dir="${EELAB_SLURM_DIR:-/tmp/eelab-slurm-$(id -u)}"
conf="$dir/slurm.conf"

running() { [ -f "$dir/slurmd.pid" ] && kill -0 "$(cat "$dir/slurmd.pid")" 2>/dev/null; }

stop() {
  if [ -f "$conf" ]; then SLURM_CONF="$conf" timeout 10 scontrol shutdown >/dev/null 2>&1 || true; fi
  for d in slurmd slurmctld munged; do
    if [ -f "$dir/$d.pid" ]; then
      pid="$(cat "$dir/$d.pid")"
      kill "$pid" 2>/dev/null || true
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
    fi
  done
  rm -rf "$dir"
}

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1]); s.close()'; }

start() {
  if running; then echo "$conf"; return 0; fi
  stop
  mkdir -p "$dir"/{spool,state,munge,log}
  chmod 755 "$dir" "$dir/munge"
  head -c 1024 /dev/urandom >"$dir/munge/key"
  chmod 400 "$dir/munge/key"
  munged -F --key-file="$dir/munge/key" --socket="$dir/munge/sock" --pid-file="$dir/munge/pid" \
    --log-file="$dir/log/munge.log" --seed-file="$dir/munge/seed" >/dev/null 2>&1 &
  echo $! >"$dir/munged.pid"
  for _ in $(seq 100); do [ -S "$dir/munge/sock" ] && break; sleep 0.1; done
  [ -S "$dir/munge/sock" ] || { echo "slurm-harness: munged did not start (see $dir/log/munge.log)" >&2; exit 1; }
  host="$(hostname -s)"
  node_line="$(slurmd -C | head -1)"
  cat >"$conf" <<CONF
ClusterName=eelabtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
AuthType=auth/munge
AuthInfo=socket=$dir/munge/sock
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid.daemon
SlurmdPidFile=$dir/slurmd.pid.daemon
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
MinJobAge=300
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
$node_line NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$conf"
  slurmctld -D -i -f "$conf" >"$dir/log/slurmctld.out" 2>&1 &
  echo $! >"$dir/slurmctld.pid"
  for _ in $(seq 100); do scontrol ping 2>/dev/null | grep -q UP && break; sleep 0.1; done
  scontrol ping 2>/dev/null | grep -q UP || { echo "slurm-harness: slurmctld did not come up (see $dir/log/)" >&2; exit 1; }
  slurmd -D -f "$conf" -N "$host" >"$dir/log/slurmd.out" 2>&1 &
  echo $! >"$dir/slurmd.pid"
  for _ in $(seq 150); do [ "$(sinfo -h -o %t 2>/dev/null | head -1)" = idle ] && break; sleep 0.2; done
  [ "$(sinfo -h -o %t 2>/dev/null | head -1)" = idle ] || { echo "slurm-harness: the node is not idle (see $dir/log/)" >&2; exit 1; }
  echo "$conf"
}

case "${1:-}" in
  start) start ;;
  conf) running && echo "$conf" || exit 1 ;;
  stop) stop ;;
  *) echo "usage: scripts/slurm-harness.sh start|conf|stop" >&2; exit 2 ;;
esac
