#!/usr/bin/env python3
"""Verdict latency of live detection: `foresight replay --rate 1` of recorded runs (frames at
120 Hz a body, as the tracking system sent them) piped into `foresight detect --follow`, for 1
and 4 bodies, with the minimal and raycast presets at 100 rollouts. Each window record's
verdict_latency_s is the time from reading the frame that closed the window to writing the
record. Writes bench/results/live_latency.json and .md.

usage: bench/live/latency.py [--foresight build/foresight] [--seconds 60]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def recorded_runs():
    runs = []
    for name in ("fault_at_60s_a", "fault_at_60s_b", "healthy_a", "healthy_b"):
        for base in (os.path.join(ROOT, "data/sample/long"),
                     os.path.join(ROOT, "../shared/data/recorded/long")):
            p = os.path.join(base, name + ".tracking.csv")
            if os.path.exists(p):
                runs.append(p)
                break
    return runs


def pose_rows(foresight, run, tmp):
    out = os.path.join(tmp, os.path.basename(run) + ".poses.csv")
    subprocess.run([foresight, "track", "--tracking", run, "--body", "epuck", "--out", out],
                   check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        next(f)
        return [line.strip().split(",") for line in f if line.strip()]


def four_body_stream(foresight, runs, seconds, tmp):
    lines = []
    for k in range(4):
        shift = 0.37 * (k // len(runs))
        for t, x, y, th in pose_rows(foresight, runs[k % len(runs)], tmp):
            t = float(t) + shift
            if t <= seconds:
                lines.append((t, k, f"{t:.6f},robot{k},{x},{y},{th}\n"))
    lines.sort()
    path = os.path.join(tmp, "four.csv")
    with open(path, "w") as f:
        f.write("t_s,body,x_m,y_m,heading_rad\n")
        f.writelines(l for _, _, l in lines)
    return path


def one_body_stream(foresight, run, seconds, tmp):
    path = os.path.join(tmp, "one.csv")
    with open(path, "w") as f:
        f.write("t_s,body,x_m,y_m,heading_rad\n")
        for t, x, y, th in pose_rows(foresight, run, tmp):
            if float(t) <= seconds:
                f.write(f"{t},epuck,{x},{y},{th}\n")
    return path


def measure(foresight, stream, fidelity):
    cmd = (f"'{foresight}' replay --tracking '{stream}' --rate 1 | '{foresight}' detect --follow "
           f"--tracking - --body all --fidelity {fidelity} --samples 100 --period 10 --json")
    out = subprocess.run(["/bin/sh", "-c", cmd], check=True, capture_output=True, text=True).stdout
    recs = [json.loads(l) for l in out.splitlines()]
    lat = [r["verdict_latency_s"] for r in recs if r.get("event") == "window"]
    return lat


def summary_ms(latencies_s):
    """{windows, median_ms, p95_ms, max_ms} of delays given in seconds (p95: the value below
    which 95 % of them lie, the nearest rank)."""
    lat_ms = sorted(1000.0 * x for x in latencies_s)
    return {"windows": len(lat_ms), "median_ms": statistics.median(lat_ms),
            "p95_ms": lat_ms[min(len(lat_ms) - 1, int(0.95 * len(lat_ms)))],
            "max_ms": lat_ms[-1]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--foresight", default=os.path.join(ROOT, "build/foresight"))
    ap.add_argument("--seconds", type=float, default=60.0)
    a = ap.parse_args()
    runs = recorded_runs()
    with open("/proc/loadavg") as f:
        load = f.read().split()[0]
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        streams = {1: one_body_stream(a.foresight, runs[0], a.seconds, tmp),
                   4: four_body_stream(a.foresight, runs, a.seconds, tmp)}
        for fidelity in ("minimal", "raycast"):
            for bodies in (1, 4):
                lat = measure(a.foresight, streams[bodies], fidelity)
                r = {"fidelity": fidelity, "bodies": bodies, **summary_ms(lat)}
                results.append(r)
                print(json.dumps(r), flush=True)
    os.makedirs(os.path.join(ROOT, "bench/results"), exist_ok=True)
    doc = {"load_average_1min": float(load), "nproc": os.cpu_count(), "seconds": a.seconds,
           "runs": [os.path.basename(r) for r in runs], "results": results}
    with open(os.path.join(ROOT, "bench/results/live_latency.json"), "w") as f:
        json.dump(doc, f, indent=1)
    with open(os.path.join(ROOT, "bench/results/live_latency.md"), "w") as f:
        f.write(f"Verdict latency of `detect --follow` (100 rollouts, period 10 s, frames at "
                f"120 Hz a body from `replay --rate 1`, {a.seconds:g} s of stream; load "
                f"average {load} at the start, {os.cpu_count()} cores). Made by "
                f"`bench/live/latency.py`.\n\n")
        f.write("| fidelity | bodies | windows | median ms | p95 ms | max ms |\n|---|---|---|---|---|---|\n")
        for r in results:
            f.write(f"| {r['fidelity']} | {r['bodies']} | {r['windows']} | {r['median_ms']:.2f} | "
                    f"{r['p95_ms']:.2f} | {r['max_ms']:.2f} |\n")


if __name__ == "__main__":
    sys.exit(main())
