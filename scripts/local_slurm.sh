#!/usr/bin/env bash
# A private one-node Slurm cluster on this machine, for trying `wbmppi sweep --executor slurm` and
# for its test: munged, slurmctld and slurmd from Debian's munge and slurm-wlm, every file (key,
# sockets, state, logs, slurm.conf) under one folder, nothing of the system's configuration used.
#
#   scripts/local_slurm.sh start DIR   # prints the line to eval: export SLURM_CONF=DIR/slurm.conf
#   scripts/local_slurm.sh stop DIR
#
# Needs root (slurmd runs jobs as their submitting user). The daemons listen on loopback ports
# (WBMPPI_SLURM_PORT, default 16817, and the next one); run it inside a private network namespace
# (`unshare -n`, as tests/slurm_sweep_test.sh does) to keep even those off the host's loopback.
set -euo pipefail

cmd=${1:-}
dir=${2:-}
[ -n "$cmd" ] && [ -n "$dir" ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }

stop() {
  for d in slurmd slurmctld munged; do
    [ -f "$dir/$d.pid" ] || continue
    pid=$(cat "$dir/$d.pid")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$dir/$d.pid"
  done
}

if [ "$cmd" = stop ]; then
  stop
  exit 0
fi
[ "$cmd" = start ] || { echo "$0: unknown command '$cmd' (start, stop)" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "$0: needs root (slurmd starts jobs as their user)" >&2; exit 1; }
for b in munged slurmctld slurmd sbatch squeue; do
  command -v "$b" >/dev/null || [ -x "/usr/sbin/$b" ] ||
    { echo "$0: $b not found (scripts/setup.sh installs munge and slurm-wlm)" >&2; exit 1; }
done
export PATH="$PATH:/usr/sbin"

mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
trap 'echo "$0: start failed; logs in $dir" >&2; stop' ERR

# munge: its key, socket and state in a folder owned by the munge user (munged checks that).
id munge >/dev/null 2>&1 || { echo "$0: no user 'munge' (is the munge package installed?)" >&2; exit 1; }
chmod 755 "$dir"
mkdir -p "$dir/munge"
dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
chown -R munge:munge "$dir/munge"
chmod 700 "$dir/munge"
chmod 400 "$dir/munge/munge.key"
chmod 711 "$dir/munge"  # clients (slurmctld, slurmd, sbatch) reach the socket inside
socket="$dir/munge/munge.socket"
su -s /bin/sh munge -c "munged --key-file='$dir/munge/munge.key' --socket='$socket' \
  --pid-file='$dir/munge/munged.pid' --log-file='$dir/munge/munged.log' \
  --seed-file='$dir/munge/munged.seed'"
for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
cp "$dir/munge/munged.pid" "$dir/munged.pid"

port=${WBMPPI_SLURM_PORT:-16817}
host=$(hostname -s)
mkdir -p "$dir/state" "$dir/spool"
cat >"$dir/slurm.conf" <<EOF
# written by scripts/local_slurm.sh: one node ($host), every path under $dir
ClusterName=wbmppi-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -c -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF" -N "$host"
for _ in $(seq 150); do
  state=$(sinfo -h -N -o "%T" 2>/dev/null | head -n1 || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || { echo "$0: node not idle after 30 s (state '$state')" >&2; false; }
trap - ERR
echo "export SLURM_CONF=$SLURM_CONF"
