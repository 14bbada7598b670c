#!/usr/bin/env bash
# `uwme-sim sweep --emit slurm` submitted to a real Slurm controller: the job array
# (one task per point) runs, `--merge` builds sweep.csv, and every point is `ok` with
# the same measurements as the same sweep run locally with `uwme-sim sweep`.
#
# Usage: test_sweep_slurm.sh UWME_SIM WORK_DIR [SOURCE_DIR]
# The controller: $SLURM_CONF when set; else the system's configuration when a
# controller answers; else scripts/slurm_local.sh's (started or not). When no controller
# answers, the test is skipped: exit 77 (SKIP_RETURN_CODE in tests/app/CMakeLists.txt).
# WORK_DIR must be on a file system the Slurm nodes share (one node: any folder).
# UWME_SLURM_TEST_TIMEOUT: seconds to wait for the job array (default 240).
set -euo pipefail

sim="${1:?usage: test_sweep_slurm.sh UWME_SIM WORK_DIR [SOURCE_DIR]}"
work="${2:?usage: test_sweep_slurm.sh UWME_SIM WORK_DIR [SOURCE_DIR]}"
src="${3:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
wait_s="${UWME_SLURM_TEST_TIMEOUT:-240}"

say() { printf 'test_sweep_slurm: %s\n' "$*" >&2; }
fail() { say "FAILED: $*"; exit 1; }
skip() { say "SKIPPED: $*"; exit 77; }

[[ -x "$sim" ]] || fail "$sim: no such program"
sim="$(cd "$(dirname "$sim")" && pwd)/$(basename "$sim")"
if ! command -v sbatch >/dev/null || ! command -v sinfo >/dev/null; then
  skip "no Slurm client (sbatch, sinfo); scripts/slurm_local.sh start sets up a single-node Slurm"
fi
controller_answers() { timeout 10 sinfo -h -o %T >/dev/null 2>&1; }
if [[ -z "${SLURM_CONF:-}" ]] && ! controller_answers; then
  local_dir="${UWME_SLURM_DIR:-${UWME_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/uwme-vp}/slurm}"
  # Only when its slurmctld lives: a client retries a refused connection for 9 s.
  pid="$(cat "$local_dir/run/slurmctld.pid" 2>/dev/null || true)"
  if ! [[ -f "$local_dir/slurm.conf" && "$pid" =~ ^[0-9]+$ ]] || ! kill -0 "$pid" 2>/dev/null; then
    skip "no Slurm controller answers (no SLURM_CONF, no system one, scripts/slurm_local.sh's not running)"
  fi
  export SLURM_CONF="$local_dir/slurm.conf"
fi
controller_answers \
  || skip "no Slurm controller answers (SLURM_CONF=${SLURM_CONF:-unset}); scripts/slurm_local.sh start runs one"
say "Slurm controller: SLURM_CONF=${SLURM_CONF:-default}, nodes: $(sinfo -h -o '%N %T' | tr '\n' ' ')"

rm -rf "$work"
mkdir -p "$work"
work="$(cd "$work" && pwd)"
cat >"$work/sweep.yaml" <<EOF
input: $src/stimuli/default
frames: 2
model: reference
sweep:
  - zip: {match.corr_window: [7, 11], match.search_window: [13, 21]}
  - match.clock_mhz: [15, 30]
EOF
points=4
run() { "$sim" sweep --config "$work/sweep.yaml" "$@"; }

# The reference: the same sweep on this machine.
run --out "$work/local" --jobs 2 >/dev/null 2>"$work/local.err" || { cat "$work/local.err" >&2; fail "local sweep"; }

# The job array.
run --out "$work/slurm" --emit slurm >/dev/null || fail "--emit slurm"
script="$work/slurm/sweep.slurm"
bash -n "$script" || fail "$script does not parse"
start=$SECONDS
jobid="$(sbatch --parsable "$script")" || fail "sbatch rejected $script"
jobid="${jobid%%;*}"
say "submitted job array $jobid ($points tasks)"
# sbatch --wait would do, but a node that never runs the tasks must not hang the test.
while :; do
  left="$(squeue -h -j "$jobid" -o %i 2>/dev/null | wc -l)"
  ((left == 0)) && break
  if ((SECONDS - start > wait_s)); then
    scancel "$jobid" 2>/dev/null || true
    squeue -j "$jobid" >&2 || true
    fail "job array $jobid not finished after $wait_s s"
  fi
  sleep 1
done
say "job array $jobid finished in $((SECONDS - start)) s"
for ((i = 0; i < points; i++)); do
  [[ -f "$work/slurm/points/slurm-$i.log" ]] || fail "no log of array task $i (points/slurm-$i.log)"
done

run --out "$work/slurm" --merge >/dev/null 2>"$work/merge.err" \
  || { cat "$work/merge.err" "$work"/slurm/points/slurm-*.log >&2; fail "--merge"; }

# Every point ok, the same measurements as the local run.
python3 - "$work/local/sweep.csv" "$work/slurm/sweep.csv" "$points" <<'EOF' || fail "sweep.csv differs from the local run"
import csv, sys
local, slurm = (list(csv.DictReader(open(p))) for p in sys.argv[1:3])
n = int(sys.argv[3])
assert len(local) == n and len(slurm) == n, f"rows: local {len(local)}, slurm {len(slurm)}, want {n}"
cols = [c for c in ("cycles_per_point", "frame_us", "frame_us_max", "kept_pairs") if c in local[0]]
assert "cycles_per_point" in cols and "frame_us" in cols, f"columns: {list(local[0])}"
bad = []
for a, b in zip(local, slurm):
    if a["status"] != "ok" or b["status"] != "ok":
        bad.append(f"point {b['point']}: status local {a['status']}, slurm {b['status']}")
    bad += [f"point {b['point']}: {c} local {a[c]}, slurm {b[c]}" for c in cols if a[c] != b[c]]
if bad:
    sys.exit("\n".join(bad))
print(f"test_sweep_slurm: {n} points ok, {', '.join(cols)} equal to the local run", file=sys.stderr)
EOF
say "passed"
