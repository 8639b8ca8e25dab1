# cluster.sh: a private single-node Slurm cluster (munged, slurmctld, slurmd)
# under a temporary directory, for the Slurm tests. Source it, then
#   cluster_start DIR   # starts the three daemons; exports SLURM_CONF; returns 1 with the reason on stderr
#   cluster_stop DIR    # cancels its jobs and stops exactly the daemons it started, by PID
# Nothing outside DIR is touched (not /etc/slurm, /etc/munge or /run/munge).
# Facts this relies on: the munge socket directory must be mode 0711; AuthInfo=socket=PATH reaches
# daemons and clients; clients need SLURM_CONF; no cgroups here (proctrack/linuxproc, task/none);
# cred_expire also sets the delay before a requeued task may start again (10 gives ~12 s).
# OverSubscribe=FORCE:4: up to four tasks per core, so the tests' tasks run side by side.

_cl_alive() { # PIDFILE NAME: that process is alive and is that daemon
  local pid
  [ -s "$1" ] || return 1
  pid=$(cat "$1" 2>/dev/null) || return 1
  [ -r "/proc/$pid/cmdline" ] && tr '\0' ' ' <"/proc/$pid/cmdline" | grep -q -- "$2" && ! grep -q '^State:[[:space:]]*Z' "/proc/$pid/status" 2>/dev/null
}

_cl_conf() { # DIR HOST CTLD_PORT SLURMD_PORT NODE_LINE
  cat <<CONF
ClusterName=colonytest
SlurmctldHost=$2(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$3
SlurmdPort=$4
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$1/munge/munge.socket.2,cred_expire=10
StateSaveLocation=$1/state
SlurmdSpoolDir=$1/spool/slurmd-%n
SlurmctldPidFile=$1/run/slurmctld.pid
SlurmdPidFile=$1/run/slurmd.pid
SlurmctldLogFile=$1/log/slurmctld.log
SlurmdLogFile=$1/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$1/log/jobcomp.log
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0,sched_interval=2,bf_interval=1
KillWait=10
MinJobAge=600
MaxArraySize=10001
MailProg=/bin/true
$5
PartitionName=debug Nodes=$2 Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE:4
CONF
}

cluster_start() {
  local dir=$1 host b node mem cpus
  for b in munged mungekey slurmctld slurmd sinfo sbatch scontrol squeue scancel; do
    command -v "$b" >/dev/null || { echo "cluster: $b not found (tools/setup installs slurm-wlm and munge)" >&2; return 1; }
  done
  [ "$(id -u)" = 0 ] || { echo "cluster: the test cluster runs its daemons as root (SlurmUser=root); run as root" >&2; return 1; }
  mkdir -p "$dir"/{state,spool,log,run,munge} || return 1
  chmod 0711 "$dir" # munged wants every directory above its socket searchable by all
  host=$(hostname -s)
  chmod 0711 "$dir/munge"
  mungekey --create --keyfile="$dir/munge/munge.key" >/dev/null 2>&1 || { echo "cluster: mungekey failed" >&2; return 1; }
  chmod 0600 "$dir/munge/munge.key"
  munged --socket="$dir/munge/munge.socket.2" --key-file="$dir/munge/munge.key" --pid-file="$dir/munge/munged.pid" \
         --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" \
    || { echo "cluster: munged failed: $(tail -3 "$dir/munge/munged.log" 2>/dev/null)" >&2; return 1; }
  for _ in $(seq 50); do [ -S "$dir/munge/munge.socket.2" ] && break; sleep 0.1; done
  # the node as slurmd sees it, with its memory at 90 %
  cpus=$(nproc)
  mem=$(awk '/^MemTotal:/{print int($2/1024*0.9)}' /proc/meminfo)
  node=$(slurmd -C 2>/dev/null | head -1)
  if [[ "$node" == NodeName=* ]]; then
    node=$(sed -e "s/^NodeName=[^ ]*/NodeName=$host/" -e "s/RealMemory=[0-9]*/RealMemory=$mem/" <<<"$node")
  else
    node="NodeName=$host CPUs=$cpus RealMemory=$mem"
  fi
  node="$node NodeAddr=127.0.0.1 NodeHostname=$host State=UNKNOWN"
  # ports of our own, so clusters of other test runs on this machine do not meet
  local port=$((20000 + (RANDOM % 2000) * 2))
  _cl_conf "$dir" "$host" "$port" "$((port + 1))" "$node" >"$dir/slurm.conf"
  mkdir -p "$dir/spool/slurmd-$host"
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -i -f "$SLURM_CONF" || { echo "cluster: slurmctld failed: $(tail -5 "$dir/log/slurmctld.log")" >&2; return 1; }
  slurmd -f "$SLURM_CONF" || { echo "cluster: slurmd failed: $(tail -5 "$dir/log/slurmd.log")" >&2; return 1; }
  local deadline=$((SECONDS + 60))
  until [ "$(sinfo -h -n "$host" -o %T 2>/dev/null)" = idle ]; do
    _cl_alive "$dir/run/slurmctld.pid" slurmctld || { echo "cluster: slurmctld died: $(tail -5 "$dir/log/slurmctld.log")" >&2; return 1; }
    _cl_alive "$dir/run/slurmd.pid" slurmd || { echo "cluster: slurmd died: $(tail -5 "$dir/log/slurmd.log")" >&2; return 1; }
    [ $SECONDS -lt $deadline ] || { echo "cluster: the node never became idle: $(sinfo 2>&1 | tail -2; tail -3 "$dir/log/slurmctld.log")" >&2; return 1; }
    sleep 0.2
  done
}

cluster_stop() {
  local dir=$1 f name pid
  [ -f "$dir/slurm.conf" ] || return 0
  export SLURM_CONF=$dir/slurm.conf
  if _cl_alive "$dir/run/slurmctld.pid" slurmctld; then
    local ids; ids=$(squeue -h -o %A 2>/dev/null | sort -u)
    [ -n "$ids" ] && scancel --quiet $ids 2>/dev/null
    for _ in $(seq 100); do [ -z "$(squeue -h -t R,CG -o %A 2>/dev/null)" ] && break; sleep 0.1; done
  fi
  for f in run/slurmd.pid:slurmd run/slurmctld.pid:slurmctld munge/munged.pid:munged; do
    name=${f##*:}; f=$dir/${f%%:*}
    _cl_alive "$f" "$name" || continue
    pid=$(cat "$f")
    kill -TERM "$pid" 2>/dev/null
    for _ in $(seq 100); do _cl_alive "$f" "$name" || break; sleep 0.1; done
    _cl_alive "$f" "$name" && kill -KILL "$pid" 2>/dev/null
  done
}
