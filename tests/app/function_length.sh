#!/usr/bin/env bash
# No function in systemc_modules/ is longer than MAX_LINES lines (from the line that
# starts its definition to its closing brace): a long process is split into one helper
# per pipeline stage or phase of the hardware, which the reader can match to the
# thesis' block diagrams. Lengths come from universal-ctags (Debian's universal-ctags,
# scripts/install_deps.sh), whose "end:" field gives a definition's last line.
# Fails listing every function over the limit as LINES FILE:LINE NAME.
#
# Usage: function_length.sh SOURCE_DIR [MAX_LINES]   (exit 77, skipped: no universal-ctags)
set -euo pipefail

src="${1:?usage: function_length.sh SOURCE_DIR [MAX_LINES]}"
max="${2:-80}"
cd "$src"

# Files allowed over the limit (none: add one only with the reason beside it).
allowed=()

ctags_bin=""
for c in ctags-universal universal-ctags ctags; do
  if command -v "$c" >/dev/null && "$c" --version 2>/dev/null | grep -q 'Universal Ctags'; then
    ctags_bin="$c"
    break
  fi
done
if [[ -z "$ctags_bin" ]]; then
  echo "function_length: SKIPPED: universal-ctags not found (scripts/install_deps.sh installs it)" >&2
  exit 77
fi

# Function definitions (kind f) of C++ sources and headers, with their first and last lines.
long=$("$ctags_bin" -R -f - --languages=C++ --langmap=C++:+.h --kinds-C++=f --fields=+ne systemc_modules |
  awk -F'\t' -v max="$max" '{
    line = ""; end = ""
    for (i = 4; i <= NF; ++i) {
      if ($i ~ /^line:/) line = substr($i, 6)
      if ($i ~ /^end:/) end = substr($i, 5)
    }
    if (line != "" && end != "" && end - line + 1 > max) printf "%d %s:%s %s\n", end - line + 1, $2, line, $1
  }' | sort -rn)

over=""
while IFS= read -r row; do
  [[ -n "$row" ]] || continue
  file="${row#* }"
  file="${file%%:*}"
  skip=0
  for a in "${allowed[@]}"; do [[ "$file" == "$a" ]] && skip=1; done
  ((skip)) && continue
  over+="$row"$'\n'
done <<<"$long"

if [[ -n "$over" ]]; then
  printf '%s' "$over" >&2
  printf 'function_length: FAILED: %d function(s) in systemc_modules/ longer than %d lines (split them along the hardware: one helper per stage or phase)\n' \
    "$(printf '%s' "$over" | wc -l)" "$max" >&2
  exit 1
fi
printf 'function_length: every function in systemc_modules/ is at most %d lines (%d allowed file(s) not checked)\n' \
  "$max" "${#allowed[@]}"
