#!/usr/bin/env bash
# Builds Accellera SystemC from source with its own CMake (C++17, Release, static)
# and installs it into the project's cache, outside every build tree:
#
#   <cache>/systemc-<version>-cxx17      <cache> = $UWME_CACHE_DIR, or
#                                        ${XDG_CACHE_HOME:-$HOME/.cache}/uwme-vp
#
# Where the source comes from, first match wins:
#   SYSTEMC_HOME=<install>   an existing installation: nothing is built, it is used
#   SYSTEMC_SOURCE=<path>    a release tarball or a source checkout (e.g. a 3.0.x clone)
#   (default)                Accellera's release tarball as Debian's source archive
#                            carries it (systemc_<v>.orig.tar.gz, unchanged upstream),
#                            fetched with `apt-get source --download-only` through a
#                            private apt configuration derived from the machine's apt
#                            sources, and checked against the SHA256 in the .dsc.
#
# UWME_SYSTEMC_PROCESSES=pthreads builds a second install, <cache>/systemc-<v>-cxx17-pthreads,
# whose SC_THREADs are POSIX threads (Accellera's ENABLE_PTHREADS) instead of QuickThreads
# coroutines: the sanitizer build (scripts/test.sh --sanitize) links it, because
# AddressSanitizer cannot follow 2.3.4's coroutine switches (a thread that ends switches
# without telling it; it then scans a freed stack at exit and reports stale stack poison
# when an exception is thrown; docs/building.md).
#
# Static: the kernel's calls into itself and the models' calls into the kernel are then
# direct calls, not PLT calls open to interposition; measured 8 % less CPU time for the
# default RTL run than the shared library (docs/performance.md).
# A finished install carries a stamp (.uwme-stamp); a repeated run with the same
# source, compiler and kind of library only finds it and returns. The install prefix is printed as
# the last line of stdout; progress goes to stderr, build output to <cache>/logs/.
#
# Usage: build_systemc.sh [--print-prefix]
#   --print-prefix   print the prefix of an already built install for the selected
#                    source and exit (1 if there is none); never downloads or builds.
#                    cmake/UwmeSystemC.cmake uses it when no UWME_SYSTEMC_PREFIX is given.
#   --print-deb-src  print the deb-src entries derived from the machine's apt sources
#                    (what the private apt configuration would use) and exit.
set -euo pipefail

UWME_SCRIPT_NAME="build_systemc.sh"
# shellcheck source=lib/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib/common.sh"

readonly CXX_STD=17
readonly LIBRARY_KIND=static
readonly PROCESSES="${UWME_SYSTEMC_PROCESSES:-quickthreads}"
case "$PROCESSES" in
  quickthreads) suffix="" pthreads_flag=OFF ;;
  pthreads) suffix="-pthreads" pthreads_flag=ON ;;
  *) uwme_die "UWME_SYSTEMC_PROCESSES='$PROCESSES' is not understood (use quickthreads or pthreads)" ;;
esac
readonly DEBIAN_SOURCE_PACKAGE="${UWME_SYSTEMC_DEBIAN_PACKAGE:-systemc}"

die() { uwme_die "$@"; }
info() { uwme_info "$@"; }

print_only=0 print_deb_src=0
case "${1:-}" in
  "") ;;
  --print-prefix) print_only=1 ;;
  --print-deb-src) print_deb_src=1 ;;
  -h|--help) sed -n '2,/^set -euo/{/^set -euo/d;s/^# \{0,1\}//;p}' "${BASH_SOURCE[0]}"; exit 0 ;;
  *) die "unknown argument '$1' (see --help)" ;;
esac

# --- helpers ------------------------------------------------------------------

# The install prefix whose stamp records this source identity and compiler, if any.
find_stamped_prefix() {
  local identity="$1" d
  for d in "$cache"/systemc-*-cxx"$CXX_STD$suffix"; do
    [[ -f "$d/.uwme-stamp" ]] || continue
    # Installs stamped before the variant existed are QuickThreads ones.
    if [[ "$PROCESSES" == pthreads ]]; then
      grep -qxF "processes=pthreads" "$d/.uwme-stamp" || continue
    else
      ! grep -qxF "processes=pthreads" "$d/.uwme-stamp" || continue
    fi
    grep -qxF "source=$identity" "$d/.uwme-stamp" || continue
    grep -qxF "compiler=$compiler_id" "$d/.uwme-stamp" || continue
    grep -qxF "libraries=$LIBRARY_KIND" "$d/.uwme-stamp" || continue
    [[ -f "$d/lib/cmake/SystemCLanguage/SystemCLanguageConfig.cmake" ]] || continue
    printf '%s\n' "$d"
    return 0
  done
  return 1
}

