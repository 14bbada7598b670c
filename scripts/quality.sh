#!/usr/bin/env bash
# Measures the quality figures of docs/quality.md with the reference model:
# on generated sequences of every scene (ground truth from gt.csv) with keyframe and
# mosaic references, and, when the real Sparus II frames are there, against SIFT +
# RANSAC; then the harder scenes (ripples, structures, fast yaw, denser water, many
# fish), reported without targets. Prints a Markdown table per part; the runs stay in
# the output folder.
#
# Usage: scripts/quality.sh [OUT] [FRAMES] [SPARUS_DIR] [KEY=VALUE...]
#   OUT         output folder (default out/quality)
#   FRAMES      frames per generated sequence (default 60)
#   SPARUS_DIR  the 384×288 Sparus II frames (default ../shared/data/sparus_seabed)
#   KEY=VALUE   further config overrides for every run, e.g. corner.p_bits=48; a
#               FILE.yaml instead is passed as --config (e.g. configs/thesis.yaml)
# Needs a built build/uwme-sim (scripts/demo.sh or scripts/test.sh builds it).
set -euo pipefail

UWME_SCRIPT_NAME="quality.sh"
# shellcheck source=lib/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib/common.sh"
cd "$UWME_ROOT"

case "${1:-}" in -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;; esac
out="${1:-out/quality}"
frames="${2:-60}"
sparus="${3:-../shared/data/sparus_seabed}"
extra=()
for kv in "${@:4}"; do
  if [[ "$kv" == *.yaml ]]; then extra+=(--config "$kv"); else extra+=(--set "$kv"); fi
done
sim="build/uwme-sim"
[[ -x "$sim" ]] || uwme_die "$sim is not built (run scripts/demo.sh first)"
mkdir -p "$out"
: >"$out/runs.tsv"  # run folder, label, seed, reference of every row (quality_side_by_side.py)

field() {  # field REPORT.json PYTHON-EXPRESSION-ON-q
  python3 -c "import json,sys; q=json.load(open(sys.argv[1]))['quality']; print($2)" "$1"
}

ground_truth_row() {  # ground_truth_row LABEL SEED REFERENCE SEQUENCE RUN: run, print its row
  local r="$5/report.json"
  "$sim" run --model reference --quiet --input "$4" --out "$5" --set host.reference="$3" "${extra[@]}"
  printf '%s\t%s\t%s\t%s\n' "$(basename "$5")" "$1" "$2" "$3" >>"$out/runs.tsv"
  printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$1" "$2" "$3" \
    "$(field "$r" "'%.3f' % q['ground_truth']['right_before_rejection']")" \
    "$(field "$r" "'%.3f' % q['ground_truth']['precision']")" \
    "$(field "$r" "'%.3f' % q['ground_truth']['recall']")" \
    "$(field "$r" "'%.2f' % q['ground_truth']['drift_px']")" \
    "$(field "$r" "'%.0f' % q['ground_truth']['path_px']")" \
    "$(field "$r" "'%.2f' % q['ground_truth']['drift_percent_of_path']")"
}

echo "| scene | seed | reference | pairs right | precision | recall | drift px | path px | drift % |"
echo "|---|---|---|---|---|---|---|---|---|"
for scene in mixed rocks sand algae turbid; do
  for seed in 1 2; do
    seq="$out/seq_${scene}_${seed}"
    [[ -f "$seq/gt.csv" ]] || "$sim" stimuli --out "$seq" --scene "$scene" --seed "$seed" --frames "$frames" >/dev/null
    for ref in keyframe mosaic; do
      ground_truth_row "$scene" "$seed" "$ref" "$seq" "$out/run_${scene}_${seed}_${ref}"
    done
  done
done

if ! [[ -d "$sparus" ]]; then
  # The real frames are not part of a clone: say so rather than drop their table silently.
  uwme_info "$sparus: no such folder; the table of real frames (SIFT + RANSAC) is left out"
else
  echo
  echo "| real frames | reference | frames rated | kept pairs rated | agreeing within 2 px |"
  echo "|---|---|---|---|---|"
  for ref in mosaic keyframe previous; do
    run="$out/run_sparus_${ref}"
    "$sim" run --model reference --quiet --input "$sparus" --out "$run" --set video.width=384 \
      --set quality.sift=true --set host.reference="$ref" "${extra[@]}"
    printf '%s\t%s\t%s\t%s\n' "$(basename "$run")" "$(basename "$sparus")" "-" "$ref" >>"$out/runs.tsv"
    r="$run/report.json"
    printf '| %s | %s | %s | %s | %s |\n' "$(basename "$sparus")" "$ref" \
      "$(field "$r" "'%d of %d' % (q['sift']['frames'] - q['sift']['frames_unrated'], q['sift']['frames'])")" \
      "$(field "$r" "q['sift']['kept_pairs_rated']")" \
      "$(field "$r" "'%.3f' % q['sift']['agreement']")"
  done
fi

# Harder scenes, reported without targets: label|scene|stimuli settings (space-separated).
echo
echo "harder scenes (reported, no targets):"
echo
echo "| scene | seed | reference | pairs right | precision | recall | drift px | path px | drift % |"
echo "|---|---|---|---|---|---|---|---|---|"
harder=(
  "ripples|ripples|"
  "structures|structures|"
  "mixed, yaw 0.5°/frame|mixed|yaw_deg_per_frame=0.5"
  "mixed, yaw 1°/frame|mixed|yaw_deg_per_frame=1"
  "mixed, yaw 2°/frame|mixed|yaw_deg_per_frame=2"
  "mixed, yaw 4°/frame|mixed|yaw_deg_per_frame=4"
  "mixed, yaw 6°/frame|mixed|yaw_deg_per_frame=6"
  "mixed, yaw 8°/frame|mixed|yaw_deg_per_frame=8"
  "mixed, yaw 10°/frame|mixed|yaw_deg_per_frame=10"
  "turbid, scattering 0.8, contrast 0.4|turbid|scattering=0.8 contrast=0.4"
  "mixed, 8 fish|mixed|moving_objects=8"
  "mixed, 16 fish|mixed|moving_objects=16"
)
i=0
for entry in "${harder[@]}"; do
  IFS='|' read -r label scene settings <<<"$entry"
  sets=()
  for kv in $settings; do sets+=(--set "$kv"); done
  i=$((i + 1))
  for seed in 1 2; do
    seq="$out/seq_harder${i}_${scene}_${seed}"
    [[ -f "$seq/gt.csv" ]] || "$sim" stimuli --out "$seq" --scene "$scene" --seed "$seed" --frames "$frames" "${sets[@]}" >/dev/null
    for ref in keyframe mosaic; do
      ground_truth_row "$label" "$seed" "$ref" "$seq" "$out/run_harder${i}_${scene}_${seed}_${ref}"
    done
  done
done
