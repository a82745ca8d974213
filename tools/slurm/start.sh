#!/usr/bin/env bash
# Bring up a local single-node SLURM cluster (munge, slurmctld, slurmd) on a Debian machine, as
# root, for `make test-cluster` or to try profiles/slurm on one machine. Stop it with
# tools/slurm/stop.sh, which kills the daemons by the pid files this script writes.
#
#   sudo tools/slurm/start.sh         # installs slurm-wlm and munge with apt-get when missing
#
# The cluster has one node (this machine's short hostname) and one partition, `debug`, with
# CPUs = nproc and RealMemory = 85 % of MemTotal, select/cons_tres with CR_Core_Memory, so each
# job gets the CPUs and memory it asks for; task/affinity pins it to those CPUs. It has no
# accounting (no slurmdbd: sacct does not work), MinJobAge=600 so that finished jobs stay
# visible to `squeue --states=all` for 10 minutes (profiles/slurm queries squeue), and a
# job-completion log ($STATE_DIR/jobcomp.log: every finished job with its CPUs, start and end).
#
# It writes /etc/slurm/slurm.conf, where every SLURM command looks, and refuses to replace one
# it did not write. State, logs and pid files live in $DRONEGO_SLURM_STATE
# (default /var/tmp/dronego-slurm). Exits non-zero, with the daemon logs, if the node does not
# become idle or `srun hostname` fails within $DRONEGO_SLURM_WAIT seconds (default 60).
set -euo pipefail

STATE_DIR=${DRONEGO_SLURM_STATE:-/var/tmp/dronego-slurm}
WAIT_S=${DRONEGO_SLURM_WAIT:-60}
CONF=/etc/slurm/slurm.conf
MARK="# Written by DroneGo tools/slurm/start.sh"

die() { echo "tools/slurm/start.sh: $*" >&2; exit 1; }

[ "$(id -u)" = 0 ] || die "must run as root (it installs packages and starts system daemons)"

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null \
  || ! command -v munged >/dev/null || ! command -v sinfo >/dev/null; then
  echo "Installing slurm-wlm and munge (apt-get)"
  apt-get update -q
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends slurm-wlm munge
fi

if [ -f "$CONF" ] && ! head -n 1 "$CONF" | grep -qF "$MARK"; then
  die "$CONF exists and was not written by this script; not replacing it (this script is for a fresh machine)"
fi
if [ -s "$STATE_DIR/slurmctld.pid" ] && kill -0 "$(cat "$STATE_DIR/slurmctld.pid")" 2>/dev/null; then
  die "a cluster from this script is already running (pid file $STATE_DIR/slurmctld.pid); stop it with tools/slurm/stop.sh"
fi

# The node name is the short hostname; slurmctld and slurmd must resolve it.
HOST=$(hostname -s)
if ! getent hosts "$HOST" >/dev/null; then
  echo "127.0.1.1 $HOST $MARK" >> /etc/hosts
  echo "Added $HOST to /etc/hosts (it did not resolve)"
fi

CPUS=$(nproc)
MEM_MB=$(awk '/^MemTotal:/ {printf "%d", $2 / 1024 * 0.85}' /proc/meminfo)

mkdir -p "$STATE_DIR/slurmctld" "$STATE_DIR/slurmd" "$STATE_DIR/munge" /etc/slurm
rm -f "$STATE_DIR"/*.pid "$STATE_DIR"/munge/*.pid
# One job-completion log per cluster start, so that it holds only the jobs of this cluster.
: > "$STATE_DIR/jobcomp.log"
# munged runs as the munge user and writes its pid file there.
chown munge:munge "$STATE_DIR/munge"

# munge: key readable only by the munge user, runtime directory /run/munge.
if [ ! -s /etc/munge/munge.key ]; then
  mkdir -p /etc/munge
  dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
fi
chown munge:munge /etc/munge /etc/munge/munge.key
chmod 0700 /etc/munge
chmod 0400 /etc/munge/munge.key
mkdir -p /run/munge /var/lib/munge /var/log/munge
chown munge:munge /run/munge /var/lib/munge /var/log/munge
chmod 0755 /run/munge

cat > "$CONF" <<EOF
$MARK: a one-node test cluster, no accounting.
ClusterName=dronego
SlurmctldHost=$HOST
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/affinity
ReturnToService=2
SlurmctldPidFile=$STATE_DIR/slurmctld.pid
SlurmdPidFile=$STATE_DIR/slurmd.pid
StateSaveLocation=$STATE_DIR/slurmctld
SlurmdSpoolDir=$STATE_DIR/slurmd
SlurmctldLogFile=$STATE_DIR/slurmctld.log
SlurmdLogFile=$STATE_DIR/slurmd.log
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
# The node's CPUs are counted as cores (one thread each), whatever the hardware reports.
SlurmdParameters=config_overrides
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$STATE_DIR/jobcomp.log
MinJobAge=600
NodeName=$HOST CPUs=$CPUS Boards=1 SocketsPerBoard=1 CoresPerSocket=$CPUS ThreadsPerCore=1 RealMemory=$MEM_MB State=UNKNOWN
PartitionName=debug Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF

echo "Starting munged, slurmctld and slurmd (node $HOST: $CPUS CPUs, $MEM_MB MB; state in $STATE_DIR)"
runuser -u munge -- /usr/sbin/munged --pid-file="$STATE_DIR/munge/munged.pid" \
  || die "munged did not start (see /var/log/munge/munged.log)"
[ -s "$STATE_DIR/munge/munged.pid" ] || die "munged wrote no pid file $STATE_DIR/munge/munged.pid"
for _ in $(seq 1 50); do munge -n </dev/null >/dev/null 2>&1 && break; sleep 0.1; done
munge -n </dev/null | unmunge >/dev/null || die "munge does not work (see /var/log/munge/munged.log)"
# -c: a clean start (no saved jobs or node states from an earlier cluster).
slurmctld -c
slurmd -c

show_logs() {
  for f in slurmctld.log slurmd.log; do
    echo "--- $STATE_DIR/$f (last 20 lines)" >&2
    tail -n 20 "$STATE_DIR/$f" >&2 || true
  done
}

deadline=$((SECONDS + WAIT_S))
state=""
while [ $SECONDS -lt $deadline ]; do
  state=$(sinfo --noheader --nodes="$HOST" --format=%T 2>/dev/null || true)
  [ "$state" = idle ] && break
  sleep 1
done
if [ "$state" != idle ]; then
  show_logs
  die "node $HOST is '${state:-not reported}' after ${WAIT_S} s, expected idle"
fi
if ! out=$(timeout "$WAIT_S" srun --nodes=1 --ntasks=1 hostname 2>&1) || [ "$out" != "$HOST" ]; then
  show_logs
  die "'srun hostname' failed or printed '$out' instead of '$HOST'"
fi
sinfo --Node --long
echo "SLURM is up: srun hostname -> $out. Stop it with tools/slurm/stop.sh"