sha256_of() { sha256sum -- "$1" | cut -d' ' -f1; }

# "M.m.p" (plus "-pre" for a prerelease) read from a source tree's sc_ver.h.
version_of_tree() {
  local h="$1/src/sysc/kernel/sc_ver.h" v
  v="$(awk '$1 == "#define" && $2 == "SC_VERSION_MAJOR" { ma = $3 }
            $1 == "#define" && $2 == "SC_VERSION_MINOR" { mi = $3 }
            $1 == "#define" && $2 == "SC_VERSION_PATCH" { pa = $3 }
            $1 == "#define" && $2 == "SC_IS_PRERELEASE" { pre = $3 }
            END { if (ma != "" && mi != "" && pa != "") printf "%s.%s.%s%s", ma, mi, pa, (pre == "1" ? "-pre" : "") }' "$h")"
  [[ "$v" =~ ^[0-9]+\.[0-9]+\.[0-9]+(-pre)?$ ]] || return 1
  printf '%s\n' "$v"
}

# Version in a tarball's name (systemc-2.3.4.tar.gz, systemc_2.3.4.orig.tar.gz), if any.
version_of_tarball_name() {
  local n
  n="$(basename "$1")"
  [[ "$n" =~ ^[Ss]ystem[Cc][-_]([0-9]+\.[0-9]+\.[0-9]+) ]] && printf '%s\n' "${BASH_REMATCH[1]}"
}

# Writes the deb-src equivalents of the machine's apt sources into $1/sources.list
# (one-line format) and $1/sources.list.d/uwme-derived.sources (deb822).
derive_deb_src() {
  local out="$1" list parts f base sl="" sp=""
  # The machine's own source locations, as apt itself resolves them.
  eval "$(apt-config shell sl Dir::Etc::sourcelist/f sp Dir::Etc::sourceparts/d 2>/dev/null)" || true
  list="${UWME_APT_SOURCES_LIST:-${sl:-/etc/apt/sources.list}}"
  parts="${UWME_APT_SOURCES_PARTS:-${sp:-/etc/apt/sources.list.d}}"
  parts="${parts%/}"

  : >"$out/sources.list"
  : >"$out/sources.list.d/uwme-derived.sources"
  local one_line=() deb822=()
  [[ -f "$list" ]] && one_line+=("$list")
  if [[ -d "$parts" ]]; then
    for f in "$parts"/*; do
      base="$(basename "$f")"
      [[ -f "$f" ]] || continue
      [[ "$base" == *.disabled* ]] && continue           # switched off by the machine
      [[ "$base" =~ ^[A-Za-z0-9_.-]+$ ]] || continue      # names apt itself ignores
      case "$base" in
        *.list) one_line+=("$f") ;;
        *.sources) deb822+=("$f") ;;
      esac
    done
  fi

  # One-line entries: "deb [options] URI suite [component...]" -> "deb-src ...".
  if ((${#one_line[@]})); then
    awk '{ sub(/#.*/, "") }
         $1 != "deb" && $1 != "deb-src" { next }
         /cdrom:/ { next }
         { sub(/^[ \t]*deb(-src)?[ \t]+/, "deb-src "); sub(/[ \t]+$/, ""); if (!seen[$0]++) print }' \
      "${one_line[@]}" >"$out/sources.list"
  fi

  # deb822 stanzas: Types containing deb (or deb-src) become "Types: deb-src"; every
  # other field (URIs, Suites, Components, Signed-By with an inline key, ...) is kept
  # as written. Comment lines are dropped, "Enabled: no" stanzas skipped.
  local file
  for file in ${deb822[@]+"${deb822[@]}"}; do
    awk '
      function reset() { n = 0; want = 0; enabled = 1; cdrom = 0 }
      function flush(  i) {
        if (n > 0 && want && enabled && !cdrom) { for (i = 1; i <= n; i++) print line[i]; print "" }
        reset()
      }
      BEGIN { reset() }
      /^#/ { next }
      /^[ \t]*$/ { flush(); next }
      /^[ \t]/ { if (n > 0) line[++n] = $0; next }
      {
        name = tolower(substr($0, 1, index($0, ":") - 1)); value = substr($0, index($0, ":") + 1)
        if (name == "types") {
          k = split(value, t, /[ \t]+/)
          for (i = 1; i <= k; i++) if (t[i] == "deb" || t[i] == "deb-src") want = 1
          line[++n] = "Types: deb-src"; next
        }
        if (name == "enabled" && tolower(value) ~ /no/) enabled = 0
        if (name == "uris" && value ~ /cdrom:/) cdrom = 1
        line[++n] = $0
      }
      END { flush() }' "$file" >>"$out/sources.list.d/uwme-derived.sources"
  done
  [[ -s "$out/sources.list" || -s "$out/sources.list.d/uwme-derived.sources" ]]
}

