#!/usr/bin/env bash
# The cost of running a sweep as many processes (issue 16's targets): N small jobs (minimal, 20
# rollouts, the detector over the sample's recorded 120 s long run, seeds 1..N), timed
#   serial   one process running every job (sweep run --job 0-(N-1)): the work itself;
#   each     one process a job through GNU parallel -j1: work + start-up + parallel's own cost;
#   chunk50  one process a chunk of 50 jobs (parallel -j1 --chunk 50), chunk100 likewise;
#   chunk25_2slots  chunks of 25 on 2 slots (parallel -j2), against chunk25 on one.
# The configurations run in turn, REPS rounds (interleaved, so that a drift of the machine's
# speed falls on all of them); each figure is the median over the rounds. Prints JSON.
# Usage: bench/sweep/overhead.sh [FORESIGHT] [JOBS] [REPS]   (defaults: build/foresight, 200, 3)
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
fs=$(realpath "${1:-$repo/build/foresight}")
n=${2:-200}
reps=${3:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
{
  echo "sweep: overhead"
  echo "axes:"
  echo "  fidelity: [minimal]"
  echo "  samples: [20]"
  printf "  seed: [1"; for k in $(seq 2 "$n"); do printf ", %d" "$k"; done; echo "]"
  echo "  run:"
  echo "    - {file: $repo/data/sample/long/fault_at_60s_a.tracking.csv, fault_onset_s: 60}"
} >"$work/spec.yaml"
"$fs" sweep plan "$work/spec.yaml" --out "$work/jobs.jsonl" >/dev/null
last=$((n - 1))
timed() {  # name command...: prints "name start_s end_s" (wall clock)
  local name=$1; shift
  local t0=$EPOCHREALTIME
  "$@" >/dev/null
  echo "$name $t0 $EPOCHREALTIME"
}
chunks() { seq 0 $(((n + $1 - 1) / $1 - 1)); }
jobs=$work/jobs.jsonl
p=(parallel --will-cite)
r=$work/r
for _ in $(seq "$reps"); do  # each run into a fresh results folder
  rm -rf "$r"_*
  timed serial "$fs" sweep run "$jobs" --results "$r"_serial --job "0-$last"
  timed each "${p[@]}" -j1 "$fs" sweep run "$jobs" --results "$r"_each --job {} ::: $(seq 0 $last)
  timed chunk50 "${p[@]}" -j1 "$fs" sweep run "$jobs" --results "$r"_chunk50 --chunk 50 --job {} ::: $(chunks 50)
  timed chunk100 "${p[@]}" -j1 "$fs" sweep run "$jobs" --results "$r"_chunk100 --chunk 100 --job {} ::: $(chunks 100)
  timed chunk25 "${p[@]}" -j1 "$fs" sweep run "$jobs" --results "$r"_chunk25 --chunk 25 --job {} ::: $(chunks 25)
  timed chunk25_2slots "${p[@]}" -j2 "$fs" sweep run "$jobs" --results "$r"_chunk25_2 --chunk 25 --job {} ::: $(chunks 25)
  timed version_x100 bash -c "for i in \$(seq 100); do '$fs' --version; done"
done >"$work/times.txt"
for d in each chunk50 chunk100 chunk25 chunk25_2; do
  diff -rq "$r"_serial "$r"_$d >/dev/null || { echo "$d differs from the serial run" >&2; exit 1; }
done
python3 - "$work/times.txt" "$n" "$reps" "$(nproc)" <<'PY'
import json, statistics, sys
runs = {}
for line in open(sys.argv[1]):
    name, t0, t1 = line.split()
    runs.setdefault(name, []).append(float(t1) - float(t0))
n, reps, cores = int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
wall = {k: statistics.median(v) for k, v in runs.items()}
per_ms = {k: 1000 * v / n for k, v in wall.items() if k != "version_x100"}
print(json.dumps({
    "jobs": n, "rounds": reps, "cores": cores,
    "median_wall_s": {k: round(v, 3) for k, v in wall.items()},
    "per_job_ms": {k: round(v, 3) for k, v in per_ms.items()},
    "command_start_ms": round(1000 * wall["version_x100"] / 100, 3),
    "overhead_a_process_a_job": round(wall["each"] / wall["serial"] - 1, 4),
    "overhead_chunks_of_50": round(wall["chunk50"] / wall["serial"] - 1, 4),
    "overhead_chunks_of_100": round(wall["chunk100"] / wall["serial"] - 1, 4),
    "speedup_2_slots_chunks_of_25": round(wall["chunk25"] / wall["chunk25_2slots"], 3),
}, indent=2))
PY
