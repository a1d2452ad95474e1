#!/usr/bin/env python3
"""Start-up of the command: `foresight predict --fidelity minimal --samples 1 --horizon 0.01`
as a whole process against `foresight --version`, interleaved (A B A B ...), the median wall
time of each and the median of the pair-by-pair ratio. The mesh cache (README) is warm after the
first run; --cold gives each predict a fresh, empty cache. Writes bench/results/startup.json.

usage: bench/startup/startup.py [--foresight build/foresight] [--runs 15] [--cold]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def wall(cmd, env):
    t = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=env)
    return time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--foresight", default=os.path.join(ROOT, "build/foresight"))
    ap.add_argument("--runs", type=int, default=15)
    ap.add_argument("--cold", action="store_true")
    a = ap.parse_args()
    version = [a.foresight, "--version"]
    predict = [a.foresight, "predict", "--fidelity", "minimal", "--samples", "1", "--horizon",
               "0.01", "--pose", "0.2,-0.2,45"]
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, FORESIGHT_CACHE_DIR=cache)
        wall(predict, env)  # warm-up (and the cache filled)
        v, p = [], []
        for i in range(a.runs):
            if a.cold:
                env["FORESIGHT_CACHE_DIR"] = os.path.join(cache, f"cold{i}")
            v.append(wall(version, env))
            p.append(wall(predict, env))
    ratios = [b / c for b, c in zip(p, v)]
    with open("/proc/loadavg") as f:
        load = float(f.read().split()[0])
    r = {"cache": "cold" if a.cold else "warm", "runs": a.runs, "load_average_1min": load,
         "version_median_s": statistics.median(v), "predict_median_s": statistics.median(p),
         "ratio_median": statistics.median(ratios), "ratio_min": min(ratios),
         "ratio_max": max(ratios)}
    print(json.dumps(r))
    out = os.path.join(ROOT, "bench/results/startup.json")
    old = json.load(open(out)) if os.path.exists(out) else {}
    old[r["cache"]] = r
    with open(out, "w") as f:
        json.dump(old, f, indent=1)


if __name__ == "__main__":
    sys.exit(main())
