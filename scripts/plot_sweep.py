#!/usr/bin/env python3
"""Plots of a `uwme-sim sweep` (called by it; also runnable by hand on a sweep.csv).

frame_time.png: the accelerator's worst frame time (ms) against the window size (the
first numeric swept key, match.corr_window / match.search_window first, and the keys
zipped with it), one line per combination of the other swept keys (e.g. one per
match.array), with the 40 ms frame period.
resources.png: the resource model's LEs and DSP elements (with the EP1S25's capacity) and
memory bits against the same axis, the same lines (docs/resources.md).
pareto.png: frame time against LEs for every point, the non-dominated points among those
that fit the device, drop no frame and meet timing closure (no other such point is both
faster and smaller) marked and joined; the others crossed out: red for not fitting or
dropping frames, grey for a clock above its block's maximum (docs/resources.md).
Needs Debian's python3-matplotlib; says so and exits 0 without it.
"""
import csv
import os
import sys

# sweep.csv's measured columns (by name; every other column is a swept key).
FIXED = {"point", "status", "frames", "dropped", "cycles_per_point", "frame_us", "frame_us_max", "budget_met",
         "fps_max", "kept_pairs", "le", "dsp", "memory_bits", "fits_device", "timing_closure",
         "deadline_misses", "sustained_fps", "steady_state", "precision", "recall", "drift_percent"}
WINDOW_KEYS = ["match.corr_window", "match.search_window"]
DEVICE = {"le": 25660, "dsp": 80}  # EP1S25F672, thesis table 6.11


def number(v):
    try:
        return float(v)
    except ValueError:
        return None


