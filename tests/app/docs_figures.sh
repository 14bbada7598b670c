#!/usr/bin/env bash
# The figures of docs/schedule.md, timing.md and tlm.md that come from runs, checked against
# runs of the current uwme-sim, so that the pages fail this test instead of going stale:
#   - docs/schedule.md's example rows (the fenced block under "## schedule.csv", `...`
#     lines aside) are lines of schedule.csv of `uwme-sim run --model tlm --config
#     configs/thesis.yaml --input stimuli/default`, the header its header (every run here
#     is on configs/thesis.yaml: the pages describe the thesis' loop);
#   - the figures of its "What the thesis' loop looks like", computed here from that
#     schedule.csv and frames.csv, appear in the page as written there (e.g. "82.53 ms");
#     the host speed-up said to keep the schedule periodic does, the one below it does
#     not; the 160-frame sequence it names drops the frames it names;
#   - docs/timing.md's schedule and memory figures, from its own reproduce command
#     (`--model rtl --frames 10`);
#   - docs/tlm.md's stall counters of the two views with 4 lanes.
# A figure is looked for in the page's text with line breaks read as spaces.
#
# Usage: docs_figures.sh UWME_SIM WORK_DIR SOURCE_DIR WITH_SYSTEMC(0|1)
# Without the SystemC views (WITH_SYSTEMC 0) there is no schedule: skipped (exit 77).
set -euo pipefail

usage="usage: docs_figures.sh UWME_SIM WORK_DIR SOURCE_DIR WITH_SYSTEMC"
sim="${1:?$usage}"
work="${2:?$usage}"
src="${3:?$usage}"
with_systemc="${4:?$usage}"

say() { printf 'docs_figures: %s\n' "$*" >&2; }
failures=0
bad() { say "FAILED: $*"; failures=$((failures + 1)); }
die() { say "FAILED: $*"; exit 1; }

((with_systemc)) || { say "SKIPPED: no SystemC views in this build, so no schedule.csv"; exit 77; }
[[ -x "$sim" ]] || die "$sim: no such program"
rm -rf "$work"
mkdir -p "$work"

run() {  # run OUT ARGS...: uwme-sim run, quiet, into $work/OUT, on the thesis as published
  local out="$1"
  shift
  "$sim" run --quiet --out "$work/$out" --config "$src/configs/thesis.yaml" "$@" >"$work/$out.log" 2>&1 || { cat "$work/$out.log" >&2; die "uwme-sim run $* (into $out) failed"; }
}

# The page's text on one line (markdown wraps sentences anywhere).
flat() { tr '\n' ' ' <"$1" | tr -s ' '; }

# expect PAGE TEXT WHAT: TEXT must be in PAGE.
expect() {
  local page="$1" text="$2" what="$3"
  if ! grep -qF -- "$text" "$work/$(basename "$page").flat"; then
    bad "$page: $what is '$text' in this run, not found in the page"
  fi
}

# fig FILE EXPR FORMAT: evaluates EXPR with s[k,"stage"] (start), e[k,"stage"] (end)
# and last (the highest frame) over FILE and prints it with FORMAT.
fig() {
  awk -F, -v fmt="$3" '
    NR > 1 { s[$1, $2] = $3; e[$1, $2] = $4; if ($1 + 0 > last) last = $1 + 0 }
    END { printf fmt, '"$2"' }' "$1"
}

schedule_md="docs/schedule.md"
timing_md="docs/timing.md"
tlm_md="docs/tlm.md"
for page in "$schedule_md" "$timing_md" "$tlm_md"; do
  [[ -f "$src/$page" ]] || die "$src/$page: no such file"
  flat "$src/$page" >"$work/$(basename "$page").flat"
done

# ------------------------------------------------------------ docs/schedule.md, rows
run tlm --model tlm --input "$src/stimuli/default"
csv="$work/tlm/schedule.csv"
[[ -f "$csv" ]] || die "the TLM run wrote no schedule.csv"
awk '
  /^## schedule\.csv/ { section = 1; next }
  section && /^## / { exit }
  section && !inblock && /^```/ { inblock = 1; next }
  section && inblock && /^```/ { exit }
  section && inblock { print }
' "$src/$schedule_md" >"$work/rows.txt"
[[ -s "$work/rows.txt" ]] || die "$schedule_md: no fenced block under '## schedule.csv'"
header="$(head -n 1 "$work/rows.txt")"
[[ "$header" == "$(head -n 1 "$csv")" ]] || bad "$schedule_md: the example's header '$header' is not schedule.csv's '$(head -n 1 "$csv")'"
rows=0
while IFS= read -r line; do
  [[ "$line" == "..." || -z "$line" ]] && continue
  rows=$((rows + 1))
  grep -qxF -- "$line" "$csv" || bad "$schedule_md: the example row '$line' is not a line of the TLM run's schedule.csv"
