#!/usr/bin/env bash
# Installs the Debian packages the project needs, only those that are missing.
# `apt-get update` runs only when something is missing; sudo only when not root.
#
# Usage: install_deps.sh [extra-package...]
#   extra packages are installed the same way (scripts/test.sh passes
#   libsystemc-dev for UWME_SYSTEMC=debian).
set -euo pipefail

# The one list of the project's Debian 12 packages, by purpose.
UWME_DEBIAN_PACKAGES=(
  # toolchain and build system
  build-essential cmake pkg-config git ca-certificates
  # libraries: vision, linear algebra, configuration, command line, formatting, JSON,
  # SHA-256 (OpenSSL's libcrypto: the identity of a run's inputs)
  libopencv-dev libeigen3-dev libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev libssl-dev
  # PNG written and read without OpenCV's image codecs (app/png_io.h: a fast start)
  libpng-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  # real test images (/usr/share/doc/opencv-doc/examples/data)
  opencv-doc
  # waveforms: vcd2fst checks the VCD files; gtkwave views them
  gtkwave
  # scripts/build_systemc.sh: apt-get source, unpacking Accellera's tarball
  dpkg-dev xz-utils
  # tables of scripts/quality.sh and scripts/bench.sh, plots of `uwme-sim sweep`
  python3 python3-matplotlib
  # docs/images/architecture.svg from docs/architecture.dot (scripts/render_architecture.sh,
  # the architecture tests): dot and gvpr, and the font whose metrics the layout uses
  graphviz fonts-dejavu-core
  # tests/app/function_length.sh: function extents (ctags' end: field)
  universal-ctags
)

name="install_deps.sh"
wanted=("${UWME_DEBIAN_PACKAGES[@]}" "$@")

# Sets the array "missing" to those of the given packages that are not installed.
find_missing() {
  local pkg status
  missing=()
  for pkg in "$@"; do
    status="$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)"
    [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
  done
}

find_missing "${wanted[@]}"

if ((${#missing[@]} == 0)); then
  echo "$name: all ${#wanted[@]} Debian packages are installed" >&2
  exit 0
fi

sudo_cmd=()
if [[ "$(id -u)" != 0 ]]; then
  command -v sudo >/dev/null \
    || { echo "$name: error: missing packages (${missing[*]}) and not root, no sudo to install them" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
command -v apt-get >/dev/null \
  || { echo "$name: error: missing packages (${missing[*]}) and no apt-get (not a Debian system?)" >&2; exit 1; }

echo "$name: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q >&2 \
  || { echo "$name: error: apt-get update failed" >&2; exit 1; }
"${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}" >&2 \
  || { echo "$name: error: apt-get install failed for: ${missing[*]}" >&2; exit 1; }
installing=("${missing[@]}")
find_missing "${installing[@]}"
((${#missing[@]} == 0)) || { echo "$name: error: still not installed after apt-get: ${missing[*]}" >&2; exit 1; }
echo "$name: installed ${installing[*]}" >&2
