#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang (ASan + UBSan) and runs each on its
# committed seed corpus (fuzz/corpus/<target>/). Exit status 0 only if no target found
# anything; a finding is saved under BUILD/artifacts/ (reproduce with
# `BUILD/fuzz/<target> <file>`, then commit it to the corpus with a regression test).
#
# Usage: scripts/fuzz.sh [--ci | --runs N] [--seed N] [--target T] [SECONDS_PER_TARGET]
#   SECONDS_PER_TARGET  explore for this long per target (default 60), with a random
#                       seed unless --seed is given; new inputs are kept in
#                       BUILD/corpus/<target>/ and seed the next exploration
#   --runs N            reproducible: exactly N inputs per target from seed 1 (or --seed),
#                       on the committed corpus alone (a fresh work corpus), without
#                       address-space randomisation or comparison tracing: the same
#                       commit always gives the same verdict and the same statistics
#   --ci                what .ci/run does: --runs with each target's CI count (below)
#   --seed N            libFuzzer's -seed
#   --target T          only this target (fuzz_config, fuzz_image_loader); may be repeated
# Environment: UWME_FUZZ_BUILD_DIR (default build-fuzz), UWME_JOBS.
set -euo pipefail

UWME_SCRIPT_NAME="fuzz.sh"
# shellcheck source=lib/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib/common.sh"
cd "$UWME_ROOT"

all_targets=(fuzz_config fuzz_image_loader)
chosen=()
# --ci: inputs per target, about a minute each on this project's two-core machines.
declare -A ci_runs=([fuzz_config]=200000 [fuzz_image_loader]=12000)

seconds=60
runs=""
seed=""
ci=0
while (($#)); do
  case "$1" in
    --ci) ci=1 ;;
    --runs) [[ "${2:-}" =~ ^[0-9]+$ ]] || uwme_die "--runs needs a whole number"; runs="$2"; shift ;;
    --seed) [[ "${2:-}" =~ ^[0-9]+$ ]] || uwme_die "--seed needs a whole number"; seed="$2"; shift ;;
    --target) [[ " ${all_targets[*]} " == *" ${2:-} "* ]] || uwme_die "--target: one of ${all_targets[*]}"
              chosen+=("$2"); shift ;;
    -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) [[ "$1" =~ ^[0-9]+$ ]] || uwme_die "unknown argument '$1' (SECONDS_PER_TARGET, --ci, --runs N, --seed N)"
       seconds="$1" ;;
  esac
  shift
done
targets=("${all_targets[@]}")
((${#chosen[@]})) && targets=("${chosen[@]}")
reproducible=0
if ((ci)) || [[ -n "$runs" ]]; then
  reproducible=1
  seed="${seed:-1}"
fi

uwme_install_deps clang-14 libclang-rt-14-dev
build="${UWME_FUZZ_BUILD_DIR:-build-fuzz}"
[[ "$build" == /* ]] || build="$UWME_ROOT/$build"
uwme_info "configuring $build (clang, libFuzzer, ASan + UBSan; no SystemC)"
CXX=clang++-14 cmake -S "$UWME_ROOT" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DUWME_FUZZ=ON \
  -DUWME_WITH_SYSTEMC=OFF -DUWME_BUILD_TESTS=OFF -DUWME_BUILD_BENCH=OFF >/dev/null \
  || uwme_die "CMake configure of $build failed"
cmake --build "$build" -j "$(uwme_jobs)" --target "${targets[@]}" || uwme_die "build of the fuzz targets failed"

# UBSan reports are findings too (halt_on_error); leaks in the libraries' static state
# are not what this looks for.
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export ASAN_OPTIONS="detect_leaks=0"
status=0
for t in "${targets[@]}"; do
  mkdir -p "$build/artifacts"
  if ((reproducible)); then
    # Nothing from an earlier run: a fresh work corpus, and the loader's frames in a folder
    # of one name wherever the checkout is (the paths are in the messages it builds).
    work="$build/reproducible/$t"
    frames="/tmp/uwme_fuzz_reproducible/$t.frames"
    rm -rf "$work" "$frames"
    mkdir -p "$work"
    n="${runs:-${ci_runs[$t]}}"
    # What else made two runs of one seed part ways after a few thousand inputs: addresses
    # (address-space randomisation: off for this process, setarch -R) and the values that
    # comparison tracing feeds back into the mutations (process ids and descriptors of the
    # decoder process among them: -use_cmp=0). Exploring keeps both.
    budget=(-runs="$n" -seed="$seed" -reload=0 -use_cmp=0)
    # The same environment for every caller too (it lies on the stack, and so moves it).
    launch=(env -i PATH=/usr/bin:/bin "ASAN_OPTIONS=$ASAN_OPTIONS" "UBSAN_OPTIONS=$UBSAN_OPTIONS"
            "UWME_FUZZ_WORK_DIR=$frames" setarch "$(uname -m)" -R)
    uwme_info "$t: $n inputs from seed $seed on fuzz/corpus/$t"
  else
    work="$build/corpus/$t"
    mkdir -p "$work"
    budget=(-max_total_time="$seconds" ${seed:+-seed="$seed"})
    launch=()
    uwme_info "$t: ${seconds} s${seed:+ from seed $seed} on fuzz/corpus/$t (new inputs go to $work)"
  fi
  # -timeout: a file declaring a huge image makes the decoder allocate and scan it, 1-5 s
  # under ASan on a loaded machine: slow, not hung; 60 s is a hang.
  if ! ${launch[@]+"${launch[@]}"} "$build/fuzz/$t" "${budget[@]}" -timeout=60 -rss_limit_mb=4096 -print_final_stats=1 \
      -artifact_prefix="$build/artifacts/$t-" "$work" "$UWME_ROOT/fuzz/corpus/$t" >"$build/$t.log" 2>&1; then
    status=1
    uwme_info "$t: FOUND something (log: $build/$t.log, input: $build/artifacts/$t-*)"
    grep -E "ERROR|runtime error|terminate|SUMMARY" "$build/$t.log" | head -5 >&2 || true
  else
    # What a run did, without the figures that depend on the machine (time, memory).
    stat() { awk -v k="stat::$1:" '$1 == k {print $2}' "$build/$t.log"; }
    done_line="$(grep -E '^#[0-9]+[[:space:]]+DONE' "$build/$t.log" | tail -n 1 | sed -E 's/ exec\/s:.*//; s/^#[0-9]+[[:space:]]+DONE[[:space:]]+//')"
    uwme_info "$t: nothing found ($(stat number_of_executed_units) runs, $(stat new_units_added) new inputs, $done_line)"
  fi
done
exit "$status"
