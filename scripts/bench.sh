#!/usr/bin/env bash
# The speed of the three views side by side, in one run on the same 420×288 frames
# (docs/performance.md): the reference model's kernels against OpenCV doing the
# same work (bench/bench_reference, Google Benchmark), and the whole loop of each model
# (`uwme-sim run`, accelerator + host) in simulated frames per wall second, with the
# ratios. Prints a Markdown table; --update-docs also writes it into docs/performance.md
# (between the "bench.sh" markers), so that page's table is this script's output.
#
# Usage: scripts/bench.sh [--update-docs] [OUT] [FRAMES]
#        scripts/bench.sh --baseline OTHER_SIM [--repeat R] [OUT] [FRAMES]
#   OUT     folder for the runs and the raw benchmark JSON (default out/bench)
#   FRAMES  frames of stimuli/default per model run (default 30, all of it)
#   --baseline OTHER_SIM  instead: this build's whole loop against another build's
#           uwme-sim (e.g. a worktree of the commit before a change, built the same way),
#           each model R times (default 3), the two binaries alternating, and the ratio
#           of the median wall times: what a claim "not slower" or "2x faster" rests on.
# Needs a built build/ (scripts/demo.sh or scripts/test.sh builds it). Timing belongs
# here, not in ctest: run it on an otherwise idle machine and compare within one run.
set -euo pipefail

UWME_SCRIPT_NAME="bench.sh"
# shellcheck source=lib/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib/common.sh"
cd "$UWME_ROOT"

