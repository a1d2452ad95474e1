#!/usr/bin/env bash
# The smoke sweep as a real Slurm job array on a single-node cluster started here (munged,
# slurmctld and slurmd on localhost, in a scratch folder, on free ports), through
# scripts/sweep-slurm.sh (tasks of 4 jobs): its results and merged tables equal, byte for byte, those of one
# process running every job. When Slurm cannot be started here (not root, Slurm or munge not
# installed, a daemon that does not come up) the test says why and exits 77, which ctest
# reports as skipped: it is never faked.
# Usage: slurm_test.sh FORESIGHT REPO
set -uo pipefail
fs=$1
repo=$2
skip() { echo "SKIPPED: Slurm cannot be started here: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "not root (slurmd must run as root)"
for p in munged slurmctld slurmd sbatch sinfo; do
  command -v "$p" >/dev/null || [ -x "/usr/sbin/$p" ] || skip "$p is not installed (Debian: slurm-wlm, munge)"
done
export PATH=$PATH:/usr/sbin
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  sleep 0.5
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT
chmod 700 "$work"
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/run"
chmod 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
munged --key-file="$work/munge/munge.key" --socket="$work/munge/munge.socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/munged.seed" --force 2>"$work/munge/start.err" ||
  skip "munged did not start: $(head -c 300 "$work/munge/start.err")"
pids+=("$(cat "$work/munge/munged.pid")")

port=$((20000 + RANDOM % 20000))
cpus=$(nproc)
cat >"$work/slurm.conf" <<CONF
ClusterName=foresight-test
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/munge.socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
NodeName=localhost CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -f "$SLURM_CONF" -i 2>"$work/ctld.err" || skip "slurmctld did not start: $(tail -c 300 "$work/ctld.err")"
sleep 0.5
[ -f "$work/run/slurmctld.pid" ] && pids+=("$(cat "$work/run/slurmctld.pid")")
slurmd -f "$SLURM_CONF" -N localhost 2>"$work/d.err" || skip "slurmd did not start: $(tail -c 300 "$work/d.err")"
sleep 0.5
[ -f "$work/run/slurmd.pid" ] && pids+=("$(cat "$work/run/slurmd.pid")")
up=0
for _ in $(seq 60); do
  state=$(sinfo -h -N -o %t 2>/dev/null | head -n 1)
  case "$state" in idle*|mix*|alloc*) up=1; break ;; esac
  sleep 0.5
done
[ $up -eq 1 ] || skip "the node did not come up (state '${state:-none}'): $(tail -n 3 "$work/slurmd.log" 2>/dev/null | tr '\n' ' ')"

cd "$work"
"$fs" sweep plan "$repo/examples/sweep/smoke.yaml" --out jobs.jsonl || exit 1
n=$(wc -l <jobs.jsonl)
"$fs" sweep run jobs.jsonl --all --results serial >/dev/null || exit 1
export FORESIGHT=$fs
# Four array tasks of four jobs each (--chunk 4): Slurm takes a few seconds to start a task
# here, which would be most of the test with a task a job.
tasks=$(((n + 3) / 4))
sbatch --wait --quiet --array=0-$((tasks - 1)) --output="$work/task-%a.log" \
  "$repo/scripts/sweep-slurm.sh" jobs.jsonl "$work/slurm" --chunk 4 >/dev/null ||
  { echo "the array failed:"; cat "$work"/task-*.log | head -n 20; exit 1; }
diff -r serial slurm || { echo "the array's results differ from the serial run's"; exit 1; }
"$fs" sweep merge serial --out merged_serial >/dev/null || exit 1
"$fs" sweep merge slurm --out merged_slurm >/dev/null || exit 1
for f in sweep.csv sweep.md sweep.json; do
  cmp "merged_serial/$f" "merged_slurm/$f" || { echo "merged $f differs"; exit 1; }
done
logs=$(ls "$work"/task-*.log | wc -l)
[ "$logs" -eq "$tasks" ] || { echo "expected $tasks array tasks, saw $logs"; exit 1; }
echo "Slurm: a $tasks-task array of $n jobs on a single-node cluster gave the serial run's results and tables"
