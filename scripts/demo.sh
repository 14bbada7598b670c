#!/usr/bin/env bash
# Installs what is missing, builds SystemC (cached) and the project (Release, in
# build/), then runs the simulator on the shipped default sequence.
#
# Usage: scripts/demo.sh
# Outputs: out/demo/{frames.csv,pairs.csv,quality.csv,report.json,mosaic.png,schedule.csv,schedule.png,viz/,waves.vcd,waves.gtkw}
set -euo pipefail

UWME_SCRIPT_NAME="demo.sh"
# shellcheck source=lib/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib/common.sh"
cd "$UWME_ROOT"

case "${1:-}" in
  "") ;;
  -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
  *) uwme_die "unknown argument '$1'" ;;
esac

uwme_install_deps
uwme_setup_systemc
build_dir="$(uwme_build_dir build)"
uwme_configure_and_build "$build_dir"

sim="$build_dir/uwme-sim"
input="stimuli/default"
out="out/demo"
[[ -x "$sim" ]] || uwme_die "$sim was not built (is app/ in place yet?)"
[[ -e "$input" ]] || uwme_die "the default sequence $input is missing"

mkdir -p "$out"
# The default model (configs/default.yaml: rtl): the whole board simulated, with the
# first frame after the initial one recorded as a VCD for GTKWave.
uwme_info "running: $sim run --input $input --out $out --viz --vcd $out/waves.vcd --set trace.start_frame=1"
rc=0
"$sim" run --input "$input" --out "$out" --viz --vcd "$out/waves.vcd" --set trace.start_frame=1 \
  --set 'trace.scopes=tb.accelerator.corner_detector,tb.accelerator.address_generator,tb.accelerator.matcher,tb.accelerator.board' \
  || rc=$?
if ((rc != 0)); then
  uwme_info "error: uwme-sim failed with exit status $rc (whatever it wrote is in $out)"
  exit "$rc"
fi

uwme_info "done; outputs in $UWME_ROOT/$out:"
for f in frames.csv pairs.csv quality.csv report.json mosaic.png schedule.png viz/match_0001.png viz/timeline_0001.png waves.vcd waves.gtkw; do
  if [[ -f "$out/$f" ]]; then
    printf '  %s\n' "$out/$f"
  else
    printf '  %s (missing)\n' "$out/$f"
  fi
done
