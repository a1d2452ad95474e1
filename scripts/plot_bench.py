#!/usr/bin/env python3
"""The speed-versus-accuracy (Pareto) figure of a `foresight bench` run.

Reads the run's bench.json and draws, for every measured level, its CPU time per robot-step
(1 thread; log scale) against its mean endpoint error on the repeats, with the detection AUC
(mean over periods) as the marker colour where it was measured. Levels on the Pareto front
(no other level both faster and more accurate) are joined and labelled in bold.

    python3 scripts/plot_bench.py --json OUT/bench.json --out OUT/pareto.png

Needs Debian's python3-matplotlib. Writes the PNG and an SVG beside it, and beside them
reliability.png/.svg: for the presets and peers, the nominal coverage of the predicted 50/90/99 %
regions against the share of the repeats inside them (mean over the endpoint times), which lies
on the diagonal when a level's predicted spread is the robot's.
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def finite(v):
    return v is not None and isinstance(v, (int, float)) and math.isfinite(v)


def points(report):
    out = []
    for level in report["levels"]:
        ns = level.get("cpu_ns_per_robot_step")
        err = level.get("endpoint_error_m")
        if level.get("available") and finite(ns) and finite(err):
            out.append((level["fidelity"], ns, 1e3 * err, level.get("auc"), level.get("pareto", False),
                        level.get("source", "foresight")))
    return out


def reliability(report, out_png):
    fig, ax = plt.subplots(figsize=(6, 5.6))
    nominal = [0.5, 0.9, 0.99]
    drawn = 0
    for level in report["levels"]:
        name = level["fidelity"]
        peer = level.get("source", "foresight") != "foresight"
        observed = [level.get(f"coverage_{round(100 * a)}") for a in nominal]
        if not level.get("available") or not all(finite(o) for o in observed):
            continue
        if " " in name and not peer:
            continue  # the axis sweeps' levels: the presets and peers say it
        ax.plot(nominal, observed, "s--" if peer else "o-", label=name)
        drawn += 1
    ax.plot([0, 1], [0, 1], "k:", lw=1, label="calibrated")
    ax.set_xlim(0.4, 1.0)
    ax.set_ylim(0.0, 1.0)
    ax.set_xlabel("nominal coverage of the predicted region")
    ax.set_ylabel("share of the repeats inside it (mean over times)")
    ax.set_title("foresight bench: reliability of the predicted spread", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    if drawn:
        tmp = out_png + ".tmp.png"
        fig.savefig(tmp, dpi=120)
        fig.savefig(os.path.splitext(out_png)[0] + ".svg")
        os.replace(tmp, out_png)
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", required=True, help="bench.json of a foresight bench run")
    parser.add_argument("--out", required=True, help="PNG to write (an SVG is written beside it)")
    args = parser.parse_args(argv)
    try:
        with open(args.json) as f:
            report = json.load(f)
        report["levels"]
    except (OSError, ValueError, KeyError) as e:
        print(f"{args.json}: not a bench JSON file: {e}", file=sys.stderr)
        return 2
    pts = points(report)
    if not pts:
        print(f"{args.json}: no level has both a speed and an endpoint error", file=sys.stderr)
        return 2

    fig, (ax, key) = plt.subplots(1, 2, figsize=(12, 6.5), gridspec_kw={"width_ratios": [3, 1.25]})
    cmap = plt.get_cmap("viridis")
    lines = []
    for i, (name, ns, err, auc, pareto, source) in enumerate(pts, start=1):
        peer = source != "foresight"
        colour = cmap((auc - 0.5) / 0.5) if finite(auc) else "lightgrey"
        ax.scatter(ns, err, s=90 if pareto else 50, c=[colour], marker="s" if peer else "o",
                   edgecolors="black", linewidths=1.5 if pareto else 0.5, zorder=3)
        # Presets, peers and the Pareto front by name; the other levels by number (see the key).
        named = pareto or peer or " " not in name
        ax.annotate(name if named else str(i), (ns, err), textcoords="offset points", xytext=(5, 4),
                    fontsize=7, fontweight="bold" if pareto else "normal")
        lines.append(f"{i:2d}  {name}" + ("  [Pareto]" if pareto else ""))
    key.axis("off")
    key.text(0.0, 1.0, "levels\n" + "\n".join(lines), va="top", ha="left", family="monospace",
             fontsize=6.5, transform=key.transAxes)
    front = sorted((ns, err) for _, ns, err, _, pareto, _ in pts if pareto)
    if len(front) > 1:
        ax.plot([p[0] for p in front], [p[1] for p in front], "k--", lw=1, zorder=2,
                label="Pareto front")
        ax.legend(loc="upper left", fontsize=8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("CPU time per robot-step, 1 thread (ns, log scale)")
    ax.set_ylabel("endpoint error on the repeats, mean over times (mm, log scale)")
    times = report.get("settings", {}).get("endpoint_times_s", [])
    ax.set_title("foresight bench: speed against accuracy"
                 + (f" (endpoint error at {', '.join(f'{t:g}' for t in times)} s)" if times else ""),
                 fontsize=10)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0.5, 1.0))
    fig.colorbar(sm, ax=ax, label="detection AUC (mean over periods; grey: not measured)")
    ax.grid(True, which="both", alpha=0.3)
    ax.text(0.01, 0.01, "circles: foresight levels; squares: peers", transform=ax.transAxes, fontsize=7)
    fig.tight_layout()
    tmp = args.out + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    fig.savefig(os.path.splitext(args.out)[0] + ".svg")
    os.replace(tmp, args.out)
    plt.close(fig)
    reliability(report, os.path.join(os.path.dirname(args.out) or ".", "reliability.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
