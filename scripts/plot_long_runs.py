#!/usr/bin/env python3
"""The figure of scripts/long_runs.sh (also runnable by hand):

plot_long_runs.py OUT.png LABEL SEQ_DIR RUN_DIR [LABEL SEQ_DIR RUN_DIR ...]

One line per run: quality.csv's pose error against the frame, and dashed in the same
colour 2 % of the true path flown so far (gt.csv: the image centre's frame-to-frame
motion), the drift target a frame's pose error would have if the run ended there. A
sequence.yaml with revisit_frame gets that frame marked, and the pose error just before
it and the smallest within the 50 frames from it labelled: the re-anchoring, or its lack.
Needs Debian's python3-matplotlib; says so and exits 0 without it.
"""
import csv
import math
import os
import sys

TARGET = 0.02  # drift target: 2 % of the path
WINDOW = 50    # frames from revisit_frame in which the pose should re-anchor


def number(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


def sequence_yaml(seq):
    keys = {}
    with open(os.path.join(seq, "sequence.yaml")) as f:
        for line in f:
            if ":" in line and not line.startswith((" ", "#")):
                k, v = line.split(":", 1)
                keys[k.strip()] = v.split("#")[0].strip().strip('"')
    return keys


def path_so_far(seq, width, height):
    """Cumulative true path of the image centre, by frame (frame 0: 0)."""
    cx, cy = (width - 1) / 2.0, (height - 1) / 2.0
    out, prev, total = {}, None, 0.0
    with open(os.path.join(seq, "gt.csv"), newline="") as f:
        for r in csv.DictReader(f):
            h = [float(r[f"h{i}{j}"]) for i in (1, 2, 3) for j in (1, 2, 3)]
            w = h[6] * cx + h[7] * cy + h[8]
            p = ((h[0] * cx + h[1] * cy + h[2]) / w, (h[3] * cx + h[4] * cy + h[5]) / w)
            if prev is not None:
                total += math.hypot(p[0] - prev[0], p[1] - prev[1])
            prev = p
            out[int(r["frame"])] = total
    return out


def pose_errors(run):
    with open(os.path.join(run, "quality.csv"), newline="") as f:
        rows = [(int(r["frame"]), number(r["pose_error_px"])) for r in csv.DictReader(f)]
    return [k for k, _ in rows], [e for _, e in rows]


def loop_closures(run, gap=100):
    """Frames re-acquired against an anchor `gap` or more frames older (frames.csv anchor_frame)."""
    with open(os.path.join(run, "frames.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    return [int(r["frame"]) for r in rows
            if int(r.get("anchor_frame") or -1) >= 0 and int(r["frame"]) - int(r["anchor_frame"]) >= gap]


def main(png, runs):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("python3-matplotlib is not installed: no plot (scripts/install_deps.sh installs it)")
        return 0
    fig, ax = plt.subplots(figsize=(9, 4.5), dpi=110)
    colours = ["#1f77b4", "#d62728", "#2a7", "#c63"]
    for i, (label, seq, run) in enumerate(runs):
        c = colours[i % len(colours)]
        keys = sequence_yaml(seq)
        frames, err = pose_errors(run)
        path = path_so_far(seq, int(keys["width"]), int(keys["height"]))
        ax.plot(frames, err, color=c, lw=1.2, label=f"{label}: pose error")
        ax.plot(frames, [TARGET * path.get(k, float("nan")) for k in frames], color=c, lw=0.8, ls="--",
                label=f"{label}: 2 % of the path so far")
        closures = loop_closures(run)
        if closures:
            at = dict(zip(frames, err))
            for k in closures:
                ax.plot([k], [at.get(k, float("nan"))], "|", color=c, ms=8)
            c0 = closures[0]
            ax.annotate(f"loop closed at {c0}: {at.get(c0, float('nan')):.1f} px", (c0, at.get(c0, 0)),
                        xytext=(-6, 14), textcoords="offset points", ha="right", fontsize=8, color=c,
                        arrowprops={"arrowstyle": "-", "color": c, "lw": 0.6})
        r = int(keys.get("revisit_frame", "-1"))
        if r > 0 and r - 1 in frames:
            at = dict(zip(frames, err))
            before = at[r - 1]
            end = min(r + WINDOW - 1, max(frames))
            window = [(at[k], k) for k in range(r, end + 1) if k in at and not math.isnan(at[k])]
            ax.axvline(r, color=c, lw=0.8, ls=":")
            ax.annotate(f"revisit_frame {r}", (r, 1), xycoords=ax.get_xaxis_transform(), xytext=(4, -4),
                        textcoords="offset points", color=c, fontsize=8, rotation=90, va="top")
            ax.plot([r - 1], [before], "o", color=c, ms=4)
            ax.annotate(f"{before:.1f} px at {r - 1}", (r - 1, before), xytext=(-6, 8),
                        textcoords="offset points", ha="right", fontsize=8, color=c)
            if window:
                low, k = min(window)
                ax.plot([k], [low], "v", color=c, ms=5)
                ax.annotate(f"min {low:.1f} px at {k} (of {r}..{end})", (k, low), xytext=(6, -10),
                            textcoords="offset points", fontsize=8, color=c)
    ax.set_xlabel("frame")
    ax.set_ylabel("pose error (px, mean over a 5×5 grid)")
    ax.set_ylim(bottom=-0.04 * ax.get_ylim()[1])  # room below for the smallest error's label
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title("Long runs: pose error against the ground truth", fontsize=10)
    fig.tight_layout()
    fig.savefig(png)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    if len(sys.argv) < 5 or (len(sys.argv) - 2) % 3:
        print("usage: plot_long_runs.py OUT.png LABEL SEQ_DIR RUN_DIR [LABEL SEQ_DIR RUN_DIR ...]")
        sys.exit(2)
    a = sys.argv[2:]
    sys.exit(main(sys.argv[1], [tuple(a[i:i + 3]) for i in range(0, len(a), 3)]))