done < <(tail -n +2 "$work/rows.txt")
((rows >= 4)) || bad "$schedule_md: only $rows example rows"
say "$schedule_md: $rows example rows checked against the TLM run's schedule.csv"

# ------------------------------------------------------------ docs/schedule.md, figures
f="$work/tlm/frames.csv"
ms='%.2f ms'
expect "$schedule_md" "$(fig "$csv" '(e[1,"capture"] - s[1,"capture"]) / 1000' "last active pixel $ms later")" "frame 1's field, vsync to last pixel"
expect "$schedule_md" "$(fig "$csv" '(e[1,"corner"] - s[1,"corner"])' '%.2f µs after that the corner list is ready')" "frame 1's corner"
expect "$schedule_md" "$(fig "$csv" '(e[0,"image_up"] - s[0,"image_up"]) / 1000' "image goes up ($ms)")" "frame 0's image_up"
expect "$schedule_md" "$(fig "$csv" '(e[0,"host"] - s[0,"host"]) / 1000' "host takes $ms for it")" "frame 0's host time"
expect "$schedule_md" "$(fig "$csv" 's[1,"reference_down"] / 1000, e[1,"reference_down"] / 1000' "down from $ms to $ms")" "frame 1's reference_down"
[[ "$(fig "$csv" '(s[1,"fetch"] == e[1,"corner"])' '%d')" == 1 ]] || bad "$schedule_md: frame 1's fetch does not start at the end of its corner row"
expect "$schedule_md" "$(fig "$csv" '(e[1,"fetch"] - s[1,"fetch"])' 'takes %.2f µs')" "frame 1's fetch"
expect "$schedule_md" "$(fig "$csv" '(e[1,"match"] - s[1,"match"]) / 1000, e[1,"match"] / 1000, (e[1,"match"] - 80000) / 1000' "\`match\` takes $ms and ends at $ms, $ms into")" "frame 1's match"
expect "$schedule_md" "$(fig "$csv" '(e[1,"pairs_up"] - s[1,"pairs_up"]), (e[1,"image_up"] - s[1,"image_up"]) / 1000' "pairs (%.0f µs) and the image ($ms)")" "frame 1's pairs_up and image_up"
expect "$schedule_md" "$(fig "$csv" 'e[1,"image_up"] / 1000, (e[1,"capture"] + 40000 - e[1,"image_up"]) / 1000' "ends at $ms, $ms before frame 1's budget end")" "frame 1's last transfer and margin"
expect "$schedule_md" "$(fig "$csv" '(e[1,"host"] - s[1,"host"]) / 1000' "host takes $ms for frame 1, and frame 2's command")" "frame 1's host time"
expect "$schedule_md" "$(fig "$csv" 'e[2,"reference_down"] / 1000, (e[2,"corner"] - e[2,"reference_down"]) / 1000' "is down at $ms, $ms before frame 2's corners")" "frame 2's command"
expect "$schedule_md" "$(fig "$csv" '(e[2,"image_up"] - e[1,"image_up"]) / 1000' "takes $ms from frame 1's image up to frame 2's")" "one turn of the loop"
expect "$schedule_md" "$(fig "$csv" 'last, (s[last,"fetch"] - e[last,"corner"]) / 1000, (e[last,"match"] - 40000 * (last + 1)) / 1000, (e[last,"capture"] + 40000 - e[last,"image_up"]) / 1000' "frame %d, the last of the default sequence, waits $ms, its matching ends $ms into the next period and its last transfer $ms before")" "the last frame's wait"
expect "$schedule_md" "$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "frame_us") c = i } NR > 1 && $c > m { m = $c } END { printf "%.2f ms at most", m / 1000 }' "$f")" "the largest frame_us"
# The late frames (budget_met = 0) the page names, their slack, and the host time that
# would have made them on time (frame 1's host time less the largest lateness).
col() { awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next } { print $1 "," $c }' "$1"; }
late="$(col "$f" budget_met | awk -F, '$2 == 0 { printf "%s%s", (n++ ? ", " : ""), $1 }')"
worst="$(col "$f" slack_us | awk -F, '$2 != "" && (m == "" || $2 < m) { m = $2 } END { print m }')"
if [[ -z "$late" ]]; then
  expect "$schedule_md" "In this run no frame is late" "no late frame"
  expect "$schedule_md" "$(awk -v w="$worst" 'BEGIN { printf "the least `slack_us` is %.2f ms", w / 1000 }')" "the least slack"
else
  expect "$schedule_md" "In this run that is frame $late (" "the late frames"
  expect "$schedule_md" "$(awk -v w="$worst" 'BEGIN { printf "`slack_us` = −%.2f ms", -w / 1000 }')" "the late frame's slack"
  expect "$schedule_md" "$(fig "$csv" '(e[1,"host"] - s[1,"host"] + '"$worst"') / 1000' "host model of at most $ms per frame")" "the host time that keeps every frame on time"
fi

# From frame 2 on, frame k's reference goes down within frame k's own period.
[[ "$(awk -F, 'NR > 1 && $2 == "reference_down" && $1 >= 2 && ($3 < 40000 * $1 || $4 > 40000 * ($1 + 1)) { n++ } END { print n + 0 }' "$csv")" == 0 ]] \
  || bad "$schedule_md: says reference_down of frame k >= 2 runs within frame k's period; not in this run"

# The host speed-up the page names keeps every frame on time; one less does not.
speedup="$(grep -oE 'host\.cpu_speedup` ≥ [0-9]+' "$work/schedule.md.flat" | grep -oE '[0-9]+$' | head -n 1 || true)"
if [[ -z "$speedup" ]]; then
  bad "$schedule_md: no '\`host.cpu_speedup\` ≥ N' found"
