#!/usr/bin/env bash
# scripts/bench.sh --baseline with two fake builds (no build needed, nothing timed): the
# outputs' comparison ignores the wall-clock fields and the simulator's work (process runs,
# a gated clock's simulated edges) only, names a file that differs and
# fails on it; a baseline that is neither an executable nor a commit is a one-line error.
# Runs bench.sh from a scratch copy of scripts/ whose build/uwme-sim is a fake.
# Usage: bench_baseline.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src="$1" work="$2"
rm -rf "$work"
mkdir -p "$work/root/scripts/lib" "$work/root/build" "$work/root/stimuli/default"
cp "$src/scripts/bench.sh" "$work/root/scripts/"
cp "$src/scripts/lib/common.sh" "$work/root/scripts/lib/"

# A uwme-sim that writes a run's files; wall-clock figures change with every run.
fake() {
  cat >"$1" <<'SIM'
#!/usr/bin/env bash
[[ "${1:-}" == "--help" ]] && { echo "usage: uwme-sim"; exit 0; }
out=""; model=""
while [[ $# -gt 0 ]]; do
  case "$1" in --out) out="$2"; shift ;; --model) model="$2"; shift ;; esac
  shift
done
mkdir -p "$out"
wall="0.$RANDOM"
printf 'frame,pairs,host_wall_us,status\n0,3,%s,ok\n' "$RANDOM" >"$out/frames.csv"
printf 'x,y\n1,2\n' >"$out/pairs.csv"
config='"config": {"match": {"n": 15}}, "input": {"config_sha256": "h1"}'
free=100
printf '{"sim": {"model": "%s", "wall_s": %s, "frames_per_wall_second": %s, "peak_rss_mb": %s, "activations": {"pal_source": %s}, "clock_edges": {"pixel": {"posedges": %s, "free_running_posedges": %s}}}, "stages": {"host": {"wall_us_per_frame": %s, "model": 1}}, %s}\n' \
  "$model" "$wall" "$RANDOM" "$RANDOM" "$RANDOM" "$RANDOM" "$free" "$RANDOM" "$config" >"$out/report.json"
SIM
  chmod +x "$1"
}
fake "$work/root/build/uwme-sim"
fake "$work/baseline-sim"
fake "$work/other-sim"  # the same but for one pair
# shellcheck disable=SC2016  # $out is the fake's own variable, written as is
sed -i 's/^printf .x,y.*/printf "x,y\\n1,5\\n" >"$out\/pairs.csv"/' "$work/other-sim"

# One with a config key the others do not have (an option added since: the config hash
# differs with it), one with an existing key changed.
fake "$work/newkey-sim"
sed -i 's/^config=.*/config='"'"'"config": {"match": {"n": 15}, "trace": {"format": "vcd"}}, "input": {"config_sha256": "h2"}'"'"'/' \
  "$work/newkey-sim"
fake "$work/changed-sim"
sed -i 's/^config=.*/config='"'"'"config": {"match": {"n": 25}}, "input": {"config_sha256": "h3"}'"'"'/' "$work/changed-sim"

# The edges a free-running clock would have had are a result (the simulated ones and the
# process runs are the simulator's work, which changes with every run of the fake).
fake "$work/freerun-sim"
sed -i 's/^free=100/free=101/' "$work/freerun-sim"

fail() { echo "bench_baseline.sh: FAIL: $*" >&2; exit 1; }

# Same outputs but for the wall-clock fields: identical, exit 0, one table.
"$work/root/scripts/bench.sh" --baseline "$work/baseline-sim" --repeat 1 "$work/out" 2 >"$work/same.md" 2>"$work/same.err" \
  || fail "identical outputs: exit $? ($(tail -n 1 "$work/same.err"))"
for m in reference tlm rtl; do
  grep -q "^| outputs of --model $m (2 frames) | 3 identical |" "$work/same.md" || fail "no '3 identical' row for $m"
done
grep -q "^| whole loop, --model rtl, 2 frames, wall s |" "$work/same.md" || fail "no whole-loop row"
grep -q "^| start-up: \`uwme-sim --help\`" "$work/same.md" || fail "no start-up row"
[[ "$(grep -c '^|---' "$work/same.md")" == 1 ]] || fail "not one table"

# pairs.csv differs: named, exit 1.
if "$work/root/scripts/bench.sh" --baseline "$work/other-sim" --repeat 1 "$work/out" 2 \
  >"$work/differ.md" 2>"$work/differ.err"; then
  fail "a differing pairs.csv passed"
fi
grep -q "1 differ: pairs.csv" "$work/differ.md" || fail "pairs.csv not named: $(cat "$work/differ.md")"
if "$work/root/scripts/bench.sh" --baseline "$work/freerun-sim" --repeat 1 "$work/out" 2 \
  >"$work/freerun.md" 2>/dev/null; then
  fail "a differing free-running edge count passed"
fi
grep -q "1 differ: report.json (sim.clock_edges.pixel.free_running_posedges)" "$work/freerun.md" \
  || fail "the free-running edges are not named: $(grep outputs "$work/freerun.md")"

# This build has a config key the baseline does not know: not a difference, but named.
cp "$work/newkey-sim" "$work/root/build/uwme-sim"
"$work/root/scripts/bench.sh" --baseline "$work/baseline-sim" --repeat 1 "$work/out" 2 >"$work/newkey.md" 2>"$work/newkey.err" \
  || fail "a new config key counted as a difference: $(grep outputs "$work/newkey.md")"
grep -q "3 identical (report.json: config keys the baseline does not have, config.trace.format, and the config hash" \
  "$work/newkey.md" || fail "the new key is not named: $(grep outputs "$work/newkey.md")"
# A key both have, with another value: a difference, named.
cp "$work/changed-sim" "$work/root/build/uwme-sim"
if "$work/root/scripts/bench.sh" --baseline "$work/baseline-sim" --repeat 1 "$work/out" 2 >"$work/changed.md" 2>/dev/null; then
  fail "a changed config key passed"
fi
grep -q "1 differ: report.json (config.match.n, input.config_sha256)" "$work/changed.md" \
  || fail "the changed key is not named: $(grep outputs "$work/changed.md")"
fake "$work/root/build/uwme-sim"

# Neither an executable nor a commit (the scratch root is no repository).
if "$work/root/scripts/bench.sh" --baseline no-such-commit "$work/out" 2 >/dev/null 2>"$work/bad.err"; then
  fail "--baseline no-such-commit passed"
fi
if [[ "$(wc -l <"$work/bad.err")" != 1 ]] || ! grep -q "no-such-commit" "$work/bad.err"; then
  fail "not one line naming the baseline: $(cat "$work/bad.err")"
fi
echo "bench_baseline.sh: ok"
