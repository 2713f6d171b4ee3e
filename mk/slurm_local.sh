#!/bin/sh
# A single-node Slurm cluster on this machine, for tests of the job arrays (make test-slurm):
# Debian's slurmctld and slurmd on localhost with a generated slurm.conf, authenticated by a
# private munged, all state, logs and sockets in DIR.
#   slurm_local.sh start DIR    install the packages if missing (apt-get), write DIR/slurm.conf,
#                               start munged, slurmctld and slurmd, wait until the node is idle
#   slurm_local.sh stop DIR     stop the three daemons
# Then point the Slurm commands at it: SLURM_CONF=DIR/slurm.conf sbatch ...
# Needs root (slurmd starts jobs as their user). Ports 16817/16818, or SLURM_LOCAL_PORT and +1.
set -eu
action=${1:?usage: slurm_local.sh start|stop DIR}
dir=${2:?usage: slurm_local.sh start|stop DIR}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
port=${SLURM_LOCAL_PORT:-16817}

stop_daemon() {  # $1 pid file: TERM, then wait up to 10 s for the process to go
  [ -f "$1" ] || return 0
  pid=$(cat "$1")
  kill "$pid" 2>/dev/null || true
  for _ in $(seq 20); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.5
  done
  rm -f "$1"
}

case $action in
stop)
  stop_daemon "$dir/slurmd.pid"
  stop_daemon "$dir/slurmctld.pid"
  stop_daemon "$dir/munge/munged.pid"
  echo "slurm_local: stopped ($dir)"
  exit 0
  ;;
start) ;;
*) echo "usage: slurm_local.sh start|stop DIR" >&2; exit 2 ;;
esac

[ "$(id -u)" -eq 0 ] || { echo "slurm_local: needs root (slurmd runs the jobs)" >&2; exit 1; }
missing=""
for p in slurmctld slurmd slurm-client munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "slurm_local: installing Debian packages:$missing"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing >/dev/null
fi

host=$(hostname)
cpus=$(nproc)
memory=$(awk '/MemTotal/ {print int($2 / 1024 / 2)}' /proc/meminfo)  # half of it, in MB
mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
cat > "$dir/slurm.conf" <<EOF
# written by mk/slurm_local.sh: one node, this machine
ClusterName=sqdrum-local
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldPort=$port
SlurmdPort=$((port + 1))
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
SchedulerType=sched/backfill
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF

# the package's key (created at install) signs the credentials of this munged too
munged --socket="$dir/munge/munge.socket" --pid-file="$dir/munge/munged.pid" \
  --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/seed" --force
slurmctld -f "$dir/slurm.conf"
slurmd -f "$dir/slurm.conf"
for _ in $(seq 60); do
  if SLURM_CONF="$dir/slurm.conf" sinfo -h -o %T 2>/dev/null | grep -qx idle; then
    echo "slurm_local: node $host ($cpus CPUs) idle; SLURM_CONF=$dir/slurm.conf"
    exit 0
  fi
  sleep 1
done
echo "slurm_local: the node did not come up; see $dir/slurmctld.log and $dir/slurmd.log" >&2
exit 1
