#!/usr/bin/env bash
# README.md's "A five-minute tour", run as printed. Takes every fenced ```sh block of
# that section (from its heading to the next `## ` heading), runs each block with
# `bash -e` (stopping at the first failing command, as a reader would) from the root of
# a scratch tree that looks like a fresh clone after scripts/demo.sh, and fails on any
# non-zero exit. So the test breaks when the README's
# tour stops running: a command that fails, a `cmp` of two pairs.csv that differ, an
# `ls DIR   # a b c` whose comment names a file the commands did not write.
#
# Usage: readme_tour.sh BUILD_DIR WORK_DIR SOURCE_DIR WITH_SYSTEMC(0|1)
#   BUILD_DIR     the build under test (holds uwme-sim); the tour's `build/` points at it
#   WORK_DIR      scratch folder, emptied first: WORK_DIR/tree is the tour's repository
#                 root, its outputs go to WORK_DIR/tree/out/, each block's log to WORK_DIR
#   SOURCE_DIR    the repository (README.md, scripts/demo.sh, stimuli/, ...)
#   WITH_SYSTEMC  0: skipped (exit 77), the tour runs the RTL and TLM views
#
# The scratch tree: a symbolic link to every top-level entry of SOURCE_DIR except
# build*/ and out/, `build` -> BUILD_DIR, and an empty out/. The tour only reads the
# repository's files, so the links stand for a clone; its outputs never land in the
# checkout's own out/ (nor clash with another test run), whatever BUILD_DIR is.
#
# `scripts/demo.sh` installs packages, builds into build/ and then runs uwme-sim. Here the
# build is the one under test, so the line `scripts/demo.sh` is replaced by the demo's
# own uwme-sim command, taken from scripts/demo.sh (its `"$sim" run ...` statement, with
# sim=build/uwme-sim and the script's input= and out=): if the demo's command changes,
# this runs the changed one.
set -euo pipefail

usage="usage: readme_tour.sh BUILD_DIR WORK_DIR SOURCE_DIR WITH_SYSTEMC"
build="${1:?$usage}"
work="${2:?$usage}"
src="${3:?$usage}"
with_systemc="${4:?$usage}"

say() { printf 'readme_tour: %s\n' "$*" >&2; }
fail() { say "FAILED: $*"; exit 1; }
skip() { say "SKIPPED: $*"; exit 77; }

((with_systemc)) || skip "the build has no SystemC views; the tour runs --model rtl and --model tlm"
[[ -x "$build/uwme-sim" ]] || fail "$build/uwme-sim: no such program"
build="$(cd "$build" && pwd)"
src="$(cd "$src" && pwd)"
readme="$src/README.md"
[[ -f "$readme" ]] || fail "$readme: no such file"

rm -rf "$work"
mkdir -p "$work"
work="$(cd "$work" && pwd)"
tree="$work/tree"
mkdir -p "$tree/out"
for entry in "$src"/*; do
  name="$(basename "$entry")"
  case "$name" in build | build[-_.]* | out) continue ;; esac
  ln -s "$entry" "$tree/$name"
done
ln -s "$build" "$tree/build"

# The blocks: block_1.sh, block_2.sh, ... in README order.
awk -v dir="$work" '
  /^## A five-minute tour/ { section = 1; next }
  section && /^## / { exit }
  section && !inblock && /^```sh[[:space:]]*$/ { inblock = 1; n++; file = sprintf("%s/block_%d.sh", dir, n); printf "" > file; next }
  section && inblock && /^```[[:space:]]*$/ { inblock = 0; close(file); next }
  section && inblock { print > file }
  END { if (inblock) exit 3 }
' "$readme" || fail "README.md: the tour has an unterminated \`\`\`sh block"
blocks=()
for ((i = 1; ; i++)); do
  [[ -f "$work/block_$i.sh" ]] || break
  blocks+=("$work/block_$i.sh")
done
((${#blocks[@]} > 0)) || fail "README.md: no section '## A five-minute tour' with \`\`\`sh blocks"

# The demo's run, from scripts/demo.sh (the $-expressions are the demo's, for the run).
demo="$work/demo_run.sh"
# shellcheck disable=SC2016
{
  printf 'sim=build/uwme-sim\n'
  grep -E '^(input|out)=' "$src/scripts/demo.sh"
  printf 'mkdir -p "$out"\nrc=0\n'
  awk '/^"\$sim" run / { on = 1 } on { print } on && /\|\| rc=\$\?[[:space:]]*$/ { exit }' "$src/scripts/demo.sh"
  printf 'exit "$rc"\n'
} >"$demo"
# shellcheck disable=SC2016
if ! grep -q '^"\$sim" run ' "$demo" || ! grep -q '|| rc=\$?' "$demo"; then
  fail "scripts/demo.sh: no '\"\$sim\" run ... || rc=\$?' statement to run in place of scripts/demo.sh"
fi

# A block as it is run: the README's text, the line `scripts/demo.sh` replaced.
prepare() {
  sed -E "s|^scripts/demo\\.sh([[:space:]]+#.*)?[[:space:]]*\$|bash $demo  # (scripts/demo.sh's run)|" "$1" >"$2"
}

# `ls DIR   # name name ...`: every name must be in DIR after the block ran.
check_ls_comments() {
  local block="$1" line dir names name
  while IFS= read -r line; do
    [[ "$line" =~ ^ls[[:space:]]+([^[:space:]#]+)[[:space:]]*#(.*)$ ]] || continue
    dir="${BASH_REMATCH[1]}"
    read -r -a names <<<"${BASH_REMATCH[2]}"
    for name in "${names[@]}"; do
      name="${name%/}"
      [[ "$name" =~ ^[A-Za-z0-9_.-]+$ ]] || continue
      [[ -e "$tree/$dir/$name" ]] || fail "${block##*/}: the README says $dir holds $name; it does not"
    done
  done <"$block"
}

total_start=$SECONDS
for block in "${blocks[@]}"; do
  name="$(basename "$block" .sh)"
  run="$work/$name.run.sh"
  prepare "$block" "$run"
  say "$name: $(grep -cvE '^[[:space:]]*(#|$)' "$run") lines, from $tree"
  start=$SECONDS
  rc=0
  (cd "$tree" && bash -e -o pipefail "$run") >"$work/$name.log" 2>&1 || rc=$?
  if ((rc != 0)); then
    tail -n 30 "$work/$name.log" >&2
    say "the block as run ($run):"
    cat "$run" >&2
    fail "$name exited with status $rc (log: $work/$name.log)"
  fi
  check_ls_comments "$block"
  say "$name: ok in $((SECONDS - start)) s"
done
say "the README's tour: ${#blocks[@]} blocks ran as printed in $((SECONDS - total_start)) s"
