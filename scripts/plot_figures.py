#!/usr/bin/env python3
"""Draws the figures of foresight's fault-detection verbs from the data they write.

usage: plot_figures.py KIND DATA.json OUT_DIR      KIND: detect, detect_swarm, repeats, roc
                                                   or sweep

`foresight detect [--swarm]|repeats|roc --figures DIR` runs this script (with Debian's python3-matplotlib)
on the data it computed, and `foresight figures --data DIR/KIND_data.json --out DIR` runs it
again on saved data. Every figure is written as OUT_DIR/NAME.png and OUT_DIR/NAME.svg. Units:
metres and seconds, as in the data.
"""
import json
import math
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Ellipse
except Exception as e:  # noqa: BLE001 (one line, never a traceback)
    sys.stderr.write(f"plot_figures: cannot import matplotlib: {' '.join(str(e).split())}\n")
    sys.exit(2)

# Reproducible SVG: no date, fixed element ids.
plt.rcParams["svg.hashsalt"] = "foresight"
plt.rcParams["figure.dpi"] = 100
plt.rcParams["savefig.dpi"] = 150
plt.rcParams["font.size"] = 10

HEALTHY = "tab:blue"
FAULTY = "tab:red"
PREDICTED = "tab:green"
OBSERVED = "0.25"


def shown(text):
    """`text` (a file or fidelity name) drawn as it is: matplotlib reads $...$ as mathematics."""
    return str(text).replace("$", r"\$")


def run_name(d):
    return shown(os.path.basename(d["tracking"]))


def fidelity_name(d):
    return shown(d["fidelity"])


def save(fig, out_dir, name):
    """Writes `fig` as NAME.png and NAME.svg into out_dir."""
    for ext, extra in (("png", {}), ("svg", {"metadata": {"Date": None}})):
        fig.savefig(os.path.join(out_dir, f"{name}.{ext}"), bbox_inches="tight", **extra)
    plt.close(fig)


