#!/usr/bin/env bash
# The speed of the three views side by side, in one run on the same 420×288 frames
# (docs/performance.md): the reference model's kernels against OpenCV doing the
# same work (bench/bench_reference, Google Benchmark), and the whole loop of each model
# (`uwme-sim run`, accelerator + host) in simulated frames per wall second, with the
# ratios. Prints a Markdown table; --update-docs also writes it into docs/performance.md
# (between the "bench.sh" markers), so that page's table is this script's output.
#
# Usage: scripts/bench.sh [--update-docs] [OUT] [FRAMES]
#        scripts/bench.sh --baseline COMMIT|OTHER_SIM [--repeat R] [OUT] [FRAMES]
#   OUT     folder for the runs and the raw benchmark JSON (default out/bench)
#   FRAMES  frames of stimuli/default per model run (default 30, all of it)
#   --baseline COMMIT  instead: this build (build/) against a build of COMMIT (any
#           commit-ish of this repository), made once in a cached worktree,
#           <cache>/bench/<sha> (<cache> as scripts/lib/common.sh's uwme_cache_dir), with the
#           flags of scripts/demo.sh's build, targets uwme-sim and its two decoders.
#           OTHER_SIM, an executable, is taken as the baseline's uwme-sim instead. On one
#           core (taskset -c 0), the two builds alternating, R times (default 3):
#           - each model's whole loop on stimuli/default (wall time of the process), the
#             ratio baseline / this as a speed-up;
#           - start-up: `uwme-sim --help` (median of 21), and a one-frame reference
#             run's fixed cost: its wall time less one frame's share of the FRAMES-frame
#             run, (w_FRAMES - w_1) / (FRAMES - 1);
#           - every output of each model's run compared between the builds byte for
#             byte, except the wall-clock figures (report.json sim.wall_s,
#             sim.frames_per_wall_second, sim.peak_rss_mb, stages.host.wall_us_per_frame;
#             frames.csv host_wall_us) and the simulator's work in the RTL view
#             (report.json sim.activations, the process runs, and
#             sim.clock_edges.<domain>.posedges, the edges a gated clock simulated).
#           One Markdown table; exit status 1 when any output differs.
# Needs a built build/ (scripts/demo.sh or scripts/test.sh builds it; $UWME_BUILD_DIR
# names another build folder as "this build"). Timing belongs here, not in ctest: run it
# on an otherwise idle machine and compare within one run.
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
  [[ $# -ge 2 && -n "$2" ]] || uwme_die "--baseline needs a commit or the other build's uwme-sim"
  baseline="$2"; shift 2
  if [[ "${1:-}" == "--repeat" ]]; then
    [[ "${2:-}" =~ ^[1-9][0-9]*$ ]] || uwme_die "--repeat needs a positive count"
    repeat="$2"; shift 2
  fi
fi
out="${1:-out/bench}"
frames="${2:-30}"
[[ "$frames" =~ ^[1-9][0-9]*$ ]] || uwme_die "FRAMES '$frames': not a positive count"
uwme_require_sim
# This build: build/, or $UWME_BUILD_DIR (as scripts/test.sh takes it).
build_dir="$(uwme_build_dir build)"
sim="$build_dir/uwme-sim"
[[ -x "$sim" ]] || uwme_die "$sim is not built (run scripts/demo.sh first)"
bench="$build_dir/bench/bench_reference"
mkdir -p "$out"
# One core, as the performance goals ask (docs/design.md#performance-goals; OpenCV would
# otherwise spread the host's filters over all).
pin=()
if command -v taskset >/dev/null 2>&1; then pin=(taskset -c 0); fi

# bench_build_commit COMMIT: prints the uwme-sim of COMMIT, built once into
# <cache>/bench/<sha> (a detached worktree, its build/ inside it as in any checkout).
bench_build_commit() {
  local sha dir
  sha="$(git -C "$UWME_ROOT" rev-parse --verify --quiet "$1^{commit}" 2>/dev/null)" \
    || uwme_die "--baseline $1: neither an executable nor a commit of this repository"
  dir="$(uwme_cache_dir)/bench/$sha"
  # The stamp is written after a complete build: an interrupted one is resumed.
  if [[ ! -f "$dir/build/.uwme-bench-built" ]]; then
    if [[ ! -e "$dir/.git" ]]; then
      git -C "$UWME_ROOT" worktree prune
      mkdir -p "$(dirname "$dir")"
      uwme_info "baseline: worktree of ${sha:0:12} in $dir"
      git -C "$UWME_ROOT" worktree add --detach "$dir" "$sha" >&2 \
        || uwme_die "--baseline $1: cannot make a worktree in $dir"
    fi
    uwme_setup_systemc
    local launcher=()
    if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
    # uwme_configure_and_build builds $UWME_ROOT: the baseline's tree, in a subshell.
    ( UWME_ROOT="$dir"
      UWME_BUILD_TARGETS=(uwme-sim uwme-frame-decoder uwme-video-decoder)
      uwme_configure_and_build "$dir/build" ${launcher[@]+"${launcher[@]}"} >&2 )
    touch "$dir/build/.uwme-bench-built"
  fi
  printf '%s\n' "$dir/build/uwme-sim"
}

if [[ -n "$baseline" ]]; then
  if [[ -f "$baseline" && -x "$baseline" ]]; then
    baseline_sim="$baseline"
    baseline_label="$baseline"
  else
    baseline_sim="$(bench_build_commit "$baseline")"
    baseline_label="$(git rev-parse --short=12 "$baseline^{commit}")"
  fi
  if [[ -n "${UWME_BUILD_DIR:-}" ]]; then
    this_label="$build_dir"  # a build folder of its own: which commit it is, the folder says
  else
    this_label="$(git rev-parse --short=12 HEAD 2>/dev/null || echo build)"
    [[ -z "$(git status --porcelain --untracked-files=no 2>/dev/null)" ]] || this_label+="+changes"
  fi
  uwme_info "baseline $baseline_label ($baseline_sim) against this build ($this_label, $sim), $repeat runs each"
  # The driver times every run itself (a monotonic clock around each process); the
  # children inherit its one core.
  "${pin[@]}" python3 - "$baseline_sim" "$sim" "$baseline_label" "$this_label" "$out" "$repeat" "$frames" \
    "${#pin[@]}" <<'EOF'
import csv, io, json, os, shutil, statistics, subprocess, sys, time
base_sim, this_sim, base_label, this_label, out = sys.argv[1:6]
repeat, frames, pinned = int(sys.argv[6]), int(sys.argv[7]), int(sys.argv[8]) > 0
sims = {"baseline": base_sim, "this": this_sim}
models = ("reference", "tlm", "rtl")
HELP_RUNS = 21

def timed(cmd, what):
    t0 = time.perf_counter()
    r = subprocess.run(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit(f"bench.sh: error: {what} failed (exit {r.returncode}): {r.stderr.strip().splitlines()[-1:]}")
    return wall

# Every run writes into the same folder (run/), then moves away: report.json holds the
# --out path, which must not differ between the builds.
scratch = os.path.join(out, "run")
def run_model(side, model, n, keep):
    shutil.rmtree(scratch, ignore_errors=True)
    wall = timed([sims[side], "run", "--model", model, "--quiet", "--input", "stimuli/default", "--frames", str(n),
                  "--out", scratch], f"{side}: uwme-sim run --model {model} --frames {n}")
    if keep:
        dest = os.path.join(out, side, model)
        shutil.rmtree(dest, ignore_errors=True)
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        shutil.move(scratch, dest)
    return wall

loop = {(s, m): [] for s in sims for m in models}
one = {s: [] for s in sims}
help_wall = {s: [] for s in sims}
for r in range(repeat):
    for m in models:
        for side in sims:
            print(f"bench.sh: {side}: {m}, {frames} frames, run {r + 1} of {repeat}", file=sys.stderr)
            loop[side, m].append(run_model(side, m, frames, keep=(r == 0)))
    for side in sims:
        one[side].append(run_model(side, "reference", 1, keep=False))
shutil.rmtree(scratch, ignore_errors=True)
for i in range(HELP_RUNS):
    for side in sims:
        help_wall[side].append(timed([sims[side], "--help"], f"{side}: uwme-sim --help"))

# --- outputs, byte for byte but for the wall-clock figures
WALL_JSON = (("sim", "wall_s"), ("sim", "frames_per_wall_second"), ("sim", "peak_rss_mb"),
             ("stages", "host", "wall_us_per_frame"),
             ("sim", "activations"))  # process runs: the simulator's work, what a speed-up changes
WALL_CSV = {"frames.csv": ("host_wall_us",)}
def without_wall_json(path):
    doc = json.load(open(path))
    for keys in WALL_JSON:
        node = doc
        for k in keys[:-1]:
            node = node.get(k, {}) if isinstance(node, dict) else {}
        if isinstance(node, dict):
            node.pop(keys[-1], None)
    # The edges a gated clock simulated (the simulator's work too); the edges a
    # free-running clock would have had are compared.
    for domain in (doc.get("sim", {}).get("clock_edges", {}) or {}).values():
        if isinstance(domain, dict):
            domain.pop("posedges", None)
    return doc
def without_wall_csv(path, columns):
    rows = list(csv.reader(io.StringIO(open(path, newline="").read())))
    drop = [i for i, name in enumerate(rows[0]) if name in columns] if rows else []
    return [[v for i, v in enumerate(row) if i not in drop] for row in rows]
def json_paths(x, y, path=""):
    """The key paths at which two JSON documents differ."""
    if isinstance(x, dict) and isinstance(y, dict):
        return [p for k in sorted(set(x) | set(y)) for p in json_paths(x.get(k), y.get(k), f"{path}.{k}".lstrip("."))]
    return [] if x == y else [path or "(document)"]
notes, added = {}, {}
def config_keys(doc, path="config"):
    node = doc.get("config", {})
    out = set()
    def walk(n, p):
        if isinstance(n, dict):
            for k, v in n.items():
                walk(v, f"{p}.{k}")
        else:
            out.add(p)
    walk(node, path)
    return out
def same(a, b, name):
    if name == "report.json":
        da, db = without_wall_json(a), without_wall_json(b)
        diff = json_paths(da, db)
        # Config keys this build has and the baseline does not know (options added since)
        # are not a different result: the baseline ran without them. The config hash
        # covers them, so it differs too -- excused only when nothing else in the config does.
        new_keys = sorted(config_keys(db) - config_keys(da))
        def only_new(p):  # the baseline has nothing at p, and all this build has there is new keys
            node = da
            for k in p.split("."):
                if not isinstance(node, dict) or k not in node:
                    return any(n == p or n.startswith(p + ".") for n in new_keys)
                node = node[k]
            return False
        rest = [p for p in diff if not only_new(p)]
        if new_keys and rest == ["input.config_sha256"]:
            rest = []
        if new_keys and not rest:
            added[b] = new_keys
        if rest:
            notes[b] = rest
        return not rest
    if name in WALL_CSV:
        return without_wall_csv(a, WALL_CSV[name]) == without_wall_csv(b, WALL_CSV[name])
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()
def files(root):
    return sorted(os.path.relpath(os.path.join(d, f), root) for d, _, fs in os.walk(root) for f in fs)

compare = {}
for m in models:
    a, b = os.path.join(out, "baseline", m), os.path.join(out, "this", m)
    fa, fb = files(a), files(b)
    identical = [f for f in fa if f in fb and same(os.path.join(a, f), os.path.join(b, f), os.path.basename(f))]
    differ = [f + (f" ({', '.join(notes[os.path.join(b, f)][:4])}"
                   f"{', …' if len(notes[os.path.join(b, f)]) > 4 else ''})" if os.path.join(b, f) in notes else "")
              for f in fa if f in fb and f not in identical]
    differ += [f + " (baseline only)" for f in fa if f not in fb] + [f + " (this build only)" for f in fb if f not in fa]
    compare[m] = (identical, differ, sorted({k for f in identical for k in added.get(os.path.join(b, f), [])}))

med = statistics.median
def row(what, b, t, unit_fmt):
    print(f"| {what} | {unit_fmt % b} | {unit_fmt % t} | {b / t:.2f}× |")
print(f"| measured (one core, medians) | baseline {base_label} | this build {this_label} | speed-up (baseline / this) |")
print("|---|---|---|---|")
for m in models:
    row(f"whole loop, --model {m}, {frames} frames, wall s", med(loop["baseline", m]), med(loop["this", m]), "%.3f")
row(f"start-up: `uwme-sim --help`, wall ms ({HELP_RUNS} runs)", 1e3 * med(help_wall["baseline"]),
    1e3 * med(help_wall["this"]), "%.1f")
fixed = {}
for side in sims:
    w1, wn = med(one[side]), med(loop[side, "reference"])
    fixed[side] = 1e3 * (w1 - (wn - w1) / (frames - 1)) if frames > 1 else 1e3 * w1
row("start-up: one-frame reference run less one frame's share, ms", fixed["baseline"], fixed["this"], "%.1f")
any_differ = False
for m in models:
    identical, differ, new_keys = compare[m]
    any_differ |= bool(differ)
    verdict = f"{len(identical)} identical" + (f", **{len(differ)} differ: {', '.join(differ)}**" if differ else "")
    if new_keys:
        verdict += (f" (report.json: config keys the baseline does not have, {', '.join(new_keys)}, "
                    f"and the config hash over them)")
    print(f"| outputs of --model {m} ({frames} frames) | {verdict} | | |")
print()
print(f"`scripts/bench.sh --baseline {base_label}`: {'one core (`taskset -c 0`)' if pinned else 'no taskset: all cores'}, "
      f"stimuli/default, {repeat} runs per model and build, alternating; wall time of each process (monotonic "
      f"clock); outputs compared byte for byte except the wall-clock figures and the simulator's work "
      f"({', '.join('.'.join(k) for k in WALL_JSON)}, sim.clock_edges.*.posedges "
      f"in report.json, host_wall_us in frames.csv). The runs' outputs: {out}/baseline, {out}/this.")
sys.exit(1 if any_differ else 0)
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