else
  waits() {  # frames that missed their deadline (budget_met = 0)
    col "$1" budget_met | awk -F, '$2 == 0 { n++ } END { print n + 0 }'
  }
  run fast --model tlm --input "$src/stimuli/default" --set host.cpu_speedup="$speedup"
  run slower --model tlm --input "$src/stimuli/default" --set host.cpu_speedup=$((speedup - 1))
  [[ "$(waits "$work/fast/frames.csv")" == 0 ]] || bad "$schedule_md: with host.cpu_speedup=$speedup frames are still late"
  [[ "$(waits "$work/slower/frames.csv")" != 0 ]] || bad "$schedule_md: with host.cpu_speedup=$((speedup - 1)) no frame is late: $speedup is not the least"
fi

# The 160-frame sequence: the frames dropped, with the status the page quotes.
"$sim" stimuli --out "$work/seq160" --frames 160 --seed 1 --scene sand >"$work/seq160.log" 2>&1 || { cat "$work/seq160.log" >&2; die "uwme-sim stimuli failed"; }
expect "$schedule_md" "build/uwme-sim stimuli --out out/seq160 --frames 160 --seed 1 --scene sand" "the 160-frame sequence's command"
expect "$schedule_md" "build/uwme-sim run --model tlm --config configs/thesis.yaml --input out/seq160 --out out/seq160_tlm --set host.keep_reference=false" "the 160-frame run"
run long --model tlm --input "$work/seq160" --set host.keep_reference=false
run long_kept --model tlm --input "$work/seq160"
[[ "$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "status") c = i } NR > 1 && $c ~ /^dropped/ { n++ } END { print n + 0 }' "$work/long_kept/frames.csv")" == 0 ]] \
  || bad "$schedule_md: says the 160 frames with the reference kept drop nothing; they do"
