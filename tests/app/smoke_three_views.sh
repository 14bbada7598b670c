#!/usr/bin/env bash
# The short whole-chip run through the real uwme-sim: three frames of the shipped
# sequence in the reference model and, when the build has them, the RTL and TLM views.
# Passes when every run exits 0 with a complete frames.csv and report.json, and the
# RTL's and TLM's pairs.csv equal the reference model's byte for byte (the three views
# of one design). Under ASan + UBSan (scripts/test.sh --sanitize --quick) a sanitizer
# report ends the program with a non-zero status, which fails the test.
#
# Usage: smoke_three_views.sh UWME_SIM WORK_DIR SOURCE_DIR WITH_SYSTEMC(0|1)
set -euo pipefail

sim="${1:?usage: smoke_three_views.sh UWME_SIM WORK_DIR SOURCE_DIR WITH_SYSTEMC}"
work="${2:?usage: smoke_three_views.sh UWME_SIM WORK_DIR SOURCE_DIR WITH_SYSTEMC}"
src="${3:?usage: smoke_three_views.sh UWME_SIM WORK_DIR SOURCE_DIR WITH_SYSTEMC}"
with_systemc="${4:?usage: smoke_three_views.sh UWME_SIM WORK_DIR SOURCE_DIR WITH_SYSTEMC}"
frames=3

fail() { printf 'smoke_three_views: FAILED: %s\n' "$*" >&2; exit 1; }

models=(reference)
((with_systemc)) && models+=(rtl tlm)
rm -rf "$work"
mkdir -p "$work"
for m in "${models[@]}"; do
  out="$work/$m"
  "$sim" run --model "$m" --quiet --frames "$frames" --input "$src/stimuli/default" --out "$out" \
    || fail "uwme-sim run --model $m exited with status $?"
  rows=$(($(wc -l <"$out/frames.csv") - 1))
  ((rows == frames)) || fail "$m: frames.csv has $rows rows, not $frames"
  grep -q '"interrupted": *false' "$out/report.json" && ! grep -q '"error":' "$out/report.json" \
    || fail "$m: report.json is not that of a finished run"
  [[ $(wc -l <"$out/pairs.csv") -gt 100 ]] || fail "$m: pairs.csv holds fewer than 100 pairs"
  if [[ "$m" != reference ]]; then
    cmp -s "$work/reference/pairs.csv" "$out/pairs.csv" || fail "$m: pairs.csv differs from the reference model's"
  fi
done
printf 'smoke_three_views: %s: %d frames each, pairs.csv equal\n' "${models[*]}" "$frames"
