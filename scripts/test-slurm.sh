#!/usr/bin/env bash
# Runs docs/batch.md's CPU-only Slurm array job, as written, on a one-node Slurm cluster started
# here on localhost, and checks that the shards' outputs equal an unsharded run.
#
#   scripts/test-slurm.sh [SHADELAB] [SCRATCH]   (default: build/bin/shadelab, a temporary folder)
#
# Needs Debian's slurm-wlm and munge (apt-get install slurm-wlm munge) and root (slurmd starts
# jobs as their user). Everything the cluster needs is written to one temporary folder: a munge
# key and socket, slurm.conf with ports of its own, the controller's state and the node's spool,
# so it touches no system configuration and can run beside a real munged or Slurm. Every daemon
# it starts is stopped on exit (trap), whatever happens. Exit status: 0 passed, 1 failed,
# 77 skipped (no Slurm, or not root; CTest's SKIP_RETURN_CODE).
#
# The node runs without cgroups (proctrack/linuxproc, task/none, no accounting), so it works in a
# container; it is declared with as many CPUs as the recipe's tasks ask (SlurmdParameters=
# config_overrides) so that the documented --cpus-per-task fits on any machine.
set -euo pipefail

here=$(cd "$(dirname "$0")/.." && pwd)
exe=$(realpath "${1:-$here/build/bin/shadelab}")
recipes="$here/tests/batch_recipes.py"
timeout_s=${SLURM_TEST_TIMEOUT:-150} # for the array job to finish

skip() { echo "test-slurm: SKIPPED: $*"; exit 77; }
command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null ||
  skip "slurmctld, slurmd or munged not installed (apt-get install slurm-wlm munge)"
[ "$(id -u)" -eq 0 ] || skip "slurmd must run as root"
[ -x "$exe" ] || { echo "test-slurm: no shadelab binary at $exe" >&2; exit 1; }

tmp=$(mktemp -d /tmp/shadelab-slurm.XXXXXX)
scratch=${2:-$tmp/work}
pids=() # the daemons, read from their pid files

