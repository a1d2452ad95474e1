#!/usr/bin/env python3
"""Issue 30's live target for swarms: verdicts for 8 robots (`minimal`, 100 rollouts, P = 10 s)
within 0.1 s of the frame that closes the window, and the detector's memory flat over an hour of
stream.

The stream: `foresight simulate` of 8 healthy robots from scattered starts in the 800 mm arena
(one rollout, seed 1, 100 Hz control steps), each robot's centre interpolated linearly to frames
at 120 Hz (the tracking system's rate) and moved to the tracked pivot of the calibration, as
frame lines (`t_s,body,x_m,y_m,heading_rad`, bodies epuck1..epuck8, interleaved in time order).

Each run is `foresight replay --rate R` of the stream, passed through this script to
`foresight detect --follow --swarm --tracking - --body epuck1 ... --body epuck8 --json`. The
script knows which frame closes each window (the detector's rule, swarm_detector.hpp: every
robot has a frame after t1, or the stream's clock is past t1 + max gap), so for each verdict it
records the delay from handing that frame to the detector's pipe to reading the verdict's record
from the detector's stdout, beside the detector's own verdict_latency_s (from reading the frame
to writing the record). It samples the detector's resident memory (VmRSS of /proc/PID/status)
twice a second.

Runs, for --neighbours replayed and simulated: latency at --rate 1 over the stream's first
--latency-seconds; memory at --hour-rate over the whole stream (--hour-seconds). Writes
bench/results/swarm_live.json and .md.

usage: bench/live/swarm_latency.py [--foresight build/foresight] [--latency-seconds 180]
       [--hour-seconds 3600] [--hour-rate 20]
"""
import argparse
import bisect
import csv
import datetime
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
import threading
import time

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from latency import ROOT, summary_ms  # noqa: E402

# Scattered, non-overlapping starts (x m, y m, heading deg) inside the 800 mm arena.
STARTS = [(0.25, 0.0, 90), (0.12, 0.2, 200), (-0.1, 0.26, 10), (-0.24, 0.06, 300),
          (-0.2, -0.18, 45), (0.0, -0.27, 160), (0.2, -0.17, 250), (0.02, 0.04, 120)]
FRAME_RATE_HZ = 120.0
PERIOD_S = 10.0
MAX_GAP_S = 0.2        # detect's default --max-gap
SETTLE_TOL_S = 1e-6    # swarm_detector.cpp's kEndToleranceS


