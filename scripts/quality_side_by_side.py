#!/usr/bin/env python3
"""Two runs of scripts/quality.sh side by side, one row per sequence and reference mode.

Usage: quality_side_by_side.py LABEL_A OUT_A LABEL_B OUT_B
  OUT_A, OUT_B  the output folders of two `scripts/quality.sh OUT ...` runs (e.g. the
                default configuration and configs/thesis.yaml)
Prints a Markdown table: for every row of OUT_A/runs.tsv (which quality.sh writes), the
precision and drift % of the path (generated sequences) or the SIFT agreement (real
frames) of both runs. Reads only runs.tsv and report.json; no third-party module.
"""
import json
import os
import sys


def figures(run_dir):
    """(precision, drift %) of a generated sequence, or (SIFT agreement, None) of real frames."""
    try:
        with open(os.path.join(run_dir, "report.json")) as f:
            q = json.load(f).get("quality", {})
    except (OSError, ValueError):
        return None
    if "ground_truth" in q:
        g = q["ground_truth"]
        return g.get("precision"), g.get("drift_percent_of_path")
    if "sift" in q:
        return q["sift"].get("agreement"), None
    return None


def cell(v, fmt):
    return "—" if v is None else fmt % v


def main(label_a, out_a, label_b, out_b):
    try:
        with open(os.path.join(out_a, "runs.tsv")) as f:
            rows = [line.rstrip("\n").split("\t") for line in f if line.strip()]
    except OSError as e:
        print(f"{out_a}/runs.tsv: {e.strerror} (written by scripts/quality.sh)", file=sys.stderr)
        return 2
    print(f"| sequence | seed | reference | {label_a}: precision (SIFT agreement) | {label_a}: drift % | "
          f"{label_b}: precision (SIFT agreement) | {label_b}: drift % |")
    print("|---|---|---|---|---|---|---|")
    for run, label, seed, ref in rows:
        a, b = figures(os.path.join(out_a, run)), figures(os.path.join(out_b, run))
        if a is None or b is None:
            print(f"{run}: missing from {out_a if a is None else out_b}", file=sys.stderr)
            continue
        print(f"| {label} | {seed} | {ref} | {cell(a[0], '%.3f')} | {cell(a[1], '%.2f')} | "
              f"{cell(b[0], '%.3f')} | {cell(b[1], '%.2f')} |")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 5:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        sys.exit(2)
    sys.exit(main(*sys.argv[1:]))
