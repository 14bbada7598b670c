#!/usr/bin/env python3
"""Plots of a `uwme-sim sweep` (called by it; also runnable by hand on a sweep.csv).

frame_time.png: the accelerator's mean frame time (ms) against the first numeric swept
key (and the keys zipped with it), one line per combination of the other swept keys,
with the 40 ms frame period.
Needs Debian's python3-matplotlib; says so and exits 0 without it.
"""
import csv
import os
import sys

FIXED = {"point", "status", "frames", "cycles_per_point", "frame_us", "frame_us_max", "budget_met", "fps_max",
         "kept_pairs", "precision", "recall", "drift_percent"}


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
    x_key = numeric[0]
    # Keys that go with x (zipped with it: one value per x value) label the axis, the
    # others make the series.
    def follows_x(k):
        seen = {}
        return all(seen.setdefault(r[x_key], r[k]) == r[k] for r in rows)
    along = [k for k in keys if k != x_key and follows_x(k)]
    others = [k for k in keys if k != x_key and k not in along]
    series = {}
    for r in rows:
        label = ", ".join(f"{k}={r[k]}" for k in others) or "frame time"
        series.setdefault(label, []).append((number(r[x_key]), number(r["frame_us"]) / 1000.0))
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=110)
    for label, pts in series.items():
        pts.sort()
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=label)
    ax.axhline(40.0, color="red", linestyle="--", linewidth=1, label="40 ms (25 frames/s)")
    ax.set_xlabel(" / ".join([x_key] + along))
    ax.set_ylabel("frame time (ms, mean over the run)")
    ax.set_title("uwme-sim sweep: accelerator frame time")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    out = os.path.join(os.path.dirname(os.path.abspath(path)), "frame_time.png")
    fig.savefig(out)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_sweep.py SWEEP.csv")
    sys.exit(main(sys.argv[1]))