def robot_traces(foresight, seconds, tmp):
    """{robot: [(t_s, x_m, y_m, theta_rad)]} of one simulated swarm run."""
    trace = os.path.join(tmp, "swarm_trace.csv")
    cmd = [foresight, "simulate", "--duration", f"{seconds:g}", "--out", trace]
    for x, y, deg in STARTS:
        cmd += ["--pose", f"{x},{y},{deg}"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    traces = {}
    with open(trace) as f:
        for row in csv.DictReader(f):
            traces.setdefault(row["robot"], []).append(
                (float(row["t_s"]), float(row["x_m"]), float(row["y_m"]), float(row["theta_rad"])))
    os.remove(trace)
    return traces


def frames_120hz(trace, pivot_x_m, pivot_y_m):
    """The trace's robot centre, linearly interpolated (heading along the shorter way) at
    FRAME_RATE_HZ and moved to the tracked pivot: [(t_s, x_m, y_m, heading_rad)]."""
    out = []
    step = trace[1][0] - trace[0][0]
    for n in range(int(trace[-1][0] * FRAME_RATE_HZ + 1e-9) + 1):
        t = n / FRAME_RATE_HZ
        k = min(int(t / step + 1e-9), len(trace) - 2)
        (t0, x0, y0, h0), (_, x1, y1, h1) = trace[k], trace[k + 1]
        a = (t - t0) / step
        dh = math.remainder(h1 - h0, 2.0 * math.pi)
        x, y, h = x0 + a * (x1 - x0), y0 + a * (y1 - y0), math.remainder(h0 + a * dh, 2 * math.pi)
        c, s = math.cos(h), math.sin(h)
        out.append((t, x + c * pivot_x_m - s * pivot_y_m, y + s * pivot_x_m + c * pivot_y_m, h))
    return out


def write_streams(foresight, seconds, latency_seconds, tmp):
    """Writes the whole stream and its first latency_seconds as frame lines; their paths."""
    with open(os.path.join(ROOT, "calibration/epuck.yaml")) as f:
        pivot = yaml.safe_load(f)["tracking"]
    traces = robot_traces(foresight, seconds, tmp)
    per_robot = [frames_120hz(traces[r], pivot["pivot_x_m"], pivot["pivot_y_m"])
                 for r in sorted(traces, key=lambda r: int(r[len("epuck"):]))]
    paths = (os.path.join(tmp, "swarm_hour.csv"), os.path.join(tmp, "swarm_latency.csv"))
    with open(paths[0], "w") as whole, open(paths[1], "w") as first:
        for f in (whole, first):
            f.write("t_s,body,x_m,y_m,heading_rad\n")
        for n in range(min(len(p) for p in per_robot)):
            for j, frames in enumerate(per_robot):
                t, x, y, h = frames[n]
                line = f"{t:.6f},epuck{j + 1},{x:.7f},{y:.7f},{h:.7f}\n"
                whole.write(line)
                if t <= latency_seconds + 1.0:  # a frame past the last window's end
                    first.write(line)
    return paths


class WindowCloser:
    """Finds the frame lines that close windows, by the detector's rule (see the docstring)."""

    def __init__(self, robots):
        self.robots = robots
        self.t1 = None
        self.past = set()   # robots with a frame after t1
        self.index = 0

    def closes(self, line):
        """The index of the window this frame line closes, or None."""
        parts = line.split(b",", 2)
        t = float(parts[0])
        if self.t1 is None:
            self.t1 = t + PERIOD_S  # the first window starts at the first frame
        if t <= self.t1 + SETTLE_TOL_S:
            return None
        self.past.add(parts[1])
        if len(self.past) < self.robots and t <= self.t1 + MAX_GAP_S + SETTLE_TOL_S:
            return None
        closed = self.index
        self.index += 1
        self.t1 += PERIOD_S
        self.past = {parts[1]} if t > self.t1 + SETTLE_TOL_S else set()
        return closed


def rss_kib(pid):
    """(VmRSS KiB, VmHWM KiB, CPU time s: user + system) of process pid, or None once it has
    gone."""
    try:
        with open(f"/proc/{pid}/status") as f:
            fields = dict(l.split(":", 1) for l in f if ":" in l)
        with open(f"/proc/{pid}/stat") as f:
            ticks = f.read().rsplit(")", 1)[1].split()[11:13]  # utime, stime
        return (int(fields["VmRSS"].split()[0]), int(fields["VmHWM"].split()[0]),
                sum(int(t) for t in ticks) / os.sysconf("SC_CLK_TCK"))
    except (OSError, KeyError, IndexError):
        return None


def run(foresight, stream, neighbours, rate, stream_seconds):
    """One replay through the detector: its verdicts' delays and its memory over the run."""
    detect = subprocess.Popen(
        [foresight, "detect", "--follow", "--swarm", "--tracking", "-", "--neighbours", neighbours,
         "--fidelity", "minimal", "--samples", "100", "--period", f"{PERIOD_S:g}", "--json"] +
        [a for j in range(len(STARTS)) for a in ("--body", f"epuck{j + 1}")],
        stdin=subprocess.PIPE, stdout=subprocess.PIPE)
    replay = subprocess.Popen([foresight, "replay", "--tracking", stream, "--rate", f"{rate:g}"],
                              stdout=subprocess.PIPE)
    written = {}     # window index -> monotonic time its closing frame went to the detector
    records = []     # (monotonic time read, record)
    memory = []      # (stream time s, VmRSS KiB, VmHWM KiB, CPU s)
    clock = [0.0]    # the stream time of the latest frame forwarded
    done = threading.Event()

    def read_records():
        for line in detect.stdout:
            records.append((time.monotonic(), line))

    def sample_memory():
        while not done.wait(0.5):
            m = rss_kib(detect.pid)
            if m:
                memory.append((clock[0], *m))

    threads = [threading.Thread(target=read_records), threading.Thread(target=sample_memory)]
    for t in threads:
        t.start()
    closer, rest, header = WindowCloser(len(STARTS)), b"", True
    src, dst = replay.stdout.fileno(), detect.stdin.fileno()
    while True:
        chunk = os.read(src, 1 << 16)
        if not chunk:
            break
        data = rest + chunk
        cut = data.rfind(b"\n") + 1
        lines, rest = data[:cut], data[cut:]
        closing = []
        for line in lines.splitlines():
            if header:
                header = False
                continue
            w = closer.closes(line)
            if w is not None:
                closing.append(w)
        if lines:
            now = time.monotonic()
            for w in closing:
                written[w] = now
            os.write(dst, lines)
            clock[0] = float(lines.rsplit(b"\n", 2)[-2].split(b",", 1)[0])
    m = rss_kib(detect.pid)
    if m:
        memory.append((clock[0], *m))
    detect.stdin.close()
    replay.wait()
    detect.wait()
    done.set()
    for t in threads:
        t.join()
    if replay.returncode or detect.returncode:
        raise RuntimeError(f"replay exited {replay.returncode}, detect {detect.returncode}")
    delay, own, windows, alarms = [], [], 0, 0
    for read_at, line in records:
        rec = json.loads(line)
        if rec.get("event") != "window":
            continue
        windows += 1
        alarms += bool(rec.get("fault"))
        if rec["index"] in written:  # not a window closed by the end of the input
            own.append(rec["verdict_latency_s"])
            delay.append(read_at - written[rec["index"]])
    cpu_s = memory[-1][3]  # the detector's CPU time up to the stream's end
    return {"neighbours": neighbours, "rate": rate, "stream_s": stream_seconds,
            "verdicts": windows, "flagged": alarms, "cpu_s": cpu_s,
            "cpu_ms_per_window": 1000.0 * cpu_s / max(1, windows // len(STARTS)),
            "delay": summary_ms(delay),
            "detector_latency": summary_ms(own), "memory": memory_summary(memory, stream_seconds)}


def memory_summary(samples, stream_seconds):
    """VmRSS at 10, 50 and 100 % of the stream (the first sample at or past each), and the
    least and most from 10 % on."""
    times = [s[0] for s in samples]

    def at(fraction):
        i = min(bisect.bisect_left(times, fraction * stream_seconds - 1.0), len(samples) - 1)
        return {"stream_s": samples[i][0], "rss_kib": samples[i][1]}

    tail = [s[1] for s in samples if s[0] >= 0.1 * stream_seconds] or [samples[-1][1]]
    return {"samples": len(samples), "at_10": at(0.1), "at_50": at(0.5), "at_100": at(1.0),
            "min_from_10_kib": min(tail), "max_from_10_kib": max(tail),
            "peak_kib": samples[-1][2]}


def machine():
    with open("/proc/cpuinfo") as f:
        model = next((l.split(":", 1)[1].strip() for l in f if l.startswith("model name")), "?")
    with open("/proc/meminfo") as f:
        mem_kib = int(f.readline().split()[1])
    with open("/proc/loadavg") as f:
        load = " ".join(f.read().split()[:3])
    return {"cpu": model, "cores": os.cpu_count(), "memory_gib": round(mem_kib / 2**20, 1),
            "system": platform.platform(), "load_average": load}


def commit():
    head = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                          capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    return head + (" (with uncommitted changes)" if dirty else "")


def three(d):
    """A summary_ms as `median / p95 / max`."""
    return f"{d['median_ms']:.1f} / {d['p95_ms']:.1f} / {d['max_ms']:.1f}"


def write_markdown(path, doc):
    lat, hour = doc["latency_runs"], doc["hour_runs"]
    with open(path, "w") as f:
        f.write("# Live swarm detection: 8 robots (issue 30)\n\n"
                f"Made by `{doc['command']}` on {doc['started']} to {doc['ended']} UTC, commit "
                f"{doc['commit']}, Release build; {doc['machine']['cores']} cores "
                f"({doc['machine']['cpu']}), {doc['machine']['memory_gib']} GiB; load averages "
                f"{doc['machine']['load_average']} at the start, {doc['load_average_end']} at "
                "the end.\n\n"
                "Stream: `foresight simulate` of 8 healthy robots (seed 1, "
                f"{doc['hour_seconds']:g} s), each robot's 100 Hz trace interpolated linearly to "
                "120 Hz frames and moved to the calibration's tracked pivot, as frame lines. "
                "Detector: `detect --follow --swarm --tracking - --body epuck1 ... --body epuck8 "
                "--fidelity minimal --samples 100 --period 10 --json` (2 threads: all cores), fed "
                "by `replay --rate R` through the script. Delay: from handing the frame that "
                "closes a window to the detector's pipe to reading the verdict from its stdout; "
                "the detector's own `verdict_latency_s` (from reading that frame to writing the "
                "record) beside it.\n\n")
        f.write(f"## Verdict delay at --rate 1 ({doc['latency_seconds']:g} s of stream)\n\n"
                "| neighbours | verdicts | flagged | detector CPU ms a window (8 robots) | "
                "delay median / p95 / max ms | detector's own median / p95 / max ms |\n"
                "|---|---:|---:|---:|---|---|\n")
        for r in lat:
            f.write(f"| {r['neighbours']} | {r['verdicts']} | {r['flagged']} | "
                    f"{r['cpu_ms_per_window']:.0f} | {three(r['delay'])} | "
                    f"{three(r['detector_latency'])} |\n")
        f.write(f"\n## Memory over the hour (--rate {doc['hour_rate']:g}, "
                f"{doc['hour_seconds']:g} s of stream)\n\n"
                "| neighbours | verdicts | VmRSS at 10 % / 50 % / 100 % MiB | least / most from "
                "10 % MiB | peak (VmHWM) MiB | delay median / p95 / max ms at this rate |\n"
                "|---|---:|---|---|---:|---|\n")
        for r in hour:
            m = r["memory"]
            rss = " / ".join(f"{m[k]['rss_kib'] / 1024:.1f}" for k in ("at_10", "at_50", "at_100"))
            f.write(f"| {r['neighbours']} | {r['verdicts']} | {rss} | "
                    f"{m['min_from_10_kib'] / 1024:.1f} / {m['max_from_10_kib'] / 1024:.1f} | "
                    f"{m['peak_kib'] / 1024:.1f} | {three(r['delay'])} |\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--foresight", default=os.path.join(ROOT, "build/foresight"))
    ap.add_argument("--latency-seconds", type=float, default=180.0)
    ap.add_argument("--hour-seconds", type=float, default=3600.0)
    ap.add_argument("--hour-rate", type=float, default=20.0)
    ap.add_argument("--out", default=os.path.join(ROOT, "bench/results/swarm_live"))
    a = ap.parse_args()
    doc = {"command": " ".join(["bench/live/swarm_latency.py"] + sys.argv[1:]),
           "started": datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M"),
           "commit": commit(), "machine": machine(), "robots": len(STARTS),
           "starts": STARTS, "latency_seconds": a.latency_seconds,
           "hour_seconds": a.hour_seconds, "hour_rate": a.hour_rate,
           "latency_runs": [], "hour_runs": []}
    with tempfile.TemporaryDirectory() as tmp:
        hour, first = write_streams(a.foresight, a.hour_seconds, a.latency_seconds, tmp)
        for neighbours in ("replayed", "simulated"):
            r = run(a.foresight, first, neighbours, 1.0, a.latency_seconds)
            doc["latency_runs"].append(r)
            print(json.dumps(r), flush=True)
        for neighbours in ("replayed", "simulated"):
            r = run(a.foresight, hour, neighbours, a.hour_rate, a.hour_seconds)
            doc["hour_runs"].append(r)
            print(json.dumps(r), flush=True)
    doc["ended"] = datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M")
    with open("/proc/loadavg") as f:
        doc["load_average_end"] = " ".join(f.read().split()[:3])
    with open(a.out + ".json", "w") as f:
        json.dump(doc, f, indent=1)
    write_markdown(a.out + ".md", doc)


if __name__ == "__main__":
    sys.exit(main())
