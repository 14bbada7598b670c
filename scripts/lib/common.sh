# shellcheck shell=bash
# Shared helpers for the project's scripts (test.sh, demo.sh, build_systemc.sh).
# Source it; it defines functions and a few variables and runs nothing else.
#
#   UWME_ROOT      the repository root (this file lives in <root>/scripts/lib/)
#   uwme_cache_dir the one place that says where downloads and the SystemC install go

UWME_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
UWME_SCRIPT_NAME="${UWME_SCRIPT_NAME:-$(basename "${0:-uwme}")}"

uwme_info() { printf '%s: %s\n' "$UWME_SCRIPT_NAME" "$*" >&2; }
uwme_die()  { printf '%s: error: %s\n' "$UWME_SCRIPT_NAME" "$*" >&2; exit 1; }

# Where the project keeps what it downloads and builds outside any build tree.
# scripts/build_systemc.sh installs SystemC below it; docs/building.md documents it.
uwme_cache_dir() {
  printf '%s\n' "${UWME_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/uwme-vp}"
}

uwme_jobs() { printf '%s\n' "${UWME_JOBS:-$(nproc 2>/dev/null || echo 2)}"; }

# True when $1 looks like a SystemC installation (headers present).
uwme_is_systemc_install() {
  [[ -n "${1:-}" && -f "$1/include/systemc.h" && -d "$1/include/sysc" ]]
}

# Installs the missing Debian packages (the list is in install_deps.sh).
# Extra package names may be given (e.g. libsystemc-dev for UWME_SYSTEMC=debian).
uwme_install_deps() {
  bash "$UWME_ROOT/scripts/install_deps.sh" "$@"
}

# Makes SystemC available and fills the array UWME_SYSTEMC_CMAKE_ARGS with the
# -D options that tell CMake (cmake/UwmeSystemC.cmake) which SystemC to use:
#   SYSTEMC_HOME set       -> that installation, nothing is built
#   UWME_SYSTEMC=debian    -> Debian's libsystemc-dev through pkg-config
#   otherwise              -> scripts/build_systemc.sh (Accellera's source, cached)
UWME_SYSTEMC_CMAKE_ARGS=()
uwme_setup_systemc() {
  local mode="${UWME_SYSTEMC:-auto}"
  UWME_SYSTEMC_CMAKE_ARGS=()
  if [[ "$mode" == "debian" ]]; then
    uwme_info "SystemC: Debian's libsystemc-dev via pkg-config (UWME_SYSTEMC=debian)"
    uwme_install_deps libsystemc-dev
    UWME_SYSTEMC_CMAKE_ARGS=(-DUWME_SYSTEMC=debian -DSYSTEMC_HOME=)
    return 0
  elif [[ "$mode" != "auto" ]]; then
    uwme_die "UWME_SYSTEMC='$mode' is not understood (use 'debian', or leave it unset)"
  fi
  if [[ -n "${SYSTEMC_HOME:-}" ]]; then
    uwme_is_systemc_install "$SYSTEMC_HOME" \
      || uwme_die "SYSTEMC_HOME=$SYSTEMC_HOME holds no SystemC installation (no include/systemc.h); unset it or fix it"
    uwme_info "SystemC: SYSTEMC_HOME=$SYSTEMC_HOME"
    UWME_SYSTEMC_CMAKE_ARGS=(-DUWME_SYSTEMC=auto "-DSYSTEMC_HOME=$SYSTEMC_HOME")
    return 0
  fi
  local out prefix
  out="$(bash "$UWME_ROOT/scripts/build_systemc.sh")" || exit 1
  prefix="$(printf '%s\n' "$out" | tail -n 1)"
  [[ -n "$prefix" ]] || uwme_die "scripts/build_systemc.sh printed no install prefix"
  uwme_info "SystemC: $prefix"
  # An empty SYSTEMC_HOME clears one a previous configure may have cached.
  UWME_SYSTEMC_CMAKE_ARGS=(-DUWME_SYSTEMC=auto -DSYSTEMC_HOME= "-DUWME_SYSTEMC_PREFIX=$prefix")
}

# uwme_build_dir DEFAULT: the build folder, relative to the root ($UWME_BUILD_DIR
# overrides it, e.g. to keep a developer's own tree apart from build/).
uwme_build_dir() { printf '%s\n' "${UWME_BUILD_DIR:-$1}"; }

# uwme_configure_and_build BUILD_DIR [extra cmake args...]
# Configures a Release build of the whole project into BUILD_DIR and builds it
# with all cores (only the targets of the array UWME_BUILD_TARGETS when it is set).
# Needs uwme_setup_systemc to have run first.
UWME_BUILD_TARGETS=()
uwme_configure_and_build() {
  local build_dir="$1" dir; shift
  dir="$build_dir"
  [[ "$dir" == /* ]] || dir="$UWME_ROOT/$dir"
  uwme_info "configuring $build_dir (Release)"
  cmake -S "$UWME_ROOT" -B "$dir" -DCMAKE_BUILD_TYPE=Release \
    "${UWME_SYSTEMC_CMAKE_ARGS[@]}" "$@" \
    || uwme_die "CMake configure of $build_dir failed (messages above)"
  local targets=()
  ((${#UWME_BUILD_TARGETS[@]})) && targets=(--target "${UWME_BUILD_TARGETS[@]}")
  uwme_info "building $build_dir with $(uwme_jobs) jobs${targets[*]:+ (${UWME_BUILD_TARGETS[*]})}"
  cmake --build "$dir" -j "$(uwme_jobs)" ${targets[@]+"${targets[@]}"} \
    || uwme_die "build of $build_dir failed (messages above)"
}

# uwme_config_overrides [KEY=VALUE | FILE.yaml ...]: the array `extra` of uwme-sim
# arguments for them (a FILE.yaml is passed as --config, the rest as --set).
uwme_config_overrides() {
  extra=()
  local kv
  for kv in "$@"; do
    if [[ "$kv" == *.yaml ]]; then extra+=(--config "$kv"); else extra+=(--set "$kv"); fi
  done
}

# uwme_require_sim: `sim`, the built simulator (relative to the root), or a one-line error.
uwme_require_sim() {
  sim="build/uwme-sim"
  [[ -x "$sim" ]] || uwme_die "$sim is not built (run scripts/demo.sh first)"
}