# Downloads Debian's source package with a private apt state under $cache/apt,
# verifies the orig tarball against the .dsc, and keeps the verified tarball in
# $cache/downloads/debian with a VERIFIED marker.
fetch_debian_orig() {
  command -v apt-get >/dev/null \
    || die "apt-get not found: set SYSTEMC_SOURCE to a SystemC tarball or checkout, or SYSTEMC_HOME to an installation"
  local apt_dir="$cache/apt" dl="$cache/downloads/debian" log="$cache/logs/apt.log"
  rm -rf "${apt_dir:?}/etc"
  mkdir -p "$apt_dir/etc/sources.list.d" "$apt_dir/lists/partial" "$apt_dir/cache/archives/partial" "$cache/logs"
  derive_deb_src "$apt_dir/etc" \
    || die "found no 'deb' entries in the machine's apt sources to derive deb-src entries from"
  local opts=(
    -o "Dir::Etc::sourcelist=$apt_dir/etc/sources.list"
    -o "Dir::Etc::sourceparts=$apt_dir/etc/sources.list.d"
    -o "Dir::State::Lists=$apt_dir/lists"
    -o "Dir::Cache=$apt_dir/cache"
    -o "Dir::Cache::pkgcache="
    -o "Dir::Cache::srcpkgcache="
  )
  : >"$log"
  info "fetching Debian's '$DEBIAN_SOURCE_PACKAGE' source package (private apt state in $apt_dir)"
  if ! apt-get "${opts[@]}" update >>"$log" 2>&1; then
    info "warning: apt-get update reported errors (see $log); trying the download anyway"
  fi
  rm -rf "$dl.tmp"
  mkdir -p "$dl.tmp"
  (cd "$dl.tmp" && apt-get "${opts[@]}" source --download-only "$DEBIAN_SOURCE_PACKAGE") >>"$log" 2>&1 \
    || die "apt-get source --download-only $DEBIAN_SOURCE_PACKAGE failed; log: $log"

  local dscs=("$dl.tmp"/*.dsc)
  [[ ${#dscs[@]} == 1 && -f "${dscs[0]}" ]] || die "expected exactly one .dsc from apt-get source in $dl.tmp"
  local dsc="${dscs[0]}" entry expected size name
  # "Checksums-Sha256:" is followed by " <sha256> <size> <file>" lines.
  entry="$(awk '/^Checksums-Sha256:/ { on = 1; next }
                on && /^[ \t]/ { if ($3 ~ /\.orig\.tar\.(gz|xz|bz2|lzma)$/) { print $1, $2, $3; exit } ; next }
                on { exit }' "$dsc")"
  [[ -n "$entry" ]] || die "$(basename "$dsc") lists no orig tarball under Checksums-Sha256"
  read -r expected size name <<<"$entry"
  [[ "$name" == */* || ! -f "$dl.tmp/$name" ]] && die "$name named by $(basename "$dsc") was not downloaded"
  local actual actual_size
  actual="$(sha256_of "$dl.tmp/$name")"
  actual_size="$(stat -c %s "$dl.tmp/$name")"
  if [[ "$actual" != "$expected" || "$actual_size" != "$size" ]]; then
    die "checksum mismatch for $name: $(basename "$dsc") says sha256 $expected ($size bytes), the file has $actual ($actual_size bytes); refusing it (kept in $dl.tmp)"
  fi
  info "verified $name: sha256 $actual ($size bytes) matches Checksums-Sha256 of $(basename "$dsc")"
  # Only Accellera's unchanged release is used: Debian's packaging and patches go.
  find "$dl.tmp" -maxdepth 1 -type f ! -name "$name" ! -name '*.dsc' -delete
  {
    printf 'file=%s\n' "$name"
    printf 'sha256=%s\n' "$actual"
    printf 'dsc=%s\n' "$(basename "$dsc")"
  } >"$dl.tmp/VERIFIED"
  rm -rf "$dl"
  mv "$dl.tmp" "$dl"
  rm -rf "${apt_dir:?}/lists" "${apt_dir:?}/cache"   # the indexes are not needed any more
}

