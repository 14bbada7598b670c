# Shared by scripts/quality.sh and scripts/hard_scenes.sh (sourced after common.sh):
# the runs of a quality table and the record of them in OUT/runs.tsv.

# quality_runs_setup OUT [KEY=VALUE | FILE.yaml ...]: the config overrides of every run
# (a FILE.yaml is passed as --config), the simulator, OUT and its runs.tsv (appended to:
# both scripts may share OUT).
quality_runs_setup() {
  out="$1"
  shift
  uwme_config_overrides "$@"
  uwme_require_sim
  mkdir -p "$out"
  touch "$out/runs.tsv"
}

# quality_runs_record RUN LABEL SEED REFERENCE: one line of OUT/runs.tsv (an earlier
# line of the same run folder is replaced).
quality_runs_record() {
  local name tmp
  name="$(basename "$1")"
  tmp="$out/runs.tsv.tmp"
  awk -F'\t' -v n="$name" '$1 != n' "$out/runs.tsv" >"$tmp" && mv "$tmp" "$out/runs.tsv"
  printf '%s\t%s\t%s\t%s\n' "$name" "$2" "$3" "$4" >>"$out/runs.tsv"
}

field() {  # field REPORT.json PYTHON-EXPRESSION-ON-q
  python3 -c "import json,sys; q=json.load(open(sys.argv[1]))['quality']; print($2)" "$1"
}

ground_truth_row() {  # ground_truth_row LABEL SEED REFERENCE SEQUENCE RUN: run, print its row
  local r="$5/report.json"
  "$sim" run --model reference --quiet --input "$4" --out "$5" --set host.reference="$3" "${extra[@]}"
  quality_runs_record "$5" "$1" "$2" "$3"
  printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$1" "$2" "$3" \
    "$(field "$r" "'%.3f' % q['ground_truth']['right_before_rejection']")" \
    "$(field "$r" "'%.3f' % q['ground_truth']['precision']")" \
    "$(field "$r" "'%.3f' % q['ground_truth']['recall']")" \
    "$(field "$r" "'%.2f' % q['ground_truth']['drift_px']")" \
    "$(field "$r" "'%.0f' % q['ground_truth']['path_px']")" \
    "$(field "$r" "'%.2f' % q['ground_truth']['drift_percent_of_path']")"
}

