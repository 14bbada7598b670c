#!/usr/bin/env bash
# No file of the repository cites a document a person who clones it does not have: the
# project's starting brief by its section numbers, the brief's list of example
# codebases, or the tracker's issue numbers. The design decisions live in
# docs/design.md and the output contract in docs/outputs.md; cite those (or the thesis)
# instead. Fails listing every hit as FILE:LINE: text.
#
# The files checked are those git knows in SOURCE_DIR (tracked, and untracked ones not
# ignored, so a new file is checked before it is committed); outside a git checkout,
# every file under SOURCE_DIR except .git/ and the top-level build*/ and out/. Binary
# files are skipped.
#
# Usage: no_outside_citations.sh SOURCE_DIR
set -euo pipefail

src="${1:?usage: no_outside_citations.sh SOURCE_DIR}"
cd "$src"

# The pattern is built from pieces so that this file does not match it itself.
brief='SP''EC'
examples='ANCH''ORS'
tracker='ssue'
pattern="${brief}( |§|\\.md)|${examples}|[Ii]${tracker} [0-9]+|i${tracker} #[0-9]"

list_files() {
  if git -C . rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    git ls-files -z --cached --others --exclude-standard
  else
    find . -type d \( -name .git -o -path './build*' -o -path ./out \) -prune -o -type f -print0
  fi
}

hits=$(list_files | while IFS= read -r -d '' f; do
  [[ -f "$f" ]] || continue  # listed by git but deleted in the work tree
  printf '%s\0' "$f"
done | xargs -0 -r grep -HnEI -- "$pattern" || true)

if [[ -n "$hits" ]]; then
  printf '%s\n' "$hits" >&2
  printf 'no_outside_citations: FAILED: %d line(s) cite a document outside the repository (point to docs/design.md, docs/outputs.md or the thesis instead)\n' \
    "$(printf '%s\n' "$hits" | wc -l)" >&2
  exit 1
fi
printf 'no_outside_citations: no file cites a document outside the repository\n'