if [[ $print_deb_src == 1 ]]; then
  tmp="$(mktemp -d)"
  trap 'rm -rf "$tmp"' EXIT
  mkdir -p "$tmp/sources.list.d"
  derive_deb_src "$tmp" || die "found no 'deb' entries in the machine's apt sources"
  echo "# one-line entries (sources.list)"
  cat "$tmp/sources.list"
  echo "# deb822 entries (sources.list.d/uwme-derived.sources)"
  cat "$tmp/sources.list.d/uwme-derived.sources"
  exit 0
fi

# --- an existing installation wins --------------------------------------------
if [[ -n "${SYSTEMC_HOME:-}" ]]; then
  uwme_is_systemc_install "$SYSTEMC_HOME" \
    || die "SYSTEMC_HOME=$SYSTEMC_HOME holds no SystemC installation (no include/systemc.h); unset it or fix it"
  [[ $print_only == 1 ]] || info "SYSTEMC_HOME=$SYSTEMC_HOME is a SystemC installation; nothing to build"
  printf '%s\n' "$SYSTEMC_HOME"
  exit 0
fi

cache="$(uwme_cache_dir)"
if [[ $print_only == 1 ]]; then
  [[ -d "$cache" ]] || exit 1
else
  mkdir -p "$cache" || die "cannot create the cache folder $cache"
fi
cache="$(cd "$cache" && pwd)"
cxx="${CXX:-c++}"
compiler_id="$("$cxx" --version 2>/dev/null | sed -n 1p)" || true
[[ -n "$compiler_id" ]] || die "no C++ compiler found ('$cxx --version' failed); install build-essential"

# --- which source? ------------------------------------------------------------
if [[ $print_only == 0 ]]; then
  # One build at a time per cache (test.sh and demo.sh may run side by side).
  if command -v flock >/dev/null; then
    exec 9>"$cache/.lock"
    flock 9
  fi
fi

kind="" identity="" origin="" src_dir="" tarball=""
if [[ -n "${SYSTEMC_SOURCE:-}" ]]; then
  src="$(realpath -e -- "$SYSTEMC_SOURCE" 2>/dev/null)" || die "SYSTEMC_SOURCE=$SYSTEMC_SOURCE does not exist"
  if [[ -d "$src" ]]; then
    [[ -f "$src/src/sysc/kernel/sc_ver.h" && -f "$src/CMakeLists.txt" ]] \
      || die "SYSTEMC_SOURCE=$src is not a SystemC source tree (no src/sysc/kernel/sc_ver.h or CMakeLists.txt)"
    kind=dir src_dir="$src"
    identity="dir:$src"
    if rev="$(git -C "$src" rev-parse HEAD 2>/dev/null)"; then
      identity+="@$rev"
      # Local changes make a different source: hash them into the identity.
      if [[ -n "$(git -C "$src" status --porcelain --untracked-files=no 2>/dev/null)" ]]; then
        identity+="+diff:$(git -C "$src" diff HEAD 2>/dev/null | sha256sum | cut -c1-16)"
      fi
    fi
    origin="directory $src"
  elif [[ -f "$src" ]]; then
    kind=tarball tarball="$src"
    identity="sha256:$(sha256_of "$src")"
    origin="tarball $src"
  else
    die "SYSTEMC_SOURCE=$src is neither a tarball nor a directory"
  fi
else
  kind=debian
  marker="$cache/downloads/debian/VERIFIED"
  if [[ -f "$marker" ]]; then
    name="$(sed -n 's/^file=//p' "$marker")"
    sum="$(sed -n 's/^sha256=//p' "$marker")"
    if [[ -n "$name" && -f "$cache/downloads/debian/$name" && "$(sha256_of "$cache/downloads/debian/$name")" == "$sum" ]]; then
      tarball="$cache/downloads/debian/$name"
      identity="sha256:$sum"
    fi
  fi
fi

