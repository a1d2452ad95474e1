#!/usr/bin/env bash
# A Slurm job array that runs a sweep: one array task per job (or per chunk of jobs).
#   sbatch --array=0-$((N - 1)) scripts/sweep-slurm.sh JOBS.jsonl RESULTS [sweep run flags]
#   e.g. with chunks of 50 jobs: sbatch --array=0-$(((N + 49) / 50 - 1)) \
#          scripts/sweep-slurm.sh JOBS.jsonl RESULTS --chunk 50
# `foresight sweep run` takes the task's job index from SLURM_ARRAY_TASK_ID. It needs only a
# file system that every node shares (the jobs file, the results folder, and the files the jobs
# name); a task whose result is already there does nothing, so a failed array is resubmitted
# as it is. FORESIGHT names the command when it is not on PATH.
#SBATCH --job-name=foresight-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=foresight-sweep-%A_%a.log
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: sbatch --array=0-N $0 JOBS.jsonl RESULTS [flags]" >&2; exit 2; }
jobs=$1
results=$2
shift 2
exec "${FORESIGHT:-foresight}" sweep run "$jobs" --results "$results" "$@"
