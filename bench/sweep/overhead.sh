#!/usr/bin/env bash
# The cost of running a sweep as many processes (issue 16's targets): 1 000 small jobs (minimal,
# 20 rollouts, the detector over the sample's recorded 120 s long run, seeds 1..1000), timed
#   serial   one process running every job (sweep run --all): the work itself;
#   each     one process a job, one after another (GNU parallel -j1): work + start-up a job;
#   chunk    one process a chunk of 50 jobs (-j1 --chunk 50);
#   each2    one process a job on 2 slots (GNU parallel -j2), and chunk2 likewise.
# Prints the overhead a job over the serial run and the speed-up of 2 slots, as JSON on stdout.
# Usage: bench/sweep/overhead.sh [FORESIGHT] [JOBS]   (defaults: build/foresight, 1000)
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
fs=$(realpath "${1:-$repo/build/foresight}")
n=${2:-1000}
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
chunks=$(((n + 49) / 50 - 1))
timed() {  # name command...: prints "name start_s end_s" (wall clock)
  local name=$1; shift
  local t0=$EPOCHREALTIME
  "$@" >/dev/null
  echo "$name $t0 $EPOCHREALTIME"
}
{
  timed serial "$fs" sweep run "$work/jobs.jsonl" --all --results "$work/r_serial"
  timed each parallel --will-cite -j1 "$fs" sweep run "$work/jobs.jsonl" --results "$work/r_each" --job {} ::: $(seq 0 $last)
  timed chunk parallel --will-cite -j1 "$fs" sweep run "$work/jobs.jsonl" --results "$work/r_chunk" --chunk 50 --job {} ::: $(seq 0 $chunks)
  timed each2 parallel --will-cite -j2 "$fs" sweep run "$work/jobs.jsonl" --results "$work/r_each2" --job {} ::: $(seq 0 $last)
  timed chunk2 parallel --will-cite -j2 "$fs" sweep run "$work/jobs.jsonl" --results "$work/r_chunk2" --chunk 50 --job {} ::: $(seq 0 $chunks)
  timed version_x100 bash -c "for i in \$(seq 100); do '$fs' --version; done"
} >"$work/times.txt"
for d in r_each r_chunk r_each2 r_chunk2; do diff -rq "$work/r_serial" "$work/$d" >/dev/null || { echo "$d differs" >&2; exit 1; }; done
python3 - "$work/times.txt" "$n" "$(nproc)" "$(cut -d' ' -f1 /proc/loadavg)" <<'PY'
import json, sys
t = {l.split()[0]: float(l.split()[2]) - float(l.split()[1]) for l in open(sys.argv[1])}
n = int(sys.argv[2])
per = {k: t[k] / n for k in ("serial", "each", "chunk", "each2", "chunk2")}
print(json.dumps({
    "jobs": n, "cores": int(sys.argv[3]), "load_average_1min_before": float(sys.argv[4]),
    "wall_s": {k: round(v, 3) for k, v in t.items()},
    "per_job_ms": {k: round(1000 * v, 3) for k, v in per.items()},
    "command_start_ms": round(1000 * t["version_x100"] / 100, 3),
    "overhead_one_process_a_job": round(per["each"] / per["serial"] - 1, 4),
    "overhead_chunks_of_50": round(per["chunk"] / per["serial"] - 1, 4),
    "speedup_2_slots_one_process_a_job": round(t["each"] / t["each2"], 3),
    "speedup_2_slots_chunks_of_50": round(t["chunk"] / t["chunk2"], 3),
}, indent=2))
PY