def main(path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("python3-matplotlib is not installed: no plots (scripts/install_deps.sh installs it)")
        return 0
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["status"] == "ok"]
    if not rows:
        print("no finished point to plot")
        return 0
    keys = [k for k in rows[0].keys() if k not in FIXED]
    numeric = [k for k in keys if all(number(r[k]) is not None for r in rows)]
    if not numeric:
        print("no numeric swept key to plot against")
        return 0
    x_key = next((k for k in WINDOW_KEYS if k in numeric), numeric[0])
    # Keys that go with x (zipped with it: one value per x value) label the axis, the
    # others make the series.
    def follows_x(k):
        seen = {}
        return all(seen.setdefault(r[x_key], r[k]) == r[k] for r in rows)
    along = [k for k in keys if k != x_key and follows_x(k)]
    others = [k for k in keys if k != x_key and k not in along]
    def label_of(r):
        return ", ".join(f"{k}={r[k]}" for k in others)

    def series_of(column, scale=1.0):
        series = {}
        for r in rows:
            y = number(r.get(column, ""))
            if y is not None:
                series.setdefault(label_of(r), []).append((number(r[x_key]), y * scale))
        for pts in series.values():
            pts.sort()
        return series

    # Series that coincide (e.g. AB1 and AS1 take the same cycles) stay visible.
    styles = [("-", "o"), ("--", "s"), (":", "^"), ("-.", "D")]

    def style(i):
        return {"linestyle": styles[i % len(styles)][0], "marker": styles[i % len(styles)][1]}

    x_label = " / ".join([x_key] + along)
    folder = os.path.dirname(os.path.abspath(path))

    def finish_frame_time_plot(fig, ax, xlabel, title, name):
        # The 40 ms period and the frame-time axis of both frame-time plots.
        ax.axhline(40.0, color="red", linestyle="--", linewidth=1, label="40 ms (25 frames/s)")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("frame time (ms, worst frame of the run)")
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(folder, name))
        plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    for i, (label, pts) in enumerate(series_of("frame_us_max", 1e-3).items()):
        ax.plot([p[0] for p in pts], [p[1] for p in pts], **style(i), label=label or "frame time")
    finish_frame_time_plot(fig, ax, x_label, "uwme-sim sweep: accelerator frame time", "frame_time.png")

    if any(number(r.get("sustained_fps", "")) is not None for r in rows):
        # Real time (report.json "realtime"): what the loop sustained and how many frames
        # missed their deadline, the schedule's verdicts rather than a busy time.
        fig, axes = plt.subplots(2, 1, figsize=(7, 7), dpi=110, sharex=True)
        for ax, column, title in zip(axes, ["sustained_fps", "deadline_misses"],
                                     ["frames processed per second of video", "deadline misses"]):
            for i, (label, pts) in enumerate(series_of(column).items()):
                ax.plot([p[0] for p in pts], [p[1] for p in pts], **style(i), label=label or column)
            ax.set_ylabel(title)
            ax.grid(True, alpha=0.3)
        axes[0].axhline(25.0, color="red", linestyle="--", linewidth=1, label="25 frames/s (50 with video.fields = 2)")
        axes[0].set_title("uwme-sim sweep: real time (docs/timing.md)")
        axes[0].legend(fontsize=7)
        axes[-1].set_xlabel(x_label)
        fig.tight_layout()
        fig.savefig(os.path.join(folder, "realtime.png"))
        plt.close(fig)

    if not any(number(r.get("le", "")) is not None for r in rows):
        print("no resource columns in sweep.csv: no resources.png / pareto.png")
        return 0

    fig, axes = plt.subplots(3, 1, figsize=(7, 9), dpi=110, sharex=True)
    for ax, column, title in zip(axes, ["le", "dsp", "memory_bits"],
                                 ["logic elements (LE)", "DSP 9-bit elements", "memory bits"]):
        for i, (label, pts) in enumerate(series_of(column).items()):
            ax.plot([p[0] for p in pts], [p[1] for p in pts], **style(i), label=label or column)
        if column in DEVICE:
            ax.axhline(DEVICE[column], color="red", linestyle="--", linewidth=1, label="EP1S25F672")
        ax.set_ylabel(title)
        ax.grid(True, alpha=0.3)
    axes[0].set_title("uwme-sim sweep: resource model (docs/resources.md)")
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel(x_label)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "resources.png"))
    plt.close(fig)

    # Pareto: minimise both frame time (the worst frame: what the 40 ms budget is about)
    # and LEs.
    # A point that does not fit the device, drops frames or clocks a block above its
    # maximum (timing_closure 0) is no design choice: drawn, but never on the front.
    pts = [(number(r["le"]), number(r["frame_us_max"]) / 1000.0, r) for r in rows
           if number(r.get("le", "")) is not None and number(r["frame_us_max"]) is not None]
    misfit = [p for p in pts if number(p[2].get("fits_device", "")) == 0 or number(p[2].get("dropped", ""))]
    unclosed = [p for p in pts if p not in misfit and number(p[2].get("timing_closure", "")) == 0]
    feasible = [p for p in pts if p not in misfit and p not in unclosed]
    front = [p for p in feasible
             if not any(q[0] <= p[0] and q[1] <= p[1] and (q[0] < p[0] or q[1] < p[1]) for q in feasible)]
    front.sort(key=lambda p: p[0])
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    ax.scatter([p[0] for p in feasible], [p[1] for p in feasible], color="grey", s=20,
               label="sweep points (feasible)")
    if misfit:
        ax.scatter([p[0] for p in misfit], [p[1] for p in misfit], color="red", marker="x", s=24,
                   label="infeasible: does not fit the device or drops frames")
    if unclosed:
        ax.scatter([p[0] for p in unclosed], [p[1] for p in unclosed], color="grey", marker="x", s=32,
                   label="infeasible: fails timing closure (a clock above its maximum)")
    ax.plot([p[0] for p in front], [p[1] for p in front], color="C0", marker="o", markersize=8,
            drawstyle="steps-post", label="non-dominated")
    for le, ms, r in front:
        text = ", ".join(f"{k.split('.')[-1]}={r[k]}" for k in keys)
        ax.annotate(text, (le, ms), textcoords="offset points", xytext=(4, 4), fontsize=6)
    ax.axvline(DEVICE["le"], color="red", linestyle=":", linewidth=1, label="EP1S25F672 LEs")
    finish_frame_time_plot(fig, ax, "logic elements (LE, resource model)", "uwme-sim sweep: frame time vs logic",
                           "pareto.png")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_sweep.py SWEEP.csv")
    sys.exit(main(sys.argv[1]))