def draw_arena(ax, radius_m):
    ax.add_patch(Circle((0, 0), radius_m, fill=False, color="0.5", lw=1.5))
    margin = 0.03 * radius_m
    ax.set_xlim(-radius_m - margin, radius_m + margin)
    ax.set_ylim(-radius_m - margin, radius_m + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def covariance_ellipse(mean, cov, sigma_m, level, **style):
    """The ellipse {p: (p - mean)^T (cov + sigma^2 I)^-1 (p - mean) = level^2}."""
    a = cov[0][0] + sigma_m ** 2
    b = 0.5 * (cov[0][1] + cov[1][0])
    d = cov[1][1] + sigma_m ** 2
    half_trace, det = 0.5 * (a + d), a * d - b * b
    root = math.sqrt(max(half_trace ** 2 - det, 0.0))
    l1, l2 = half_trace + root, max(half_trace - root, 0.0)
    angle = math.degrees(math.atan2(l1 - a, b)) if abs(b) > 1e-300 else (0.0 if a >= d else 90.0)
    return Ellipse(mean, 2 * level * math.sqrt(l1), 2 * level * math.sqrt(l2), angle=angle,
                   fill=False, **style)


def decision_shapes(ax, mean, cov, sigma_m, circle_m, ellipse_level, label=True,
                    circle_name="distance", centre=None):
    """The distance's circle about `centre` (the rollouts' median; default the mean) and the
    Mahalanobis ellipse about the mean."""
    ax.add_patch(Circle(mean if centre is None else centre, circle_m, fill=False, color="k",
                        lw=1.0, ls="--",
                        label=f"{circle_name} threshold {circle_m * 1000:g} mm" if label else None))
    ax.add_patch(covariance_ellipse(mean, cov, sigma_m, ellipse_level, color="tab:purple", lw=1.0,
                                    label=f"Mahalanobis {ellipse_level:g}" if label else None))


def unique_legend(ax, **kw):
    handles, labels = ax.get_legend_handles_labels()
    seen = {}
    for h, l in zip(handles, labels):
        seen.setdefault(l, h)
    ax.legend(seen.values(), seen.keys(), **kw)


def window_faulty_part(w, onset):
    return onset is not None and w["t0_s"] >= onset


# ---------------------------------------------------------------------------- detect
def detect_trajectory(d, out_dir):
    fig_ctx = d["figure"]
    onset = d.get("onset_s")
    fig, ax = plt.subplots(figsize=(11, 8))
    draw_arena(ax, fig_ctx["arena_radius_m"])
    path = d["observed_path"]
    if onset is None:
        ax.plot([p[1] for p in path], [p[2] for p in path], color=OBSERVED, lw=1.0, zorder=3,
                label="observed (tracked robot centre)")
    else:
        before = [p for p in path if p[0] <= onset]
        after = [p for p in path if p[0] >= onset]
        ax.plot([p[1] for p in before], [p[2] for p in before], color=HEALTHY, lw=1.0, zorder=3,
                label=f"observed before the fault onset ({onset:g} s)")
        ax.plot([p[1] for p in after], [p[2] for p in after], color=FAULTY, lw=1.0, zorder=3,
                label="observed after the fault onset")
    for w in d["windows"]:
        if w["skipped"]:
            continue
        for rp in w.get("rollout_paths_m", []):
            ax.plot([p[0] for p in rp], [p[1] for p in rp], color=PREDICTED, lw=0.4, alpha=0.35)
        mp = w["predicted_path_m"]
        ax.plot([p[0] for p in mp], [p[1] for p in mp], color=PREDICTED, lw=1.2,
                label="predicted mean path (from each window's start)")
        ax.plot(*w["start"][:2], "o", ms=4, mfc="white", mec="k", label="window start (t0)")
        ex = [e[0] for e in w["endpoints_m"]]
        ey = [e[1] for e in w["endpoints_m"]]
        ax.plot(ex, ey, ".", ms=2, color=PREDICTED, alpha=0.5, label="predicted endpoints (t1)")
        ax.plot(*w["observed_m"], "x", ms=7, mew=2, color=FAULTY if w["fault"] else "k",
                label="observed at t1: fault flag" if w["fault"] else "observed at t1: no flag")
        circle_name = "smoothed-distance" if d["score_name"] == "smoothed" else "distance"
        decision_shapes(ax, w["predicted_mean_m"], w["predicted_cov_m2"], d["position_noise_m"],
                        fig_ctx["circle_threshold_m"], fig_ctx["ellipse_threshold"],
                        circle_name=circle_name, centre=w.get("predicted_median_m"))
        ax.annotate(f"{w['t1_s']:g}", w["observed_m"], textcoords="offset points", xytext=(5, 5),
                    fontsize=7)
    ax.set_title(f"{run_name(d)}: tracked run and predictions every {d['period_s']:g} s\n"
                 f"({d['samples']} rollouts each, fidelity {fidelity_name(d)}; "
                 "labels: window end t1 in s)")
    unique_legend(ax, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    save(fig, out_dir, "detect_trajectory")


def detect_windows(d, out_dir):
    """One zoomed panel per window: endpoint cloud, circle, ellipse, observed endpoint."""
    fig_ctx = d["figure"]
    ws = d["windows"]
    cols = min(4, len(ws))
    rows = math.ceil(len(ws) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 3.2 * rows), squeeze=False)
    circle = fig_ctx["circle_threshold_m"]
    for k, ax in enumerate(axes.flat):
        if k >= len(ws):
            ax.axis("off")
            continue
        w = ws[k]
        ax.set_title(f"{w['t0_s']:g}-{w['t1_s']:g} s", fontsize=9)
        if w["skipped"]:
            reason = shown(w.get("skip_reason", ""))
            ax.text(0.5, 0.5, "skipped:\n" + reason, ha="center", va="center",
                    wrap=True, fontsize=7, transform=ax.transAxes)
            ax.set_xticks([])
            ax.set_yticks([])
            continue
        mx, my = w["predicted_mean_m"]
        cx, cy = w.get("predicted_median_m", (mx, my))
        ex = [(e[0] - mx) * 1000 for e in w["endpoints_m"]]
        ey = [(e[1] - my) * 1000 for e in w["endpoints_m"]]
        ax.plot(ex, ey, ".", ms=3, color=PREDICTED, alpha=0.6, label="predicted endpoints")
        cov_mm = [[c * 1e6 for c in row] for row in w["predicted_cov_m2"]]
        applied = d["score_name"] in ("distance", "smoothed")
        ax.add_patch(Circle(((cx - mx) * 1000, (cy - my) * 1000), circle * 1000, fill=False,
                            color="k", ls="--", lw=1,
                            label=f"{d['score_name']} threshold {circle * 1000:g} mm" if applied
                            else f"distance {circle * 1000:g} mm (not applied)"))
        ax.add_patch(covariance_ellipse((0, 0), cov_mm, d["position_noise_m"] * 1000,
                                        fig_ctx["ellipse_threshold"], color="tab:purple", lw=1,
                                        label=f"Mahalanobis {fig_ctx['ellipse_threshold']:g}"))
        ox, oy = (w["observed_m"][0] - mx) * 1000, (w["observed_m"][1] - my) * 1000
        ax.plot(ox, oy, "x", ms=8, mew=2, color=FAULTY if w["fault"] else "k", label="observed")
        reach = max(1.3 * circle * 1000, 1.2 * math.hypot(ox, oy),
                    max((math.hypot(a, b) for a, b in zip(ex, ey)), default=0.0) * 1.1)
        ax.set_xlim(-reach, reach)
        ax.set_ylim(-reach, reach)
        ax.set_aspect("equal")
        ax.text(0.03, 0.03, f"d = {w['distance_m'] * 1000:.1f} mm\nm = {w['mahalanobis']:.1f}",
                transform=ax.transAxes, fontsize=7, va="bottom")
        if k % cols == 0:
            ax.set_ylabel("y - predicted mean (mm)")
        if k // cols == rows - 1:
            ax.set_xlabel("x - predicted mean (mm)")
        if k == 0:
            ax.legend(fontsize=6, loc="upper left")
    fig.suptitle(f"{run_name(d)}: observed endpoint against the predicted "
                 f"distribution, per {d['period_s']:g} s window")
    fig.tight_layout()
    save(fig, out_dir, "detect_windows")


def mark_onset_and_alarm(ax, d):
    if d.get("onset_s") is not None:
        ax.axvline(d["onset_s"], color=FAULTY, lw=1.2, ls=":", label=f"fault onset {d['onset_s']:g} s")
    if d.get("first_alarm_s") is not None:
        ax.axvline(d["first_alarm_s"], color="tab:orange", lw=1.2, ls="-.",
                   label=f"first alarm {d['first_alarm_s']:g} s")


def detect_scores(d, out_dir):
    ws = [w for w in d["windows"] if not w["skipped"]]
    t = [w["t1_s"] for w in ws]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    ax1.plot(t, [w["distance_m"] * 1000 for w in ws], "o-", color="tab:gray", label="raw distance")
    ax1.plot(t, [w["smoothed_m"] * 1000 for w in ws], "s-", color="tab:blue",
             label=f"smoothed (moving average of {d['smooth_windows']} windows)")
    score = d["score_name"]
    circle = d["figure"]["circle_threshold_m"]
    ax1.axhline(circle * 1000, color="k", ls="--", lw=1,
                label=f"threshold {circle * 1000:.1f} mm" + (f" (applied to {score})" if score in ("distance", "smoothed") else " (not applied)"))
    mark_onset_and_alarm(ax1, d)
    ax1.set_ylabel("distance to predicted mean (mm)")
    ax1.legend(fontsize=8, loc="upper left")
    ax1.set_title(f"{run_name(d)}: classifier output per window "
                  f"(period {d['period_s']:g} s; score '{score}' raises the flag)")
    if score == "surprise":
        ax2.plot(t, [w["surprise"] for w in ws], "^-", color="tab:purple",
                 label="surprise -log10 p (p: predicted chance of an endpoint this far out)")
        ax2.axhline(d["threshold"], color="k", ls="--", lw=1,
                    label=f"threshold {d['threshold']:.2f} (p <= {10 ** -d['threshold']:.2g}; applied)")
        ax2.set_ylabel("surprise (decades)")
    else:
        ax2.semilogy(t, [max(w["mahalanobis"], 1e-3) for w in ws], "^-", color="tab:purple",
                     label="Mahalanobis distance")
        ell = d["figure"]["ellipse_threshold"]
        ax2.axhline(ell, color="k", ls="--", lw=1,
                    label=f"threshold {ell:g}" + (" (applied)" if score == "mahalanobis" else ""))
        ax2.set_ylabel("Mahalanobis distance (1)")
    mark_onset_and_alarm(ax2, d)
    ax2.set_xlabel("window end t1 (s)")
    ax2.legend(fontsize=8, loc="upper left")
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, out_dir, "detect_scores")


