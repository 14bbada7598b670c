#!/usr/bin/env bash
# Where the design fails (docs/quality.md, "Harder scenes"): generated sequences made
# hard on purpose — periodic ripples, man-made structures, fast yaw, denser turbid water,
# many fish — run with the reference model with keyframe and mosaic references and
# reported without targets, as one Markdown table with the columns of
# scripts/quality.sh's first. The runs stay in the output folder (listed in
# OUT/runs.tsv, as quality.sh's).
#
# Usage: scripts/hard_scenes.sh [OUT] [FRAMES] [KEY=VALUE | FILE.yaml ...]
#   OUT         output folder (default out/hard_scenes; may be quality.sh's)
#   FRAMES      frames per generated sequence (default 60)
#   KEY=VALUE   further config overrides for every run; a FILE.yaml is passed as
#               --config (e.g. configs/thesis.yaml)
# Needs a built build/uwme-sim (scripts/demo.sh or scripts/test.sh builds it).
set -euo pipefail

UWME_SCRIPT_NAME="hard_scenes.sh"
# shellcheck source=lib/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib/common.sh"
# shellcheck source=lib/quality_runs.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib/quality_runs.sh"
cd "$UWME_ROOT"

case "${1:-}" in -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;; esac
out="${1:-out/hard_scenes}"
frames="${2:-60}"
quality_runs_setup "$out" "${@:3}"

# Harder scenes, reported without targets: label|scene|stimuli settings (space-separated).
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