# The job steps and their processes of this cluster: they carry its SLURM_CONF (slurmd passes its
# environment to slurmstepd, sbatch the submitter's to the job), and are slurmstepd or in a job.
cluster_processes() {
  local environ pid
  for environ in /proc/[0-9]*/environ; do
    pid=${environ#/proc/}
    pid=${pid%/environ}
    { tr '\0' '\n' <"$environ"; } 2>/dev/null | grep -qx "SLURM_CONF=$tmp/slurm.conf" || continue
    if [ "$(cat /proc/"$pid"/comm 2>/dev/null)" = slurmstepd ] ||
      { tr '\0' '\n' <"$environ"; } 2>/dev/null | grep -q '^SLURM_JOB_ID='; then
      echo "$pid"
    fi
  done
}

stop() {
  local status=$?
  # Jobs first, so that their steps end while slurmd is there to see it.
  if [ -s "$tmp/run/slurmctld.pid" ]; then
    scancel --quiet --full --user="$(id -un)" 2>/dev/null || true
    for _ in $(seq 50); do
      squeue -h 2>/dev/null | grep -q . || break
      sleep 0.2
    done
  fi
  for name in slurmd slurmctld munged; do
    [ -s "$tmp/run/$name.pid" ] && pids+=("$(cat "$tmp/run/$name.pid")")
  done
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do # up to 5 s each, then for good
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  for pid in $(cluster_processes); do kill -9 "$pid" 2>/dev/null || true; done
  if [ "$status" -ne 0 ] && [ "$status" -ne 77 ]; then
    for log in "$tmp"/log/*.log "$scratch"/logs/*.log; do
      [ -f "$log" ] && { echo "--- $log"; tail -n 20 "$log"; }
    done
  fi
  rm -rf "$tmp"
  exit "$status"
}
trap stop EXIT
trap 'exit 1' INT TERM

# munged refuses a socket folder that is not world-executable, and a key others can read.
mkdir -p "$tmp/run" "$tmp/log" "$tmp/state" "$tmp/spool" "$tmp/key"
chmod 755 "$tmp" "$tmp/run"
chmod 700 "$tmp/key"
dd if=/dev/urandom of="$tmp/key/munge.key" bs=1024 count=1 status=none
chmod 600 "$tmp/key/munge.key"
munged --socket="$tmp/run/munge.sock" --key-file="$tmp/key/munge.key" \
  --pid-file="$tmp/run/munged.pid" --log-file="$tmp/log/munged.log" --seed-file="$tmp/key/seed"

# The recipe, and the CPUs its tasks ask for.
script=$(python3 "$recipes" extract slurm-cpu)
cpus_per_task=$(sed -n 's/^#SBATCH --cpus-per-task=\([0-9]*\).*/\1/p' <<<"$script")
node_cpus=$(nproc)
[ "${cpus_per_task:-1}" -le "$node_cpus" ] || node_cpus=$cpus_per_task
node=$(hostname -s)
# Ports of its own, apart from a real Slurm's 6817/6818 and (by the process id) from another run.
port=${SLURM_TEST_PORT:-$((16817 + 2 * ($$ % 1000)))}
export SLURM_CONF="$tmp/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=shadelabtest
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/run/munge.sock
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SlurmdParameters=config_overrides
NodeName=$node NodeAddr=127.0.0.1 CPUs=$node_cpus State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld
slurmd
for _ in $(seq 100); do # the node registers within a few seconds
  sinfo -h -N -o %t 2>/dev/null | grep -qx idle && break
  sleep 0.2
done
sinfo -h -N -o %t | grep -qx idle || { echo "test-slurm: the node is not idle:"; sinfo -N; exit 1; }

python3 "$recipes" setup --exe "$exe" --dir "$scratch" # jobs.json, bin/shadelab, whole/
cd "$scratch"
printf '%s\n' "$script" >render.sbatch
mkdir -p logs
start=$(date +%s)
PATH="$scratch/bin:$PATH" SHADELAB_VALIDATION=1 sbatch --parsable render.sbatch >job_id
job=$(cut -d';' -f1 job_id)
while squeue -h -j "$job" 2>/dev/null | grep -q .; do
  [ $(($(date +%s) - start)) -lt "$timeout_s" ] || { echo "test-slurm: job $job still queued after ${timeout_s} s"; squeue; exit 1; }
  sleep 0.5
done
echo "test-slurm: array job $job finished in $(($(date +%s) - start)) s"

# Each array task: COMPLETED with exit status 0 (the controller keeps finished jobs for
# MinJobAge, 300 s, and there is no accounting database for sacct).
tasks=$(scontrol -o show job "$job" | grep -o 'ArrayTaskId=[0-9]* .*JobState=[A-Z_]* .*ExitCode=[0-9:]*' |
  sed 's/^ArrayTaskId=\([0-9]*\) .*JobState=\([A-Z_]*\) .*ExitCode=\([0-9:]*\)$/\1 \2 \3/' | sort -n)
shards=$(sed -n 's/^#SBATCH --array=0-\([0-9]*\).*/\1/p' render.sbatch)
shards=$((shards + 1))
echo "$tasks"
[ "$(wc -l <<<"$tasks")" -eq "$shards" ] || { echo "test-slurm: expected $shards tasks"; exit 1; }
if grep -qv ' COMPLETED 0:0$' <<<"$tasks"; then
  echo "test-slurm: a task did not complete with exit status 0"; exit 1
fi
for i in $(seq 0 $((shards - 1))); do
  grep -q "^summary: results/summary-shard-$i-of-$shards.json$" logs/"${job}_$i".log ||
    { echo "test-slurm: logs/${job}_$i.log does not name its summary"; exit 1; }
done
python3 "$recipes" compare --dir "$scratch" --shards "$shards"
echo "test-slurm: passed in $(($(date +%s) - start)) s"
