#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang (ASan + UBSan) and runs each for a
# while on its committed seed corpus (fuzz/corpus/<target>/). Exit status 0 only if no
# target found anything; a finding is saved under BUILD/artifacts/ (reproduce with
# `BUILD/fuzz/<target> <file>`, then make it a regression test).
#
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET]   (default 60)
# Environment: UWME_FUZZ_BUILD_DIR (default build-fuzz), UWME_JOBS.
set -euo pipefail

UWME_SCRIPT_NAME="fuzz.sh"
# shellcheck source=lib/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib/common.sh"
cd "$UWME_ROOT"

seconds="${1:-60}"
[[ "$seconds" =~ ^[0-9]+$ ]] || uwme_die "SECONDS_PER_TARGET must be a whole number, got '$seconds'"
targets=(fuzz_config fuzz_image_loader)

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
  work="$build/corpus/$t"
  mkdir -p "$work" "$build/artifacts"
  uwme_info "$t: ${seconds} s on fuzz/corpus/$t (new inputs go to $work)"
  # -timeout: a file declaring a huge image makes the decoder allocate and scan it, 1-5 s
  # under ASan on a loaded machine: slow, not hung; 60 s is a hang.
  if ! "$build/fuzz/$t" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=4096 -print_final_stats=1 \
      -artifact_prefix="$build/artifacts/$t-" "$work" "$UWME_ROOT/fuzz/corpus/$t" >"$build/$t.log" 2>&1; then
    status=1
    uwme_info "$t: FOUND something (log: $build/$t.log, input: $build/artifacts/$t-*)"
    grep -E "ERROR|runtime error|terminate|SUMMARY" "$build/$t.log" | head -5 >&2 || true
  else
    uwme_info "$t: nothing found ($(grep -E '^stat::number_of_executed_units' "$build/$t.log" | awk '{print $2}') runs)"
  fi
done
exit "$status"