case "${1:-}" in -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;; esac
update_docs=0
baseline=""
repeat=3
if [[ "${1:-}" == "--update-docs" ]]; then update_docs=1; shift; fi
if [[ "${1:-}" == "--baseline" ]]; then
  [[ $# -ge 2 ]] || uwme_die "--baseline needs the other build's uwme-sim"
  baseline="$2"; shift 2
  [[ -x "$baseline" ]] || uwme_die "--baseline $baseline: not an executable"
  if [[ "${1:-}" == "--repeat" ]]; then
    [[ "${2:-}" =~ ^[1-9][0-9]*$ ]] || uwme_die "--repeat needs a positive count"
    repeat="$2"; shift 2
  fi
fi
out="${1:-out/bench}"
frames="${2:-30}"
uwme_require_sim
bench="build/bench/bench_reference"
mkdir -p "$out"
# One core, as the performance goals ask (docs/design.md#performance-goals; OpenCV would
# otherwise spread the host's filters over all).
pin=()
if command -v taskset >/dev/null 2>&1; then pin=(taskset -c 0); fi

if [[ -n "$baseline" ]]; then
  for model in reference tlm rtl; do
    for ((r = 0; r < repeat; ++r)); do
      for side in baseline this; do
        bin="$sim"; [[ "$side" == baseline ]] && bin="$baseline"
        uwme_info "$side: uwme-sim run --model $model ($frames frames), run $((r + 1)) of $repeat"
        "${pin[@]}" "$bin" run --model "$model" --quiet --input stimuli/default --frames "$frames" \
          --out "$out/${side}_${model}_$r"
      done
    done
  done
  python3 - "$out" "$repeat" "$frames" "$baseline" <<'EOF'
import json, statistics, sys
out, repeat, frames, baseline = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
print("| model | baseline wall s (median) | this build wall s (median) | this / baseline |")
print("|---|---|---|---|")
for m in ("reference", "tlm", "rtl"):
    wall = {s: statistics.median(json.load(open(f"{out}/{s}_{m}_{r}/report.json"))["sim"]["wall_s"] for r in range(repeat))
            for s in ("baseline", "this")}
    print(f"| {m} | {wall['baseline']:.3f} | {wall['this']:.3f} | {wall['this'] / wall['baseline']:.3f} |")
print()
print(f"`scripts/bench.sh --baseline {baseline}`: one core (`taskset -c 0`), stimuli/default, {frames} frames, "
      f"{repeat} runs per model and build, alternating; wall time of the whole loop (report.json sim.wall_s).")
EOF
  exit 0
fi
[[ -x "$bench" ]] || uwme_die "$bench is not built (run scripts/test.sh first)"
uwme_info "reference kernels vs OpenCV (Google Benchmark, 5 repetitions)"
"${pin[@]}" "$bench" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$out/bench_reference.json" --benchmark_out_format=json >"$out/bench_reference.log" 2>&1
for model in reference tlm rtl; do
  uwme_info "uwme-sim run --model $model ($frames frames)"
  "${pin[@]}" "$sim" run --model "$model" --quiet --input stimuli/default --frames "$frames" --out "$out/run_$model"
done

table="$(python3 - "$out" "$frames" <<'EOF'
import json, sys, os
out, frames = sys.argv[1], int(sys.argv[2])
b = json.load(open(f"{out}/bench_reference.json"))
med = {x["run_name"]: x["real_time"] for x in b["benchmarks"] if x.get("aggregate_name") == "median"}
def ms(name): return med[name]
run = {m: json.load(open(f"{out}/run_{m}/report.json"))["sim"] for m in ("reference", "tlm", "rtl")}
fps = {m: run[m]["frames_per_wall_second"] for m in run}
rows = [
    ("reference model: corners + 100 matches, ms/frame", "%.2f" % ms("BM_Reference_CornersAndMatches"),
     "OpenCV, same work: %.2f ms" % ms("BM_OpenCV_CornersAndMatches"),
     "%.1f× faster" % (ms("BM_OpenCV_CornersAndMatches") / ms("BM_Reference_CornersAndMatches")), "≥ 5×"),
    ("reference model: corners only, ms/frame", "%.2f" % ms("BM_Reference_Corners"),
     "OpenCV: %.2f ms" % ms("BM_OpenCV_Corners"),
     "%.1f×" % (ms("BM_OpenCV_Corners") / ms("BM_Reference_Corners")), ""),
    ("reference model: 100 matches, ms/frame", "%.2f" % ms("BM_Reference_Matches100"),
     "OpenCV: %.2f ms" % ms("BM_OpenCV_Matches100"),
     "%.1f×" % (ms("BM_OpenCV_Matches100") / ms("BM_Reference_Matches100")), ""),
    ("whole loop, --model reference, frames/wall s", "%.1f" % fps["reference"], "", "", ""),
    ("whole loop, --model tlm, frames/wall s", "%.1f" % fps["tlm"], "peak RSS %.0f MB" % run["tlm"]["peak_rss_mb"],
     "%.1f× the RTL" % (fps["tlm"] / fps["rtl"]), "≥ 100 (500)"),
    ("whole loop, --model rtl, frames/wall s", "%.2f" % fps["rtl"], "peak RSS %.0f MB" % run["rtl"]["peak_rss_mb"],
     "%.2f× real time" % (fps["rtl"] / 25.0), "≥ 5 (25)"),
]
print("| measured | value | beside it | ratio | goal |")
print("|---|---|---|---|---|")
for r in rows: print("| " + " | ".join(r) + " |")
print()
print(f"`scripts/bench.sh`: one core (`taskset -c 0`) of {os.cpu_count()}, one process per model, one after "
      f"the other, stimuli/default, {frames} frames per run; kernel times are Google Benchmark medians of 5 "
      f"repetitions on two default frames.")
EOF
)"
printf '%s\n' "$table"

if (( update_docs )); then
  python3 - docs/performance.md "$table" <<'EOF'
import sys, re
path, table = sys.argv[1], sys.argv[2]
doc = open(path).read()
begin, end = "<!-- bench.sh begin -->", "<!-- bench.sh end -->"
if begin not in doc or end not in doc:
    sys.exit(f"{path}: no '{begin}' ... '{end}' block to update")
head, rest = doc.split(begin, 1)
_, tail = rest.split(end, 1)
open(path, "w").write(head + begin + "\n" + table + "\n" + end + tail)
EOF
  uwme_info "docs/performance.md updated"
fi