dropped="$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "status") c = i } NR > 1 && $c ~ /^dropped/ { printf "%s%s", (n++ ? " and " : ""), $1 }' "$work/long/frames.csv")"
expect "$schedule_md" "drops frames $dropped (status" "the frames dropped on 160 generated frames"
status="$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "status") c = i } NR > 1 && $c ~ /^dropped/ { print $c; exit }' "$work/long/frames.csv")"
expect "$schedule_md" "(status \`$status\`)" "the dropped frames' status"
after="$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "status") c = i } NR > 1 && $c ~ /^dropped/ { k = $1 } END { print k + 1 }' "$work/long/frames.csv")"
[[ "$(fig "$work/long/schedule.csv" "(s[$after,\"fetch\"] == e[$after,\"corner\"])" '%d')" == 1 ]] \
  || bad "$schedule_md: says frame $after, after the drops, is matched without a wait; it waits"

# ------------------------------------------------------------ docs/timing.md
run rtl --model rtl --input "$src/stimuli/default" --frames 10
rcsv="$work/rtl/schedule.csv"
expect "$timing_md" "$(fig "$rcsv" '(e[1,"capture"] - s[1,"capture"]) / 1000' "last active pixel $ms later")" "frame 1's capture"
expect "$timing_md" "$(fig "$rcsv" 'e[1,"corner"] - s[1,"corner"]' '%.2f µs after the last pixel')" "frame 1's corner"
expect "$timing_md" "$(fig "$rcsv" 's[1,"reference_down"] / 1000' "for frame 1 at %.1f ms (frame 0 needs only its mosaic)")" "frame 1's command"
expect "$timing_md" "$(fig "$rcsv" 's[2,"reference_down"] / 1000, e[2,"reference_down"] - s[2,"reference_down"]' "for frame 2 at %.1f ms, %.1f µs of PCI (the prediction alone")" "frame 2's command"
expect "$timing_md" "$(fig "$rcsv" 'e[2,"corner"] / 1000' "before frame 2's corners are ready at %.1f ms")" "frame 2's corners"
expect "$timing_md" "$(fig "$rcsv" '(s[2,"fetch"] - e[2,"corner"]) / 1000' "Frame 2's \`fetch\` starts $ms")" "frame 2's wait"
expect "$timing_md" "$(fig "$rcsv" 'e[1,"capture"] / 1000, e[1,"match"] / 1000' "from the end of the field (%.1f ms) to %.1f ms")" "frame 1's fetch and match"
expect "$timing_md" "$(fig "$rcsv" 'e[1,"pairs_up"] - s[1,"pairs_up"], (e[1,"image_up"] - s[1,"image_up"]) / 1000, (e[1,"image_up"] - 40000) / 1000' "%.0f µs and $ms after the last result; frame 1's results are at the host %.1f ms after its field began")" "frame 1's results at the host"
expect "$timing_md" "$(fig "$rcsv" '(e[2,"image_up"] - 80000) / 1000, (e[last,"image_up"] - 40000 * last) / 1000, last' "frame 2's %.1f ms, and so on: %.1f ms for frame %d")" "the growing latency"
expect "$timing_md" "$(fig "$rcsv" '(e[1,"reference_down"] - s[1,"reference_down"] + e[1,"pairs_up"] - s[1,"pairs_up"] + e[1,"image_up"] - s[1,"image_up"]) / 1000, (e[1,"reference_down"] - s[1,"reference_down"] + e[1,"image_up"] - s[1,"image_up"]) / 1000' "all three PCI transfers ($ms, %.2f of them the two images)")" "frame 1's PCI time"

# Memory traffic: the row misses of the 10-frame run, per memory.
misses="$(python3 -c '
import json, sys
m = json.load(open(sys.argv[1]))["memory"]
print("%d / %d in the frame memories and %d in the reference memory" % (m["frame_memory0"]["row_misses"], m["frame_memory1"]["row_misses"], m["reference_memory"]["row_misses"]))
' "$work/rtl/report.json")"
expect "$timing_md" "$misses" "the row misses of the 10-frame run"

# The sweep of every field (configs/sweep_fields2.yaml): each row of the page's table is
# what the sweep's points did (their drops, misses, steady state and timing closure).
"$sim" sweep --config "$src/configs/sweep_fields2.yaml" --out "$work/sweep_fields2" --jobs 2 >"$work/sweep_fields2.log" 2>&1 \
  || { cat "$work/sweep_fields2.log" >&2; die "uwme-sim sweep configs/sweep_fields2.yaml failed"; }
while IFS= read -r row; do
  grep -qxF -- "$row" "$src/$timing_md" || bad "$timing_md: the every-field sweep's row '$row' is not a line of the page"
done < <(python3 - "$work/sweep_fields2/sweep.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
def verdict(r):
    if r["status"] != "ok": return "failed"
    if int(r["dropped"]) > 0: return "drops"
    m = int(r["deadline_misses"])
    if m == 0 and r["steady_state"] == "1":
        return "**keeps up**" if r["timing_closure"] == "1" else "keeps up"
    return f"{m} late" + ("" if r["steady_state"] == "1" else ", falling behind")
table = {}
for r in rows:
    key = (r["pci.bytes_per_clock"], r["match.arrays"], r["corner.n_points"])
    table.setdefault(key, {})[r["match.clock_mhz"]] = verdict(r)
for (pci, arrays, points), v in table.items():
    print(f"| {pci} | {arrays} | {points} | {v['15']} | {v['19']} | {v['25']} |")
PY
)

# ------------------------------------------------------------ docs/tlm.md
# The matcher's stall counters of the two views with 4 lanes.
run rtl4 --model rtl --input "$src/stimuli/default" --frames 10 --set match.arrays=4
run tlm4 --model tlm --input "$src/stimuli/default" --frames 10 --set match.arrays=4
stalls="$(python3 -c '
import json, sys
s = [json.load(open(p))["stages"]["match"]["stall_cycles_per_frame"] for p in sys.argv[1:]]
print("%.0f against %.0f clocks per frame with 4 lanes on 10 frames" % (s[0], s[1]))
' "$work/rtl4/report.json" "$work/tlm4/report.json")"
expect "$tlm_md" "$stalls" "the stall counters with 4 lanes (RTL against TLM)"

if ((failures)); then
  die "$failures figure(s) differ from the runs (the runs are in $work)"
fi
say "$schedule_md, $timing_md and $tlm_md agree with the runs"
