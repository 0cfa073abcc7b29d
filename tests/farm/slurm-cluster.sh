# A one-node Slurm cluster in a temporary folder, for the farm tests (sourced by bash).
#   cluster_start DIR   starts munged, slurmctld and slurmd with a generated slurm.conf in DIR,
#                       exports SLURM_CONF and waits until the node is idle
#   cluster_stop        stops every daemon cluster_start started, by pid
# Needs root (slurmd runs jobs as their submitter) and tools/install-farm's packages.
# cgroups are avoided (ProctrackType=proctrack/linuxproc, TaskPlugin=task/none), every path is
# under DIR, and the ports are free ones, so a system Slurm or MUNGE on the machine is left alone.

cluster_pids=()

cluster_free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

cluster_start() {
  local dir=$1 node cpus memory ctld_port slurmd_port i
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
  chmod 700 "$dir" "$dir/munge"
  mungekey --create --keyfile="$dir/munge/munge.key" --force >/dev/null
  chmod 400 "$dir/munge/munge.key"
  munged --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/munged.seed" --force
  cluster_pids+=("$(cat "$dir/munge/munged.pid")")

  node=$(hostname -s)
  cpus=$(nproc)
  # slurmd -C reports the node as slurmd sees it; RealMemory must not exceed it.
  memory=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')
  ctld_port=$(cluster_free_port)
  slurmd_port=$(cluster_free_port)
  cat >"$dir/slurm.conf" <<CONF
ClusterName=crossray-test
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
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
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MailProg=/bin/true
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=render Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -f "$SLURM_CONF"
  for i in $(seq 50); do [ -s "$dir/slurmctld.pid" ] && break; sleep 0.1; done
  cluster_pids+=("$(cat "$dir/slurmctld.pid")")
  slurmd -f "$SLURM_CONF"
  for i in $(seq 50); do [ -s "$dir/slurmd.pid" ] && break; sleep 0.1; done
  cluster_pids+=("$(cat "$dir/slurmd.pid")")
  for i in $(seq 300); do
    if [ "$(sinfo -h -n "$node" -o %t 2>/dev/null)" = idle ]; then return 0; fi
    sleep 0.1
  done
  echo "the one-node cluster did not become idle in 30 s; its logs:" >&2
  tail -n 20 "$dir"/log/*.log >&2
  return 1
}

cluster_stop() {
  local pid i
  for pid in "${cluster_pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${cluster_pids[@]}"; do
    for i in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  cluster_pids=()
}
