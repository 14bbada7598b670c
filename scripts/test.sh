#!/usr/bin/env bash
# Installs what is missing, builds SystemC (cached), configures and builds the
# project in Release and runs every test. Exit status: 0 only if all tests pass.
#
# Usage: scripts/test.sh [--sanitize] [--quick]
#   --sanitize   build into build-sanitize/ with -DUWME_SANITIZE=ON (ASan + UBSan;
#                no benchmarks) and run the tests there
#   --quick      build and run only the unit tests and the short whole-chip runs
#                (ctest -L "unit|smoke", target uwme_quick_tests); CI runs
#                --sanitize --quick after the full suite
# Environment: SYSTEMC_HOME, SYSTEMC_SOURCE, UWME_SYSTEMC=debian, UWME_CACHE_DIR,
#   UWME_JOBS, UWME_BUILD_DIR (see docs/building.md); UWME_SLURM=0: do not start the
#   single-node Slurm (scripts/slurm_local.sh) that test_sweep_slurm submits to.
set -euo pipefail

UWME_SCRIPT_NAME="test.sh"
# shellcheck source=lib/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib/common.sh"
cd "$UWME_ROOT"

sanitize=0
quick=0
extra=()
for arg in "$@"; do
  case "$arg" in
    --sanitize) sanitize=1; extra=(-DUWME_SANITIZE=ON -DUWME_BUILD_BENCH=OFF) ;;
    --quick) quick=1 ;;
    -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "$0"; exit 0 ;;
    *) uwme_die "unknown argument '$arg' (use --sanitize, --quick)" ;;
  esac
done
ctest_select=()
if ((quick)); then
  UWME_BUILD_TARGETS=(uwme_quick_tests)
  ctest_select=(-L 'unit|smoke')
fi

if ((sanitize)); then build_dir="$(uwme_build_dir build-sanitize)"; else build_dir="$(uwme_build_dir build)"; fi

uwme_install_deps
if ((sanitize)); then
  # ASan cannot follow SystemC 2.3.4's QuickThreads coroutine switches (false reports and
  # a crash of the leak check at exit): the sanitizer build links a SystemC whose
  # SC_THREADs are POSIX threads (scripts/build_systemc.sh, cached beside the other).
  export UWME_SYSTEMC_PROCESSES=pthreads
  if [[ -n "${SYSTEMC_HOME:-}" || "${UWME_SYSTEMC:-auto}" == debian ]]; then
    uwme_info "warning: --sanitize with SYSTEMC_HOME / UWME_SYSTEMC=debian: unless that SystemC uses pthreads, expect false ASan reports in the SystemC views"
  fi
fi
uwme_setup_systemc
uwme_configure_and_build "$build_dir" ${extra[@]+"${extra[@]}"}

if ((sanitize)); then
  # ASan's defaults (leak check on) stand; UBSan stops at the first report
  # (-fno-sanitize-recover) and should say where.
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
fi

# A single-node Slurm for test_sweep_slurm (seconds to start; stopped on exit). When it
# cannot start, or UWME_SLURM=0, or not root, that one test is skipped and says why.
start_slurm() {
  if [[ "${UWME_SLURM:-1}" == 0 ]]; then
    uwme_info "Slurm: not started (UWME_SLURM=0); test_sweep_slurm skips unless a controller answers"
  elif [[ -n "${SLURM_CONF:-}" ]] || timeout 10 sinfo -h >/dev/null 2>&1; then
    uwme_info "Slurm: a controller is configured (SLURM_CONF=${SLURM_CONF:-default}); not starting one"
  elif bash "$UWME_ROOT/scripts/slurm_local.sh" status >/dev/null 2>&1; then
    uwme_info "Slurm: scripts/slurm_local.sh's is already running; leaving it running"
    eval "$(bash "$UWME_ROOT/scripts/slurm_local.sh" env)"
  elif [[ "$(id -u)" != 0 ]]; then
    uwme_info "Slurm: not started (needs root); test_sweep_slurm will be skipped"
  else
    local conf
    trap 'bash "$UWME_ROOT/scripts/slurm_local.sh" stop || true' EXIT
    if conf="$(bash "$UWME_ROOT/scripts/slurm_local.sh" start | tail -n 1)" && [[ -n "$conf" ]]; then
      export SLURM_CONF="$conf"
    else
      uwme_info "Slurm: could not start (above); test_sweep_slurm will be skipped"
    fi
  fi
}
((quick)) || start_slurm  # test_sweep_slurm is not among the quick tests

uwme_info "running the tests in $build_dir${ctest_select[*]:+ (${ctest_select[*]})}"
if ctest --test-dir "$build_dir" --output-on-failure -j "$(uwme_jobs)" ${ctest_select[@]+"${ctest_select[@]}"}; then
  uwme_info "all tests passed ($build_dir)"
else
  uwme_die "tests failed in $build_dir (output above)"
fi
