#!/usr/bin/env bash
# The smoke sweep through GNU parallel on 2 slots (a job each, and chunks of 4 jobs) gives the
# same result files and merged tables, byte for byte, as one process running every job; a
# second submission runs nothing; jobs whose results were lost run again, and only they.
# Usage: parallel_test.sh FORESIGHT REPO
set -euo pipefail
fs=$1
repo=$2
command -v parallel >/dev/null || { echo "GNU parallel is not installed (Debian: parallel)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$fs" sweep plan "$repo/examples/sweep/smoke.yaml" --out jobs.jsonl
n=$(wc -l <jobs.jsonl)
[ "$n" -eq 16 ] || { echo "expected 16 jobs, got $n"; exit 1; }

"$fs" sweep run jobs.jsonl --all --results serial >/dev/null
parallel --will-cite -j2 "$fs" sweep run jobs.jsonl --results each --job {} ::: $(seq 0 $((n - 1))) >/dev/null
parallel --will-cite -j2 "$fs" sweep run jobs.jsonl --results chunked --chunk 4 --job {} ::: 0 1 2 3 >/dev/null
for d in each chunked; do
  diff -r serial "$d" || { echo "results of $d differ from the serial run"; exit 1; }
done
[ "$(ls serial/*.json | wc -l)" -eq $((n + 1)) ] || { echo "expected $n results and sweep.json"; exit 1; }

# Resubmitted: nothing runs again.
# Each run prints "ran N job(s), M already done, ...".
ran_in() { awk '/^ran [0-9]+ job/ { n += $2 } END { print n + 0 }'; }
ran=$(parallel --will-cite -j2 "$fs" sweep run jobs.jsonl --results each --job {} ::: $(seq 0 $((n - 1))) | ran_in)
[ "$ran" -eq 0 ] || { echo "a resubmitted sweep ran $ran jobs again"; exit 1; }
# Lost results (a crashed task): those jobs run again, and the rest are left alone.
lost=$(ls each/*.json | grep -v sweep.json | head -n 3)
rm $lost
ran=$(parallel --will-cite -j2 "$fs" sweep run jobs.jsonl --results each --job {} ::: $(seq 0 $((n - 1))) | ran_in)
[ "$ran" -eq 3 ] || { echo "expected the 3 lost jobs to run again, $ran ran"; exit 1; }
diff -r serial each || { echo "rerun results differ"; exit 1; }

"$fs" sweep merge serial --out merged_serial >/dev/null
"$fs" sweep merge each --out merged_each >/dev/null
for f in sweep.csv sweep.md sweep.json; do
  cmp "merged_serial/$f" "merged_each/$f" || { echo "merged $f differs"; exit 1; }
done
grep -q '^minimal,20,5,left=0.85@60,' merged_serial/sweep.csv || { cat merged_serial/sweep.csv; exit 1; }
[ -s merged_serial/sweep_summary.png ] || { echo "no figure"; exit 1; }
echo "GNU parallel: $n jobs, results and tables equal to the serial run's"
