#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for tests and for trying the Slurm scripts, as
# root and without systemd:
#   scripts/slurm/localhost.sh start   installs slurm-wlm and munge when missing, creates the munge
#                                      key when missing, starts munged (as user munge) unless one
#                                      runs, writes a slurm.conf of its own, starts slurmctld and
#                                      slurmd, and waits until sinfo shows the node idle
#   scripts/slurm/localhost.sh stop    ends exactly the daemons `start` started, by their pid files
#   scripts/slurm/localhost.sh env     prints the SLURM_CONF line for the clients
# State, spool, logs and pid files live in $IMAGINAV_SLURM_DIR (default /tmp/imaginav-slurm).
# Clients (sbatch, squeue, scancel, sinfo) find the cluster through SLURM_CONF=$DIR/slurm.conf.
set -euo pipefail
DIR=${IMAGINAV_SLURM_DIR:-/tmp/imaginav-slurm}
CONF=$DIR/slurm.conf
export SLURM_CONF=$CONF

die() { echo "localhost.sh: $*" >&2; exit 1; }

install_missing() {
  local missing=()
  for p in slurm-wlm munge; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  ((${#missing[@]} == 0)) && return 0
  [[ $(id -u) -eq 0 ]] || die "missing packages ${missing[*]}: run as root"
  echo "localhost.sh: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}" >/dev/null ||
    { apt-get update -q >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}" >/dev/null; }
}

alive() { [[ -f $1 ]] && kill -0 "$(cat "$1" 2>/dev/null)" 2>/dev/null; }

start_munge() {
  if [[ ! -s /etc/munge/munge.key ]]; then
    mkdir -p /etc/munge
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  fi
  chown munge:munge /etc/munge/munge.key
  chmod 400 /etc/munge/munge.key
  if pgrep -x munged >/dev/null; then return 0; fi  # someone else's: used, never stopped
  mkdir -p /run/munge /var/lib/munge /var/log/munge "$DIR/munge"
  chown munge:munge /run/munge /var/lib/munge /var/log/munge "$DIR/munge"
  runuser -u munge -- /usr/sbin/munged --pid-file="$DIR/munge/munged.pid"
  for _ in $(seq 50); do alive "$DIR/munge/munged.pid" && return 0; sleep 0.1; done
  die "munged did not start"
}

write_conf() {
  cat >"$CONF" <<CONF
# Written by scripts/slurm/localhost.sh: one node, this machine.
ClusterName=imaginav
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CryptoType=crypto/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/slurmctld.log
SlurmdLogFile=$DIR/slurmd.log
SlurmctldPort=${IMAGINAV_SLURMCTLD_PORT:-6817}
SlurmdPort=${IMAGINAV_SLURMD_PORT:-6818}
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
}

start() {
  install_missing
  mkdir -p "$DIR/state" "$DIR/spool"
  if alive "$DIR/slurmctld.pid" && alive "$DIR/slurmd.pid"; then
    echo "localhost.sh: already running ($CONF)"
    return 0
  fi
  start_munge
  write_conf
  /usr/sbin/slurmctld -f "$CONF" -c  # -c: a fresh cluster, no jobs of an earlier start
  /usr/sbin/slurmd -f "$CONF" -N localhost
  for _ in $(seq 300); do
    if [[ $(sinfo -h -N -o %t 2>/dev/null | head -1) == idle ]]; then
      echo "localhost.sh: node localhost idle, $(nproc) CPUs ($CONF)"
      return 0
    fi
    sleep 0.2
  done
  tail -5 "$DIR/slurmctld.log" "$DIR/slurmd.log" >&2 || true
  die "the node did not become idle within 60 s"
}

stop() {
  for pidfile in "$DIR/slurmd.pid" "$DIR/slurmctld.pid" "$DIR/munge/munged.pid"; do
    if alive "$pidfile"; then
      kill "$(cat "$pidfile")"
      for _ in $(seq 100); do alive "$pidfile" || break; sleep 0.1; done
    fi
    rm -f "$pidfile"
  done
  echo "localhost.sh: stopped"
}

case ${1:-} in
  start) start ;;
  stop) stop ;;
  env) echo "export SLURM_CONF=$CONF" ;;
  *) echo "usage: scripts/slurm/localhost.sh start|stop|env" >&2; exit 2 ;;
esac
