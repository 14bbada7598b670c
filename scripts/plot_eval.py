#!/usr/bin/env python3
"""Plots of `uwme-sim eval` (called by it; also runnable by hand: plot_eval.py OUT_DIR).

criteria.png       fig. 4.8: right matches per similarity criterion
detectors.png      fig. 4.7: repeatability and right matches, Tomasi-Kanade vs Harris-Stephens
texture.png        fig. 4.14: right pairs remaining after rejecting every outlier, per
                   operator, one panel per neighbourhood m, one bar per subsampling s
texture_pairs.png  table 4.3: single operators (diagonal), sums (below), minimum (above)
robust.png         texture rejection vs RANSAC vs LMedS: precision, recall, time
All from the "all" rows (every sequence together).
Needs Debian's python3-matplotlib; says so and exits 0 without it.
"""
import csv
import os
import sys


def rows_of(out, name):
    path = os.path.join(out, name)
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if r["sequence"] == "all"]


def number(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


def main(out):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("python3-matplotlib is not installed: no plots (scripts/install_deps.sh installs it)")
        return 0

    def save(fig, name):
        fig.tight_layout()
        fig.savefig(os.path.join(out, name))
        plt.close(fig)

    crit = rows_of(out, "criteria.csv")
    if crit:
        fig, ax = plt.subplots(figsize=(6, 4), dpi=110)
        names = [r["criterion"] for r in crit]
        vals = [number(r["right_pct"]) for r in crit]
        bars = ax.bar(names, vals, color=["#888"] * len(names))
        for b, n in zip(bars, names):
            if n.startswith("MNCC"):
                b.set_color("#2a7")
        for b, v in zip(bars, vals):
            ax.text(b.get_x() + b.get_width() / 2, v + 1, f"{v:.1f}", ha="center", fontsize=8)
        ax.set_ylim(0, 105)
        ax.set_ylabel("right matches (%)")
        ax.set_title("Right matches per criterion (thesis fig. 4.8)")
        save(fig, "criteria.png")

    det = rows_of(out, "detectors.csv")
    if det:
        fig, ax = plt.subplots(figsize=(6, 4), dpi=110)
        labels = {"tomasi_kanade": "modified Tomasi-Kanade", "harris_stephens": "Harris-Stephens"}
        width = 0.38
        for i, r in enumerate(det):
            xs = [0 + (i - 0.5) * width, 1 + (i - 0.5) * width]
            vs = [number(r["repeatability_pct"]), number(r["right_pct"])]
            ax.bar(xs, vs, width, label=labels.get(r["detector"], r["detector"]))
            for x, v in zip(xs, vs):
                ax.text(x, v + 1, f"{v:.1f}", ha="center", fontsize=8)
        ax.set_xticks([0, 1])
        ax.set_xticklabels(["repeatability", "right MNCC matches"])
        ax.set_ylim(0, 105)
        ax.set_ylabel("%")
        ax.set_title("Corner detectors (thesis fig. 4.7)")
        ax.legend(fontsize=8, loc="lower right")
        save(fig, "detectors.png")

    tex = rows_of(out, "texture.csv")
    if tex:
        ms = sorted({int(r["neighbourhood"]) for r in tex})
        subs = ["1", "2", "nine"]
        ops = []
        for r in tex:
            op = f'{r["mask"]} {r["statistic"]}'
            if op not in ops:
                ops.append(op)
        fig, axes = plt.subplots(len(ms), 1, figsize=(11, 2.6 * len(ms)), dpi=100, sharex=True)
        if len(ms) == 1:
            axes = [axes]
        width = 0.27
        for ax, m in zip(axes, ms):
            for j, s in enumerate(subs):
                vals = []
                for op in ops:
                    v = [number(r["remaining_right_pct"]) for r in tex
                         if int(r["neighbourhood"]) == m and r["subsample"] == s and f'{r["mask"]} {r["statistic"]}' == op]
                    vals.append(v[0] if v else float("nan"))
                ax.bar([i + (j - 1) * width for i in range(len(ops))], vals, width, label=f"s = {s}")
            ax.set_ylim(0, 100)
            ax.set_ylabel("right kept (%)")
            ax.set_title(f"{m}×{m} neighbourhood", fontsize=9)
        axes[0].legend(fontsize=8, ncol=3, loc="lower right")
        axes[-1].set_xticks(range(len(ops)))
        axes[-1].set_xticklabels(ops, rotation=60, ha="right", fontsize=8)
        fig.suptitle("Right pairs remaining after rejecting all outliers (thesis fig. 4.14)", fontsize=10)
        save(fig, "texture.png")

    pairs = rows_of(out, "texture_pairs.csv")
    if pairs:
        ops = []
        for r in pairs:
            if r["operator1"] not in ops:
                ops.append(r["operator1"])
        grid = [[float("nan")] * len(ops) for _ in ops]
        for r in pairs:
            grid[ops.index(r["operator1"])][ops.index(r["operator2"])] = number(r["remaining_right_pct"])
        fig, ax = plt.subplots(figsize=(7, 5.5), dpi=110)
        im = ax.imshow(grid, cmap="viridis")
        for i in range(len(ops)):
            for j in range(len(ops)):
                ax.text(j, i, f"{grid[i][j]:.1f}", ha="center", va="center", color="w", fontsize=8)
        ax.set_xticks(range(len(ops)))
        ax.set_yticks(range(len(ops)))
        ax.set_xticklabels(ops, rotation=45, ha="right", fontsize=8)
        ax.set_yticklabels(ops, fontsize=8)
        fig.colorbar(im, ax=ax, label="right kept (%)")
        ax.set_title("Table 4.3: below diagonal sum, diagonal single, above minimum", fontsize=9)
        save(fig, "texture_pairs.png")

    rob = rows_of(out, "robust.csv")
    if rob:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.8), dpi=110)
        names = [r["method"] for r in rob]
        width = 0.38
        prec = [number(r["precision"]) for r in rob]
        rec = [number(r["recall"]) for r in rob]
        a1.bar([i - width / 2 for i in range(len(names))], prec, width, label="precision")
        a1.bar([i + width / 2 for i in range(len(names))], rec, width, label="recall")
        a1.set_xticks(range(len(names)))
        a1.set_xticklabels(names)
        a1.set_ylim(0, 1.05)
        a1.legend(fontsize=8, loc="lower right")
        a1.set_title("Outlier rejection", fontsize=9)
        a2.bar(names, [number(r["ms_per_frame_pair"]) for r in rob], color="#c63")
        a2.set_ylabel("ms per frame pair")
        a2.set_title("Time (this machine)", fontsize=9)
        save(fig, "robust.png")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: plot_eval.py EVAL_OUT_DIR")
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
