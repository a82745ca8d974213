#!/usr/bin/env bash
# Stop the local SLURM cluster of tools/slurm/start.sh: slurmd, slurmctld and munged, each by
# the pid file start.sh wrote in $DRONEGO_SLURM_STATE (default /var/tmp/dronego-slurm), never by
# process name, so that no other SLURM or munge on the machine is touched. SIGTERM, then
# SIGKILL after 15 s. Safe to run when nothing is running (it says so and exits 0).
set -uo pipefail

STATE_DIR=${DRONEGO_SLURM_STATE:-/var/tmp/dronego-slurm}
status=0

stop() {
  local name=$1 pidfile=$STATE_DIR/$2 pid
  if [ ! -s "$pidfile" ]; then
    echo "$name: no pid file $pidfile, not running"
    return
  fi
  pid=$(cat "$pidfile")
  if ! kill -0 "$pid" 2>/dev/null; then
    echo "$name: pid $pid (from $pidfile) is not running"
    rm -f "$pidfile"
    return
  fi
  kill -TERM "$pid"
  for _ in $(seq 1 150); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then
    echo "$name: pid $pid still running 15 s after SIGTERM, sending SIGKILL"
    kill -KILL "$pid" || status=1
  fi
  rm -f "$pidfile"
  echo "$name: stopped (pid $pid)"
}

# Cancel what is still queued or running on the cluster's partition (after an interrupted
# run), so that no job outlives the daemons; then slurmd (it runs the jobs), the controller
# and the authentication daemon.
if [ -s "$STATE_DIR/slurmctld.pid" ] && kill -0 "$(cat "$STATE_DIR/slurmctld.pid")" 2>/dev/null; then
  if [ -n "$(squeue --noheader --partition=debug --format=%i 2>/dev/null)" ]; then
    echo "Cancelling the jobs left on partition debug"
    scancel --partition=debug || status=1
    for _ in $(seq 1 30); do
      [ -z "$(squeue --noheader --partition=debug --states=PENDING,RUNNING,COMPLETING --format=%i 2>/dev/null)" ] && break
      sleep 1
    done
  fi
fi
stop slurmd slurmd.pid
stop slurmctld slurmctld.pid
stop munged munge/munged.pid
exit $status
