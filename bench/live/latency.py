#!/usr/bin/env python3
"""Verdict latency of live detection: `foresight replay --rate 1` of recorded runs (frames at
120 Hz a body, as the tracking system sent them) piped into `foresight detect --follow`, for 1
and 4 bodies, with the minimal and raycast presets at 100 rollouts. Each window record's
verdict_latency_s is the time from reading the frame that closed the window to writing the
record. Writes bench/results/live_latency.json and .md.

With --serve: the cost of `detect --follow --serve` instead, on the recorded swarm run
(../shared/data/recorded/swarm/fault_epuck2_at_60s: 5 robots, `--swarm`, minimal, 100 rollouts,
period 5 s, `replay --rate 4`): the verdict latency without --serve, with --serve and no client,
and with --serve and a client reading /events the whole run, the three runs interleaved
--repeats times. Writes bench/results/live_latency_serve.json and .md.

usage: bench/live/latency.py [--foresight build/foresight] [--seconds 60] [--serve [--repeats 3]]
"""
import argparse
import http.client
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time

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


SWARM = os.path.join(ROOT, "../shared/data/recorded/swarm/fault_epuck2_at_60s.tracking.csv")


def read_events(port, stop, received):
    """A client of /events that reads every record until the run ends."""
    deadline = time.monotonic() + 10
    while not stop.is_set() and time.monotonic() < deadline:
        try:
            c = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
            c.request("GET", "/events")
            r = c.getresponse()
            for line in r:
                if line.startswith(b"data: "):
                    received.append(line)
            return
        except OSError:
            time.sleep(0.01)


def measure_swarm(foresight, mode):
    """Verdict latencies (s) of the swarm run: mode "off", "served" (no client) or "watched"."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    bodies = " ".join(f"--body epuck{k}" for k in range(1, 6))
    serve = "" if mode == "off" else f" --serve 127.0.0.1:{port}"
    cmd = (f"'{foresight}' replay --tracking '{SWARM}' --rate 4 | '{foresight}' detect --follow "
           f"--swarm --tracking - {bodies} --samples 100 --period 5 --json{serve}")
    stop, received = threading.Event(), []
    client = None
    if mode == "watched":
        client = threading.Thread(target=read_events, args=(port, stop, received))
        client.start()
    out = subprocess.run(["/bin/sh", "-c", cmd], check=True, capture_output=True, text=True).stdout
    stop.set()
    if client:
        client.join()
        assert len(received) == len(out.splitlines()) + 1, "the client missed records"
    recs = [json.loads(l) for l in out.splitlines()]
    return [r["verdict_latency_s"] for r in recs if r.get("event") == "window"]


def serve_main(a):
    with open("/proc/loadavg") as f:
        load = f.read().split()[0]
    lat = {"off": [], "served": [], "watched": []}
    for _ in range(a.repeats):
        for mode in lat:
            lat[mode] += measure_swarm(a.foresight, mode)
    results = []
    for mode, values in lat.items():
        r = {"serve": mode, **summary_ms(values)}
        results.append(r)
        print(json.dumps(r), flush=True)
    doc = {"load_average_1min": float(load), "nproc": os.cpu_count(), "repeats": a.repeats,
           "run": os.path.basename(SWARM), "results": results}
    with open(os.path.join(ROOT, "bench/results/live_latency_serve.json"), "w") as f:
        json.dump(doc, f, indent=1)
    names = {"off": "without --serve", "served": "--serve, no client",
             "watched": "--serve, a client reading /events"}
    with open(os.path.join(ROOT, "bench/results/live_latency_serve.md"), "w") as f:
        f.write(f"Verdict latency of `detect --follow --swarm` with and without `--serve` (the "
                f"recorded swarm run {os.path.basename(SWARM)}, 5 robots, minimal, 100 rollouts, "
                f"period 5 s, `replay --rate 4`, {a.repeats} runs of each interleaved; load "
                f"average {load} at the start, {os.cpu_count()} cores). Made by "
                f"`bench/live/latency.py --serve`.\n\n")
        f.write("| serving | windows | median ms | p95 ms | max ms |\n|---|---|---|---|---|\n")
        for r in results:
            f.write(f"| {names[r['serve']]} | {r['windows']} | {r['median_ms']:.2f} | "
                    f"{r['p95_ms']:.2f} | {r['max_ms']:.2f} |\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--foresight", default=os.path.join(ROOT, "build/foresight"))
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--serve", action="store_true",
                    help="measure detect --follow --swarm with and without --serve instead")
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    if a.serve:
        return serve_main(a)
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