if [[ -n "$identity" ]] && prefix="$(find_stamped_prefix "$identity")"; then
  [[ $print_only == 1 ]] || info "SystemC already built from this source: $prefix"
  printf '%s\n' "$prefix"
  exit 0
fi
[[ $print_only == 0 ]] || exit 1

if [[ $kind == debian && -z "$tarball" ]]; then
  fetch_debian_orig
  name="$(sed -n 's/^file=//p' "$cache/downloads/debian/VERIFIED")"
  tarball="$cache/downloads/debian/$name"
  identity="sha256:$(sed -n 's/^sha256=//p' "$cache/downloads/debian/VERIFIED")"
  if prefix="$(find_stamped_prefix "$identity")"; then
    info "SystemC already built from this source: $prefix"
    printf '%s\n' "$prefix"
    exit 0
  fi
fi
[[ $kind == debian ]] && origin="Debian source package $DEBIAN_SOURCE_PACKAGE: $(basename "$tarball") ($(sed -n 's/^dsc=//p' "$cache/downloads/debian/VERIFIED"))"

# --- unpack, build, install ---------------------------------------------------
work="$cache/work"
rm -rf "$work"
mkdir -p "$work" "$cache/logs"
if [[ -n "$tarball" ]]; then
  mkdir -p "$work/src"
  tar -xf "$tarball" -C "$work/src" 2>/dev/null || die "cannot unpack $tarball"
  src_dir=""
  for d in "$work/src" "$work/src"/*/; do
    d="${d%/}"
    if [[ -f "$d/src/sysc/kernel/sc_ver.h" && -f "$d/CMakeLists.txt" ]]; then src_dir="$d"; break; fi
  done
  [[ -n "$src_dir" ]] || die "$tarball holds no SystemC source tree (no src/sysc/kernel/sc_ver.h)"
fi
version="$(version_of_tree "$src_dir")" || die "cannot read the SystemC version from $src_dir/src/sysc/kernel/sc_ver.h"
if [[ -n "$tarball" ]]; then
  name_version="$(version_of_tarball_name "$tarball" || true)"
  if [[ -n "$name_version" && "$name_version" != "${version%-pre}" ]]; then
    info "warning: $(basename "$tarball") is named $name_version but sc_ver.h says $version; using $version"
  fi
fi

prefix="$cache/systemc-$version-cxx$CXX_STD$suffix"
log="$cache/logs/systemc-$version-cxx$CXX_STD$suffix.log"
info "building SystemC $version (C++$CXX_STD, Release, $LIBRARY_KIND, $PROCESSES) from $origin"
info "log: $log"
start=$SECONDS
rm -rf "$prefix"
{
  echo "== SystemC $version from $origin"
  echo "== compiler: $compiler_id"
  cmake -S "$src_dir" -B "$work/build" \
    -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_STANDARD="$CXX_STD" \
    -DCMAKE_CXX_STANDARD_REQUIRED=ON \
    -DBUILD_SHARED_LIBS=OFF \
    -DBUILD_SOURCE_DOCUMENTATION=OFF \
    -DENABLE_PTHREADS="$pthreads_flag" \
    -DCMAKE_INSTALL_PREFIX="$prefix" \
    -DCMAKE_INSTALL_LIBDIR=lib \
    -DCMAKE_INSTALL_MESSAGE=LAZY &&
  cmake --build "$work/build" -j "$(uwme_jobs)" &&
  cmake --install "$work/build"
} >"$log" 2>&1 || die "SystemC $version build failed; log: $log"

config="$prefix/lib/cmake/SystemCLanguage/SystemCLanguageConfig.cmake"
[[ -f "$config" ]] || die "SystemC $version installed no $config; log: $log"
{
  printf 'source=%s\n' "$identity"
  printf 'origin=%s\n' "$origin"
  printf 'version=%s\n' "$version"
  printf 'cxx_standard=%s\n' "$CXX_STD"
  printf 'compiler=%s\n' "$compiler_id"
  printf 'libraries=%s\n' "$LIBRARY_KIND"
  printf 'processes=%s\n' "$PROCESSES"
  printf 'built=%s\n' "$(date -u +%Y-%m-%dT%H:%M:%SZ)"
} >"$prefix/.uwme-stamp"
rm -rf "$work"
info "SystemC $version installed in $prefix ($((SECONDS - start)) s)"
printf '%s\n' "$prefix"
