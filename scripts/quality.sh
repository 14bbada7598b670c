#!/usr/bin/env bash
# Measures the quality figures of docs/quality.md with the reference model:
# on generated sequences of every scene (ground truth from gt.csv) with keyframe and
# mosaic references, and, when the real Sparus II frames are there, against SIFT +
# RANSAC: the targets of docs/design.md. Prints a Markdown table per part; the runs stay
# in the output folder, listed in OUT/runs.tsv (scripts/quality_side_by_side.py puts two
# such folders side by side). scripts/hard_scenes.sh measures where the design fails.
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
# shellcheck source=lib/quality_runs.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib/quality_runs.sh"
cd "$UWME_ROOT"

case "${1:-}" in -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;; esac
out="${1:-out/quality}"
frames="${2:-60}"
sparus="${3:-../shared/data/sparus_seabed}"
quality_runs_setup "$out" "${@:4}"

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
    quality_runs_record "$run" "$(basename "$sparus")" "-" "$ref"
    r="$run/report.json"
    printf '| %s | %s | %s | %s | %s |\n' "$(basename "$sparus")" "$ref" \
      "$(field "$r" "'%d of %d' % (q['sift']['frames'] - q['sift']['frames_unrated'], q['sift']['frames'])")" \
      "$(field "$r" "q['sift']['kept_pairs_rated']")" \
      "$(field "$r" "'%.3f' % q['sift']['agreement']")"
  done
fi
