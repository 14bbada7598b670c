#!/usr/bin/env bash
# The long-run check: a travelling and a revisiting generated sequence (mixed, seed 7)
# run with the default configuration, whether frames are lost for lack of pairs and how
# far the mosaic drifts (docs/quality.md, "Long runs"). Prints a Markdown table per
# sequence (with the loop closures and the pose error before and after the first) and
# draws OUT/long_runs.png (pose error against frame, the loop closures and the revisit frame
# marked; scripts/plot_long_runs.py). Sequences and runs stay in the output folder; a
# sequence whose gt.csv is there already is not generated again.
#
# Usage: scripts/long_runs.sh [OUT] [FRAMES] [MODEL] [KEY=VALUE | FILE.yaml ...]
#   OUT         output folder (default out/long_runs)
#   FRAMES      frames per sequence (default 1000; revisit_frame is round(0.75·FRAMES))
#   MODEL       tlm (default), rtl or reference
#   KEY=VALUE   further config overrides for both runs; a FILE.yaml instead is passed
#               as --config
# Needs a built build/uwme-sim (scripts/demo.sh or scripts/test.sh builds it) and
# python3; the figure needs python3-matplotlib.
set -euo pipefail

UWME_SCRIPT_NAME="long_runs.sh"
# shellcheck source=lib/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib/common.sh"
cd "$UWME_ROOT"

case "${1:-}" in -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;; esac
out="${1:-out/long_runs}"
frames="${2:-1000}"
model="${3:-tlm}"
uwme_config_overrides "${@:4}"
[[ "$frames" =~ ^[0-9]+$ && "$frames" -ge 20 ]] || uwme_die "FRAMES must be a number of at least 20, not '$frames'"
case "$model" in tlm|rtl|reference) ;; *) uwme_die "MODEL must be tlm, rtl or reference, not '$model'" ;; esac
uwme_require_sim
python=/usr/bin/python3
[[ -x "$python" ]] || python=python3
command -v "$python" >/dev/null || uwme_die "python3 is needed for the tables (scripts/install_deps.sh installs it)"
mkdir -p "$out"

plot_args=()
for trajectory in travel revisit; do
  seq="$out/seq_${trajectory}_${frames}"
  run="$out/run_${trajectory}_${frames}_${model}"
  if ! [[ -f "$seq/gt.csv" ]]; then
    uwme_info "generating $seq"
    "$sim" stimuli --out "$seq" --scene mixed --seed 7 --frames "$frames" --set trajectory="$trajectory" >/dev/null \
      || uwme_die "uwme-sim stimuli failed for $seq (messages above)"
  fi
  uwme_info "running $model on $seq"
  "$sim" run --model "$model" --quiet --input "$seq" --out "$run" ${extra[@]+"${extra[@]}"} \
    || uwme_die "uwme-sim run failed on $seq (messages above)"
  echo
  echo "### $trajectory (mixed, seed 7, $frames frames, $model)"
  echo
  # Everything from the run's files: frames.csv (status), quality.csv (pose error per
  # frame), report.json (drift and path as the program measured them).
  "$python" - "$seq" "$run" <<'EOF'
import collections, csv, json, math, os, sys

seq, run = sys.argv[1], sys.argv[2]
FIRST, WINDOW = 10, 50
with open(os.path.join(run, "frames.csv"), newline="") as f:
    frames = list(csv.DictReader(f))
word = lambda s: s.split(" (")[0]
statuses = collections.Counter(word(r["status"]) for r in frames)
bad = [r for r in frames if int(r["frame"]) >= FIRST and word(r["status"]) != "ok"]
with open(os.path.join(run, "quality.csv"), newline="") as f:
    err = {int(r["frame"]): float(r["pose_error_px"]) for r in csv.DictReader(f) if r["pose_error_px"] not in ("", "nan")}
g = json.load(open(os.path.join(run, "report.json")))["quality"]["ground_truth"]
revisit = -1
for line in open(os.path.join(seq, "sequence.yaml")):
    if line.startswith("revisit_frame:"):
        revisit = int(line.split(":")[1].split("#")[0])

rows = [("frames", len(frames)),
        (f"frames not ok from frame {FIRST} on",
         f'{len(bad)} (first: frame {bad[0]["frame"]}, {bad[0]["status"]})' if bad else 0),
        ("statuses (all frames)", ", ".join(f"{s} {n}" for s, n in sorted(statuses.items()))),
        ("drift px (last frame's pose error)", f'{g["drift_px"]:.2f} (frame {g["last_frame"]})'),
        ("path px", f'{g["path_px"]:.0f}'),
        ("drift % of path", f'{g["drift_percent_of_path"]:.2f}'),
        ("pose error max px", f'{g["pose_error_px_max"]:.2f}'),
        ("pose error mean px", f'{g["pose_error_px_mean"]:.2f}')]
if revisit > 0:
    last = max(err)
    end = min(revisit + WINDOW - 1, last)
    window = [(err[k], k) for k in range(revisit, end + 1) if k in err]
    rows += [("revisit_frame", revisit),
             (f"pose error at frame {revisit - 1} (just before)", f"{err[revisit - 1]:.2f}" if revisit - 1 in err else "-"),
             (f"smallest pose error in frames {revisit}..{end}",
              f"{min(window)[0]:.2f} (frame {min(window)[1]})" if window else "-"),
             (f"pose error at the end (frame {last})", f"{err[last]:.2f}")]
# Loop closures: frames re-acquired against an anchor LOOP_GAP or more frames older
# (frames.csv anchor_frame; host.reanchor), and the pose error before and after the first.
LOOP_GAP = 100
closures = [(int(r["frame"]), int(r["anchor_frame"])) for r in frames
            if int(r.get("anchor_frame", "-1")) >= 0 and int(r["frame"]) - int(r["anchor_frame"]) >= LOOP_GAP]
rows.append(("loop closures (frame against anchor)",
             ", ".join(f"{k} against {a}" for k, a in closures[:6]) + (" ..." if len(closures) > 6 else "")
             if closures else "none"))
if closures:
    c = closures[0][0]
    after = [(err[k], k) for k in range(c + 1, c + WINDOW + 1) if k in err]
    rows += [(f"pose error at the first closure (frame {c})", f"{err[c]:.2f}" if c in err else "-"),
             (f"smallest pose error in frames {c + 1}..{c + WINDOW}",
              f"{min(after)[0]:.2f} (frame {min(after)[1]})" if after else "-")]
print("| figure | value |")
print("|---|---|")
for k, v in rows:
    print(f"| {k} | {v} |")
EOF
  plot_args+=("$trajectory" "$seq" "$run")
done

echo
rm -f "$out/long_runs.png"  # not an earlier run's figure when this one draws none
"$python" scripts/plot_long_runs.py "$out/long_runs.png" "${plot_args[@]}" \
  || uwme_die "scripts/plot_long_runs.py failed (messages above)"
[[ -f "$out/long_runs.png" ]] && uwme_info "figure: $out/long_runs.png"
exit 0
