#!/usr/bin/env python3
"""Predicted endpoint clouds of the three fidelity presets, from one start, in one figure.

    PYTHONPATH=build/python python3 examples/python/endpoint_clouds.py --out clouds.png

Each preset runs the same controller from the same pose with the same seed; the figure shows
the arena wall, the start, every rollout's endpoint and the 90 % ellipse of each cloud (from its
covariance), and the script prints each cloud's mean and standard deviations.
"""
import argparse
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import foresight  # noqa: E402

FIDELITIES = [("minimal", "tab:blue"), ("raycast", "tab:orange"), ("dynamic", "tab:green")]


def ellipse(mean, cov, chi2=4.605):  # 4.605: the 90 % quantile of chi-squared with 2 dof
    values, vectors = np.linalg.eigh(cov)
    angle = np.linspace(0.0, 2.0 * math.pi, 200)
    circle = np.stack([np.cos(angle), np.sin(angle)])
    return mean[:, None] + vectors @ (np.sqrt(np.maximum(values, 0.0) * chi2)[:, None] * circle)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pose", default="0.2,-0.2,45", help="start X_M,Y_M,DEG")
    parser.add_argument("--horizon", type=float, default=10.0, help="horizon (s)")
    parser.add_argument("--samples", type=int, default=200, help="rollouts per fidelity")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--out", default="endpoint_clouds.png", help="figure (PNG or SVG)")
    args = parser.parse_args()
    x, y, deg = (float(v) for v in args.pose.split(","))
    start = (x, y, deg * math.pi / 180)

    fig, (whole, zoom) = plt.subplots(1, 2, figsize=(11, 5.5))
    clouds = []
    for fidelity, colour in FIDELITIES:
        scene = foresight.Scene(fidelity=fidelity)
        p = scene.predict(start, horizon_s=args.horizon, samples=args.samples, seed=args.seed)
        sd = np.sqrt(np.diag(p["cov_m2"]))
        print("%-8s mean (%.4f, %.4f) m, sd (%.1f, %.1f) mm, %d rollouts"
              % (fidelity, p["mean_m"][0], p["mean_m"][1], 1e3 * sd[0], 1e3 * sd[1],
                 args.samples))
        e = p["endpoints"]
        clouds.append(e[:, :2])
        ring = ellipse(p["mean_m"], p["cov_m2"])
        for ax in (whole, zoom):
            ax.scatter(e[:, 0], e[:, 1], s=6, color=colour, alpha=0.5, label=fidelity)
            ax.plot(ring[0], ring[1], color=colour, lw=1)
    radius = scene.arena_radius_m
    angle = np.linspace(0.0, 2.0 * math.pi, 400)
    whole.plot(radius * np.cos(angle), radius * np.sin(angle), color="0.3", lw=1)
    whole.plot(*start[:2], marker="o", color="black")
    whole.annotate("", xy=(start[0] + 0.04 * math.cos(start[2]),
                           start[1] + 0.04 * math.sin(start[2])),
                   xytext=start[:2], arrowprops=dict(arrowstyle="->"))
    whole.set_title("arena, start and endpoints after %g s (seed %d)" % (args.horizon, args.seed),
                    fontsize=9)
    points = np.concatenate(clouds)
    centre = np.median(points, axis=0)
    half = max(np.percentile(np.abs(points - centre), 99), 0.005)
    zoom.set_xlim(centre[0] - 1.2 * half, centre[0] + 1.2 * half)
    zoom.set_ylim(centre[1] - 1.2 * half, centre[1] + 1.2 * half)
    zoom.set_title("endpoints and 90 %% ellipses, %d rollouts a fidelity" % args.samples,
                   fontsize=9)
    for ax in (whole, zoom):
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    zoom.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=150)
    print("wrote", args.out)


if __name__ == "__main__":
    main()
