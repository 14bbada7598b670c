#!/usr/bin/env bash
# Installs what is missing, builds SystemC (cached), configures and builds the
# project in Release and runs every test. Exit status: 0 only if all tests pass.
#
# Usage: scripts/test.sh [--sanitize]
#   --sanitize   build into build-sanitize/ with -DUWME_SANITIZE=ON (ASan + UBSan)
# Environment: SYSTEMC_HOME, SYSTEMC_SOURCE, UWME_SYSTEMC=debian, UWME_CACHE_DIR,
#   UWME_JOBS, UWME_BUILD_DIR (see docs/building.md).
set -euo pipefail

UWME_SCRIPT_NAME="test.sh"
# shellcheck source=lib/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib/common.sh"
cd "$UWME_ROOT"

sanitize=0
extra=()
for arg in "$@"; do
  case "$arg" in
    --sanitize) sanitize=1; extra=(-DUWME_SANITIZE=ON) ;;
    -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) uwme_die "unknown argument '$arg' (use --sanitize)" ;;
  esac
done

if ((sanitize)); then build_dir="$(uwme_build_dir build-sanitize)"; else build_dir="$(uwme_build_dir build)"; fi

uwme_install_deps
uwme_setup_systemc
uwme_configure_and_build "$build_dir" ${extra[@]+"${extra[@]}"}

if ((sanitize)); then
  # ASan's defaults (leak check on) stand; UBSan stops at the first report
  # (-fno-sanitize-recover) and should say where.
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
fi

uwme_info "running the tests in $build_dir"
if ctest --test-dir "$build_dir" --output-on-failure -j "$(uwme_jobs)"; then
  uwme_info "all tests passed ($build_dir)"
else
  uwme_die "tests failed in $build_dir (output above)"
fi
