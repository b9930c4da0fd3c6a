#!/usr/bin/env bash
# A real single-node Slurm on localhost: munge + slurmctld + slurmd, started as root.
#
#   cluster/slurm-local.sh start     # install (Debian: slurm-wlm munge) if missing, configure, start, wait for the node
#   cluster/slurm-local.sh status    # sinfo / squeue
#   cluster/slurm-local.sh stop      # stop the daemons this script started (by their pid files)
#
# For testing the Snakemake Slurm profile (tests/campaigns/test_workflow.py, docs/cluster.md), not for production.
# What it needs beyond the usual settings (measured with Debian 12's slurm-wlm 22.05, munge 0.5.15):
#   ProctrackType=proctrack/linuxproc and TaskPlugin=task/none (no cgroups in containers),
#   one node with the machine's CPUs (2 here) and its memory (RealMemory, so that --mem requests fit).
# There is no slurmdbd: accounting is off, so `sacct` answers "accounting storage is disabled" and job
# status must come from squeue (profiles/slurm/config.yaml: slurm-status-command: squeue).
#
# The configuration is written to /etc/slurm/slurm.conf (where sbatch, squeue and the daemons look by
# default) with a marker line; an existing slurm.conf without that marker is never overwritten.
# Environment: PFSPH_SLURM_CPUS (default: nproc), PFSPH_SLURM_TIMEOUT (seconds to wait for the node, 60).
set -euo pipefail

CONF=/etc/slurm/slurm.conf
MARK="# written by pfsph cluster/slurm-local.sh"
STATE=/var/lib/pfsph-slurm
LOGS=/var/log/pfsph-slurm
PIDS=/run/pfsph-slurm
CPUS="${PFSPH_SLURM_CPUS:-$(nproc)}"
TIMEOUT="${PFSPH_SLURM_TIMEOUT:-60}"
NODE="$(hostname -s)"

die() { echo "slurm-local: $*" >&2; exit 1; }

need_root() { [ "$(id -u)" -eq 0 ] || die "must run as root (it starts munged, slurmctld and slurmd)"; }

install_packages() {
  if command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null; then
    return
  fi
  command -v apt-get >/dev/null || die "slurmctld/slurmd/munged missing and no apt-get: install Slurm and munge"
  echo "slurm-local: installing slurm-wlm munge (apt-get)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null \
    || { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null; }
}

write_conf() {
  if [ -f "$CONF" ] && ! grep -qF "$MARK" "$CONF"; then
    die "$CONF exists and was not written by this script: not touching a real Slurm configuration"
  fi
  local mem_mb
  mem_mb=$(awk '/MemTotal/ {printf "%d", $2 / 1024 * 0.9}' /proc/meminfo)
  mkdir -p /etc/slurm "$STATE/ctld" "$STATE/d" "$LOGS" "$PIDS"
  cat >"$CONF" <<EOF
$MARK; $(date -u +%FT%TZ)
ClusterName=pfsph-local
SlurmctldHost=$NODE(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/d
SlurmctldPidFile=$PIDS/slurmctld.pid
SlurmdPidFile=$PIDS/slurmd.pid
SlurmctldLogFile=$LOGS/slurmctld.log
SlurmdLogFile=$LOGS/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
# no cgroups in containers: track processes by /proc, bind nothing
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
# finished jobs stay visible to squeue this long (the Snakemake plugin reads their state there)
MinJobAge=300
SlurmctldTimeout=30
SlurmdTimeout=30
MpiDefault=none
NodeName=$NODE NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
EOF
}

start_munge() {
  if [ -f "$PIDS/munged.pid" ] && kill -0 "$(cat "$PIDS/munged.pid")" 2>/dev/null; then return; fi
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  if [ ! -s /etc/munge/munge.key ]; then
    dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key status=none
  fi
  chown munge:munge /etc/munge/munge.key
  chmod 400 /etc/munge/munge.key
  runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/munged.pid
  for _ in $(seq 50); do [ -s /run/munge/munged.pid ] && break; sleep 0.1; done
  cp /run/munge/munged.pid "$PIDS/munged.pid"
  munge -n | unmunge >/dev/null || die "munge does not work (see /var/log/munge/munged.log)"
}

start_daemon() {  # name
  local name=$1
  if [ -f "$PIDS/$name.pid" ] && kill -0 "$(cat "$PIDS/$name.pid")" 2>/dev/null; then return; fi
  "/usr/sbin/$name" || die "$name did not start: $(tail -5 "$LOGS/$name.log" 2>/dev/null)"
}

wait_node() {
  local t0=$SECONDS state=""
  while [ $((SECONDS - t0)) -lt "$TIMEOUT" ]; do
    state=$(sinfo -h -N -n "$NODE" -o %T 2>/dev/null | head -1 || true)
    case "$state" in
      idle|mixed|allocated) echo "slurm-local: node $NODE $state ($CPUS CPUs) after $((SECONDS - t0)) s"; return 0 ;;
      down*|drain*) scontrol update nodename="$NODE" state=resume 2>/dev/null || true ;;
    esac
    sleep 1
  done
  die "node $NODE not up after $TIMEOUT s (state '${state:-none}'); logs: $LOGS/slurmctld.log $LOGS/slurmd.log"
}

stop_pid() {  # pid file
  local f=$1 pid
  [ -f "$f" ] || return 0
  pid=$(cat "$f")
  if kill -0 "$pid" 2>/dev/null; then
    kill "$pid"
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  fi
  rm -f "$f"
}

case "${1:-start}" in
  start)
    need_root
    install_packages
    write_conf
    start_munge
    start_daemon slurmctld
    start_daemon slurmd
    wait_node
    ;;
  stop)
    need_root
    scancel --user="$(id -un)" 2>/dev/null || true
    stop_pid "$PIDS/slurmd.pid"
    stop_pid "$PIDS/slurmctld.pid"
    stop_pid "$PIDS/munged.pid"
    echo "slurm-local: stopped"
    ;;
  status)
    sinfo && squeue
    ;;
  *)
    die "usage: $0 start|stop|status"
    ;;
esac