def reliability(p_healthy, p_faulty, title, out_dir, name):
    """Nominal against observed coverage of the predicted regions, and the p-value histogram.

    The central region of nominal probability a covers an observation when its p-value is at
    least 1 - a, so a calibrated prediction puts a share a of healthy observations in it (the
    diagonal) and gives healthy p-values a flat histogram."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10.5, 4.6))
    nominal = [i / 100 for i in range(101)]
    n = len(p_healthy)
    if n:
        observed = [sum(1 for p in p_healthy if p >= 1 - a) / n for a in nominal]
        ax1.plot(nominal, observed, "-", color=HEALTHY, lw=2, label=f"healthy ({n})")
        for a in (0.5, 0.9, 0.99):
            o = sum(1 for p in p_healthy if p >= 1 - a) / n
            ax1.plot([a], [o], "o", color=HEALTHY)
            ax1.annotate(f"{a:.0%}: {o:.2f}", (a, o), textcoords="offset points", xytext=(-60, 6),
                         fontsize=8)
        # The band a binomial count of n healthy observations falls in 90 % of the time.
        lo = [max(0.0, a - 1.645 * math.sqrt(a * (1 - a) / n)) for a in nominal]
        hi = [min(1.0, a + 1.645 * math.sqrt(a * (1 - a) / n)) for a in nominal]
        ax1.fill_between(nominal, lo, hi, color="0.85", label="90 % band of a calibrated prediction")
    if p_faulty:
        m = len(p_faulty)
        ax1.plot(nominal, [sum(1 for p in p_faulty if p >= 1 - a) / m for a in nominal], "--",
                 color=FAULTY, lw=1.5, label=f"faulty ({m})")
    ax1.plot([0, 1], [0, 1], "k:", lw=1, label="calibrated")
    ax1.set_xlabel("nominal coverage of the predicted region")
    ax1.set_ylabel("observed share inside it")
    ax1.set_xlim(0, 1)
    ax1.set_ylim(0, 1)
    ax1.set_aspect("equal")
    ax1.grid(True, alpha=0.3)
    ax1.legend(fontsize=8, loc="upper left")
    bins = [i / 10 for i in range(11)]
    if n:
        ax2.hist(p_healthy, bins=bins, color=HEALTHY, alpha=0.7, density=True, label="healthy")
    if p_faulty:
        ax2.hist(p_faulty, bins=bins, color=FAULTY, alpha=0.5, density=True, label="faulty")
    ax2.axhline(1.0, color="k", ls=":", lw=1, label="uniform (calibrated)")
    ax2.set_xlabel("p-value")
    ax2.set_ylabel("density")
    ax2.set_xlim(0, 1)
    ax2.grid(True, alpha=0.3)
    ax2.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    save(fig, out_dir, name)


def detect_reliability(d, out_dir):
    ws = [w for w in d["windows"] if not w["skipped"]]
    onset = d.get("onset_s")
    healthy = [w["p_value"] for w in ws if onset is None or w["t1_s"] <= onset]
    faulty = [w["p_value"] for w in ws if onset is not None and w["t1_s"] > onset]
    reliability(healthy, faulty,
                f"{run_name(d)}: reliability of fidelity {fidelity_name(d)} "
                f"at a {d['period_s']:g} s period", out_dir, "detect_reliability")


# ---------------------------------------------------------------------------- repeats
def repeats_reliability(d, out_dir):
    """Pooled over every time after the start (t > 0)."""
    healthy, faulty = [], []
    for run in d["runs"]:
        for t, p in zip(d["times_s"], run["p_value"]):
            if t > 0 and p is not None:
                (faulty if run["faulty"] else healthy).append(p)
    reliability(healthy, faulty,
                f"repeated runs: reliability of fidelity {fidelity_name(d)} "
                f"over 0-{d['horizon_s']:g} s "
                "(every time pooled)", out_dir, "repeats_reliability")


def repeats_endpoints(d, out_dir):
    fig_ctx = d["figure"]
    times = d["times_s"]
    shown = d["figure_times_index"]
    cols = 2
    rows = math.ceil((len(shown) + 1) / cols)
    fig, grid = plt.subplots(rows, cols, figsize=(6.0 * cols, 5.6 * rows), squeeze=False)
    axes = list(grid.flat)
    for ax in axes[len(shown) + 1:]:
        ax.axis("off")
    ax = axes[0]
    draw_arena(ax, fig_ctx["arena_radius_m"])
    for run in d["runs"]:
        pts = [p for p in run["observed_m"] if p is not None]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], lw=0.7, alpha=0.8,
                color=FAULTY if run["faulty"] else HEALTHY,
                label="faulty runs" if run["faulty"] else "healthy runs")
    mean = d["predicted_mean_m"]
    ax.plot([m[0] for m in mean], [m[1] for m in mean], color=PREDICTED, lw=2, label="predicted mean")
    ax.plot(*d["nominal_start"][:2], "ko", ms=4, label="nominal start")
    xs = [p[0] for r in d["runs"] for p in r["observed_m"] if p] + [m[0] for m in mean]
    ys = [p[1] for r in d["runs"] for p in r["observed_m"] if p] + [m[1] for m in mean]
    span = max(max(xs) - min(xs), max(ys) - min(ys)) / 2 + 0.03
    cx, cy = (max(xs) + min(xs)) / 2, (max(ys) + min(ys)) / 2
    ax.set_xlim(cx - span, cx + span)
    ax.set_ylim(cy - span, cy + span)
    ax.set_title(f"trajectories over {times[-1]:g} s (grey: arena wall)")
    ax.grid(True, alpha=0.3)
    unique_legend(ax, fontsize=8, loc="best")
    for ax, k in zip(axes[1:], shown):
        pts = d["predicted_positions_m"][k]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], ".", ms=3, color=PREDICTED, alpha=0.5,
                label="predicted")
        for run in d["runs"]:
            p = run["observed_m"][k]
            if p is None:
                continue
            ax.plot(p[0], p[1], "x" if run["faulty"] else "o", ms=6, mfc="none",
                    color=FAULTY if run["faulty"] else HEALTHY,
                    label="observed faulty" if run["faulty"] else "observed healthy")
        decision_shapes(ax, mean[k], d["predicted_cov_m2"][k], d["position_noise_m"],
                        fig_ctx["circle_threshold_m"], fig_ctx["ellipse_threshold"])
        ax.set_aspect("equal")
        ax.autoscale_view()
        xs = [p[0] for p in pts] + [r["observed_m"][k][0] for r in d["runs"] if r["observed_m"][k]]
        ys = [p[1] for p in pts] + [r["observed_m"][k][1] for r in d["runs"] if r["observed_m"][k]]
        c = fig_ctx["circle_threshold_m"] * 1.2
        ax.set_xlim(min(min(xs), mean[k][0] - c) - 0.01, max(max(xs), mean[k][0] + c) + 0.01)
        ax.set_ylim(min(min(ys), mean[k][1] - c) - 0.01, max(max(ys), mean[k][1] + c) + 0.01)
        ax.set_title(f"endpoints at t = {times[k]:g} s")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.grid(True, alpha=0.3)
        unique_legend(ax, fontsize=8, loc="best")
    fig.suptitle(f"repeated runs from ({d['nominal_start'][0]:g} m, {d['nominal_start'][1]:g} m, "
                 f"{math.degrees(d['nominal_start'][2]):.0f} deg): predicted ({d['samples']} rollouts,"
                 f" fidelity {fidelity_name(d)}) against observed")
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    save(fig, out_dir, "repeats_endpoints")


def rates(d, key, threshold):
    """TPR and FPR per time for runs flagged when run[key][k] >= threshold (None: unobserved)."""
    tpr, fpr = [], []
    for k in range(len(d["times_s"])):
        counts = {True: [0, 0], False: [0, 0]}
        for run in d["runs"]:
            v = run[key][k]
            if v is None:
                continue
            counts[run["faulty"]][0] += v >= threshold
            counts[run["faulty"]][1] += 1
        tpr.append(counts[True][0] / counts[True][1] if counts[True][1] else float("nan"))
        fpr.append(counts[False][0] / counts[False][1] if counts[False][1] else float("nan"))
    return tpr, fpr


def repeats_rates(d, out_dir):
    fig, ax = plt.subplots(figsize=(8, 4.8))
    t = d["times_s"]
    circle = d["figure"]["circle_threshold_m"]
    ellipse = d["figure"]["ellipse_threshold"]
    applied = d["score_name"]
    for key, thr, style, what in (("distance_m", circle, "-", f"distance >= {circle * 1000:g} mm"),
                                  ("mahalanobis", ellipse, "--", f"Mahalanobis >= {ellipse:g}")):
        tpr, fpr = rates(d, key, thr)
        mark = " (applied)" if (key == "mahalanobis") == (applied == "mahalanobis") else ""
        ax.plot(t, tpr, style, color=FAULTY, lw=2, label=f"TPR, {what}{mark}")
        ax.plot(t, fpr, style, color=HEALTHY, lw=2, label=f"FPR, {what}{mark}")
    n_h = max(d["healthy_observed"]) if d["healthy_observed"] else 0
    n_f = max(d["faulty_observed"]) if d["faulty_observed"] else 0
    ax.set_title(f"repeated runs ({n_h} healthy, {n_f} faulty): fraction flagged over time")
    ax.set_xlabel("time since the start of the run (s)")
    ax.set_ylabel("rate (fraction of runs flagged)")
    ax.set_ylim(-0.03, 1.03)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="center right", fontsize=8)
    save(fig, out_dir, "repeats_rates")


# ---------------------------------------------------------------------------- roc
def roc_curves(d, out_dir):
    names = ["distance", "smoothed", "mahalanobis"]
    titles = {"distance": "raw distance", "smoothed": f"smoothed distance (K = {d['smooth_windows']})",
              "mahalanobis": "Mahalanobis distance"}
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.8))
    for ax, name in zip(axes, names):
        for curve in d["curves"]:
            s = curve["scores"][name]
            ax.step([p["fpr"] for p in s["points"]], [p["tpr"] for p in s["points"]], where="post",
                    lw=1.8, label=f"P = {curve['period_s']:g} s: AUC {s['auc']:.3f}, "
                                  f"TPR@FPR=0 {s['tpr_at_zero_fpr']:.2f}")
        ax.plot([0, 1], [0, 1], color="0.6", ls=":", lw=1, label="chance")
        ax.set_title(titles[name])
        ax.set_xlabel("false positive rate (healthy windows flagged)")
        ax.set_ylabel("true positive rate (faulty windows flagged)")
        ax.set_xlim(-0.02, 1.02)
        ax.set_ylim(-0.02, 1.02)
        ax.set_aspect("equal")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    c0 = d["curves"][0]
    fig.suptitle(f"ROC of the detector over {len(c0.get('runs', []))} runs ({c0['negatives']} "
                 f"healthy, {c0['positives']} faulty windows at P = {c0['period_s']:g} s; "
                 f"{d['samples']} rollouts, fidelity {fidelity_name(d)})")
    fig.tight_layout()
    save(fig, out_dir, "roc_curves")


def roc_scores(d, out_dir):
    """Raw and smoothed distance of every run over time, per period: where the ROC comes from."""
    curves = d["curves"]
    fig, axes = plt.subplots(len(curves), 1, figsize=(9, 3.2 * len(curves)), squeeze=False)
    for ax, curve in zip(axes[:, 0], curves):
        for k, run in enumerate(curve["runs"]):
            ws = [w for w in run["windows"] if not w["skipped"]]
            color = f"C{k % 10}"
            name = shown(os.path.basename(run["tracking"]).replace(".tracking.csv", ""))
            ax.plot([w["t1_s"] for w in ws], [w["distance_m"] * 1000 for w in ws], "o:", ms=3,
                    color=color, lw=0.8, alpha=0.7)
            ax.plot([w["t1_s"] for w in ws], [w["smoothed_m"] * 1000 for w in ws], "-", color=color,
                    lw=1.6, label=f"{name}" + (f" (onset {run['onset_s']:g} s)" if run["onset_s"] is not None else " (healthy)"))
            if run["onset_s"] is not None:
                ax.axvline(run["onset_s"], color=color, ls="--", lw=0.8)
        z = curve["scores"]["smoothed"]["zero_fpr_threshold"]
        if z is not None:
            ax.axhline(z * 1000, color="k", ls="--", lw=0.8, label=f"smoothed zero-FPR threshold {z * 1000:.1f} mm")
        ax.set_title(f"period {curve['period_s']:g} s: raw (dotted) and smoothed (solid) distance")
        ax.set_ylabel("distance (mm)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    axes[-1, 0].set_xlabel("window end t1 (s)")
    fig.tight_layout()
    save(fig, out_dir, "roc_scores")

# ---------------------------------------------------------------------------- sweep
def sweep_summary(d, out_dir):
    """Per group of the sweep (its axes' values), the AUC and the share of faulty runs detected
    per fault label, and the false alarms an hour of healthy windows, with 95 % intervals."""
    rows = d["rows"]
    groups = []
    for r in rows:
        key = ", ".join(f"{a}={r['group'][a]}" for a in d["axes"]) or "all jobs"
        if key not in groups:
            groups.append(key)
    faults = []
    for r in rows:
        if r["fault"] != "none" and r["fault"] not in faults:
            faults.append(r["fault"])
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8))
    width = 0.8 / max(1, len(faults))
    panels = [("auc", "AUC of the window score", (0.0, 1.02)),
              ("detected_share", "faulty runs detected after onset", (0.0, 1.02))]
    for ax, (key, title, ylim) in zip(axes[:2], panels):
        for k, fault in enumerate(faults):
            xs, ys, lo, hi = [], [], [], []
            for g, name in enumerate(groups):
                for r in rows:
                    key_r = ", ".join(f"{a}={r['group'][a]}" for a in d["axes"]) or "all jobs"
                    v = r[key]
                    if key_r == name and r["fault"] == fault and v["estimate"] is not None:
                        xs.append(g + (k - (len(faults) - 1) / 2) * width)
                        ys.append(v["estimate"])
                        lo.append(v["estimate"] - (v["low"] if v["low"] is not None else v["estimate"]))
                        hi.append((v["high"] if v["high"] is not None else v["estimate"]) - v["estimate"])
            ax.errorbar(xs, ys, yerr=[lo, hi], fmt="o", capsize=4, label=fault)
        ax.set_title(title)
        ax.set_ylim(*ylim)
        ax.set_xticks(range(len(groups)))
        ax.set_xticklabels(groups, rotation=20, ha="right", fontsize=7)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, title="fault", title_fontsize=7)
    ax = axes[2]
    xs, ys, lo, hi = [], [], [], []
    for g, name in enumerate(groups):
        for r in rows:
            key_r = ", ".join(f"{a}={r['group'][a]}" for a in d["axes"]) or "all jobs"
            v = r["false_alarms_per_h"]
            if key_r == name and r["fault"] == "none" and v["estimate"] is not None:
                xs.append(g)
                ys.append(v["estimate"])
                lo.append(v["estimate"] - v["low"])
                hi.append(v["high"] - v["estimate"])
    ax.errorbar(xs, ys, yerr=[lo, hi], fmt="s", color="k", capsize=4)
    ax.set_title("false alarms per hour of healthy windows")
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels(groups, rotation=20, ha="right", fontsize=7)
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    fig.suptitle(f"sweep of {d['jobs']} jobs: estimates and 95 % bootstrap intervals "
                 f"({d['resamples']} resamples of whole jobs)")
    fig.tight_layout()
    save(fig, out_dir, "sweep_summary")


# ---------------------------------------------------------------------------- detect --swarm
def robot_colour(k):
    """Robot k's colour, from a palette without the flag's red."""
    palette = ["tab:blue", "tab:green", "tab:purple", "tab:orange", "tab:brown", "tab:pink",
               "tab:olive", "tab:cyan", "tab:gray"]
    return palette[k % len(palette)]


def flagged_windows(body):
    return [w for w in body["windows"] if not w["skipped"] and w["fault"]]


def swarm_tracks(d, out_dir):
    """Every robot's track; the flagged robots' predicted clouds at their flagged windows."""
    fig_ctx = d["figure"]
    fig, ax = plt.subplots(figsize=(11, 8))
    draw_arena(ax, fig_ctx["arena_radius_m"])
    for k, b in enumerate(d["bodies"]):
        colour = robot_colour(k)
        path = b["observed_path"]
        name = shown(b["body"])
        ax.plot([p[1] for p in path], [p[2] for p in path], color=colour,
                lw=1.8 if b["flagged"] else 0.8, zorder=3,
                label=f"{name} (flagged)" if b["flagged"] else name)
        if path:
            ax.plot(path[0][1], path[0][2], "o", ms=5, mfc="white", mec=colour, zorder=4)
        for w in flagged_windows(b):
            if "endpoints_m" not in w:
                continue
            ax.plot([e[0] for e in w["endpoints_m"]], [e[1] for e in w["endpoints_m"]], ".",
                    ms=2, color=colour, alpha=0.5, zorder=2,
                    label="predicted endpoints of a flagged window")
            ax.add_patch(covariance_ellipse(w["predicted_mean_m"], w["predicted_cov_m2"],
                                            d["position_noise_m"], fig_ctx["ellipse_threshold"],
                                            color=colour, lw=0.8, zorder=2))
            ax.plot(*w["observed_m"], "x", ms=7, mew=2, color=FAULTY, zorder=5,
                    label="observed at the end of a flagged window")
            ax.annotate(f"{name} {w['t1_s']:g}", w["observed_m"], textcoords="offset points",
                        xytext=(5, 5), fontsize=7)
    robots = f"{len(d['bodies'])} robot" + ("" if len(d["bodies"]) == 1 else "s")
    ax.set_title(f"{run_name(d)}: a swarm of {robots}, windows of "
                 f"{d['period_s']:g} s\n({d['samples']} rollouts each, neighbours "
                 f"{shown(d['neighbours'])}, fidelity {fidelity_name(d)}; open circles: starts; "
                 "labels: robot and window end t1 in s)")
    unique_legend(ax, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    save(fig, out_dir, "detect_swarm_tracks")


def swarm_p_values(d, out_dir):
    """Each robot's p-value against the window end, with the threshold when it is on p."""
    fig, ax = plt.subplots(figsize=(10, 5.5))
    floor = 1e-12
    for k, b in enumerate(d["bodies"]):
        ws = [w for w in b["windows"] if not w["skipped"]]
        ax.semilogy([w["t1_s"] for w in ws], [max(w["p_value"], floor) for w in ws], "o-",
                    ms=3, lw=1.0, color=robot_colour(k), label=shown(b["body"]))
        flags = flagged_windows(b)
        ax.plot([w["t1_s"] for w in flags], [max(w["p_value"], floor) for w in flags], "x",
                ms=8, mew=2, color=FAULTY, label="fault flag raised")
    if d["score_name"] == "surprise":
        ax.axhline(10 ** -d["threshold"], color="k", ls="--", lw=1,
                   label=f"threshold p = {10 ** -d['threshold']:.2g} (applied)")
        rule = "p-value at or below the threshold"
    else:
        rule = f"score '{d['score_name']}' (not the p-value) over its threshold"
    if d.get("onset_s") is not None:
        ax.axvline(d["onset_s"], color=FAULTY, lw=1.2, ls=":",
                   label=f"fault onset {d['onset_s']:g} s")
    ax.set_xlabel("window end t1 (s)")
    ax.set_ylabel(f"p-value of the observed endpoint (below {floor:g}: at {floor:g})")
    ax.set_title(f"{run_name(d)}: each robot's p-value per {d['period_s']:g} s window\n"
                 f"(the flag: {rule})")
    ax.grid(True, alpha=0.3)
    unique_legend(ax, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    save(fig, out_dir, "detect_swarm_p_values")


FIGURES = {
    "detect": [detect_trajectory, detect_windows, detect_scores, detect_reliability],
    "detect_swarm": [swarm_tracks, swarm_p_values],
    "repeats": [repeats_endpoints, repeats_rates, repeats_reliability],
    "roc": [roc_curves, roc_scores],
    "sweep": [sweep_summary],
}


def one_line(error):
    """An exception as one line: its kind and message (a missing key named as such)."""
    if isinstance(error, KeyError):
        text = f"missing key {error}"
    else:
        text = f"{type(error).__name__}: {error}" if str(error) else type(error).__name__
    text = " ".join(text.split())
    return text if len(text) <= 300 else text[:300] + "..."


def main(argv):
    if len(argv) != 4 or argv[1] not in FIGURES:
        sys.stderr.write(__doc__)
        return 2
    # Bad data, or a figure that cannot be drawn from it: one line on stderr and exit status 2,
    # never a traceback.
    try:
        with open(argv[2], encoding="utf-8") as f:
            data = json.load(f)
        if not isinstance(data, dict):
            raise ValueError("not a JSON object")
        for draw in FIGURES[argv[1]]:
            draw(data, argv[3])
    except Exception as e:  # noqa: BLE001
        sys.stderr.write(f"plot_figures: {argv[2]}: {one_line(e)}\n")
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
