#!/usr/bin/env python3
"""Runs of scripts/quality.sh / hard_scenes.sh side by side, one row per sequence and reference.

Usage: quality_side_by_side.py LABEL_A OUT_A LABEL_B OUT_B [LABEL OUT ...]
  OUT_A, OUT_B, ...  output folders of `scripts/quality.sh OUT ...` (and hard_scenes.sh)
                     runs with different configurations (e.g. the default and
                     configs/thesis.yaml)
Prints a Markdown table: for every row of OUT_A/runs.tsv (which both scripts write), the
precision and drift % of the path (generated sequences) or the SIFT agreement (real
frames) of every folder. Reads only runs.tsv and report.json; no third-party module.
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


def main(columns):
    label_a, out_a = columns[0]
    try:
        with open(os.path.join(out_a, "runs.tsv")) as f:
            rows = [line.rstrip("\n").split("\t") for line in f if line.strip()]
    except OSError as e:
        print(f"{out_a}/runs.tsv: {e.strerror} (written by scripts/quality.sh)", file=sys.stderr)
        return 2
    head = "".join(f" {label}: precision (SIFT agreement) | {label}: drift % |" for label, _ in columns)
    print(f"| sequence | seed | reference |{head}")
    print("|---|---|---|" + "---|---|" * len(columns))
    for run, label, seed, ref in rows:
        cells = []
        for _, out in columns:
            f = figures(os.path.join(out, run))
            if f is None:
                print(f"{run}: missing from {out}", file=sys.stderr)
                f = (None, None)
            cells += [cell(f[0], "%.3f"), cell(f[1], "%.2f")]
        print(f"| {label} | {seed} | {ref} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    args = sys.argv[1:]
    if len(args) < 4 or len(args) % 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        sys.exit(2)
    sys.exit(main([(args[i], args[i + 1]) for i in range(0, len(args), 2)]))
