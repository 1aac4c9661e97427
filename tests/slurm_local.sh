# A single-node Slurm on this machine, for tests (sourced; bash). As root: a munge key, munged
# as the munge user, slurmctld and slurmd with a slurm.conf, state, spool, pid and log files all
# under $SLURM_LOCAL_DIR, one node with CPUs=2 (../shared/ENGINEERING.md has the recipe).
# slurm_local_start returns 77 (the skip code) when this cannot run here; slurm_local_stop
# stops the daemons by their pid files.
slurm_local_skip() { echo "SKIP: $*" >&2; return 77; }

slurm_local_start() {
  local d=$SLURM_LOCAL_DIR b
  [ "$(id -u)" -eq 0 ] || { slurm_local_skip "not root"; return; }
  for b in mungekey munged slurmctld slurmd sbatch sinfo scontrol runuser; do
    command -v "$b" >/dev/null || { slurm_local_skip "$b is not installed (tools/setup.sh installs slurm-wlm and munge)"; return; }
  done
  id munge >/dev/null 2>&1 || { slurm_local_skip "no munge user"; return; }
  # munged wants its key in a folder only it reads, its socket in one everyone can enter.
  mkdir -p "$d/munge" "$d/munge-run" "$d/state" "$d/spool" && chmod 755 "$d" "$d/munge-run" &&
    chown munge: "$d/munge" "$d/munge-run" && chmod 700 "$d/munge" || return 1
  runuser -u munge -- test -x "$d/munge" || { slurm_local_skip "the munge user cannot enter $d (a parent folder is closed)"; return; }
  runuser -u munge -- mungekey -c -k "$d/munge/munge.key" || { slurm_local_skip "mungekey failed"; return; }
  runuser -u munge -- munged --key-file="$d/munge/munge.key" --socket="$d/munge-run/munge.socket" \
    --pid-file="$d/munge-run/munged.pid" --log-file="$d/munge/munged.log" --seed-file="$d/munge/munged.seed" ||
    { slurm_local_skip "munged did not start: $(tail -n 3 "$d/munge/munged.log" 2>/dev/null)"; return; }
  # Ports of our own, so that a second test (or a real Slurm) on this machine does not collide.
  local port=$(( 20000 + (RANDOM % 20000) * 2 )) host
  host=$(hostname -s)
  export SLURM_CONF=$d/slurm.conf
  cat >"$SLURM_CONF" <<CONF
ClusterName=nacretest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$(( port + 1 ))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$d/munge-run/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/slurmctld.log
SlurmdLogFile=$d/slurmd.log
NodeName=nacre NodeHostname=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
PartitionName=test Nodes=nacre Default=YES MaxTime=INFINITE State=UP
CONF
  slurmctld -f "$SLURM_CONF" || { slurm_local_skip "slurmctld did not start: $(tail -n 3 "$d/slurmctld.log" 2>/dev/null)"; return; }
  slurmd -f "$SLURM_CONF" -N nacre || { slurm_local_skip "slurmd did not start: $(tail -n 3 "$d/slurmd.log" 2>/dev/null)"; return; }
  local i
  for i in $(seq 1 ${SLURM_LOCAL_TIMEOUT:-30}); do
    [ "$(sinfo -h -n nacre -o %t 2>/dev/null)" = idle ] && return 0
    sleep 1
  done
  slurm_local_skip "the node did not come up in ${SLURM_LOCAL_TIMEOUT:-30} s: $(tail -n 3 "$d/slurmctld.log" "$d/slurmd.log" 2>/dev/null)"
}

slurm_local_stop() {
  local d=$SLURM_LOCAL_DIR f pid i
  for f in "$d/slurmd.pid" "$d/slurmctld.pid" "$d/munge-run/munged.pid"; do
    [ -s "$f" ] || continue
    pid=$(cat "$f")
    kill "$pid" 2>/dev/null || continue
    for i in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  done
}
