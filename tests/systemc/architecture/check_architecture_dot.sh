#!/usr/bin/env bash
# docs/architecture.dot against the model: the picture's blocks are one view's blocks.
# Elaborates that view of the board (BOARD_HIERARCHY VIEW: its modules, processes and
# TLM sockets, board_hierarchy.cpp) and reads the .dot's node attributes VIEW="name ..."
# and VIEW_in="module" (and those of its top-level clusters) with Graphviz's gvpr:
#   - missing: a module directly under the testbench (camera, board, host), a module,
#     process or socket directly under the board, or a module or process directly under
#     a module the picture opens (it names something inside it, or the module in
#     VIEW_in), that no node names (a name counts as drawn when something inside it is
#     named);
#   - stale: a name in the .dot that is no object of the model (or a VIEW_in that is no
#     module), a file named in a node's or cluster's label (an "RTL ..." line for rtl,
#     "TLM ..." for tlm, others for rtl) that does not exist, under SOURCE_DIR or
#     SOURCE_DIR/systemc_modules.
# One line per problem, then a count; exit 1 if any.
#
# Usage: check_architecture_dot.sh BOARD_HIERARCHY VIEW(rtl|tlm) SOURCE_DIR
set -euo pipefail

usage="usage: check_architecture_dot.sh BOARD_HIERARCHY rtl|tlm SOURCE_DIR"
prog="${1:?$usage}"
view="${2:?$usage}"
src="${3:?$usage}"
[[ "$view" == rtl || "$view" == tlm ]] || { echo "$usage" >&2; exit 2; }
name="check_architecture_dot ($view)"
dot_file="$src/docs/architecture.dot"
die() { printf '%s: FAILED: %s\n' "$name" "$*" >&2; exit 1; }
command -v gvpr >/dev/null || die "gvpr not found: install Graphviz (scripts/install_deps.sh installs the Debian package graphviz)"
[[ -f "$dot_file" ]] || die "$dot_file: no such file"

work="$(mktemp -d "${TMPDIR:-/tmp}/architecture_$view.XXXXXX")"
trap 'rm -rf "$work"' EXIT

SYSTEMC_DISABLE_COPYRIGHT_MESSAGE=DISABLE "$prog" "$view" >"$work/model" 2>"$work/model.err" \
  || { cat "$work/model.err" >&2; die "$prog $view failed (above)"; }
grep -q '^board ' "$work/model" || die "$prog $view printed no 'board <name>' line"

# One line per node and per cluster: KIND<TAB>ID<TAB>names<TAB>in-names<TAB>label. The
# attributes of top-level clusters only (nested subgraphs inherit them); the labels of all.
# shellcheck disable=SC2016  # a gvpr program: its $ are gvpr's
gvpr -a "$view" '
BEG_G {
  graph_t s, c, stack[int]; int n = 0, top[int];
  for (s = fstsubg($G); s; s = nxtsubg(s)) { top[n] = 1; stack[n++] = s; }
  while (n > 0) {
    s = stack[--n];
    if (top[n]) printf("cluster\t%s\t%s\t%s\t%s\n", s.name, aget(s, ARGV[0]), aget(s, ARGV[0] + "_in"), aget(s, "label"));
    else if (match(s.name, "cluster") == 0) printf("cluster\t%s\t\t\t%s\n", s.name, aget(s, "label"));
    for (c = fstsubg(s); c; c = nxtsubg(c)) { top[n] = 0; stack[n++] = c; }
  }
}
N { printf("node\t%s\t%s\t%s\t%s\n", $.name, aget($, ARGV[0]), aget($, ARGV[0] + "_in"), aget($, "label")); }
' "$dot_file" >"$work/dot" 2>"$work/dot.err" || { cat "$work/dot.err" >&2; die "gvpr could not read docs/architecture.dot (above)"; }

# Names: missing and stale ones.
awk -F '\t' -v view="$view" '
  function parent(n,   i) { i = match(n, /\.[^.]*$/); return i ? substr(n, 1, i - 1) : "" }
  FNR == NR {  # the model
    if ($0 ~ /^board /) { board = substr($0, 7); next }
    split($0, f, " "); kind[f[2]] = f[1]; order[++count] = f[2]; next
  }
  {  # the .dot: names and in-names of each node and cluster
    where = $1 " " $2
    n = split($3, a, /[ ,]+/)
    for (i = 1; i <= n; i++) if (a[i] != "") {
      refs[++nrefs] = where SUBSEP a[i] SUBSEP view; named[a[i]] = 1
      for (p = parent(a[i]); p != ""; p = parent(p)) { opened[p] = 1; if (!(p in opener)) opener[p] = where }
    }
    n = split($4, a, /[ ,]+/)
    for (i = 1; i <= n; i++) if (a[i] != "") {
      refs[++nrefs] = where SUBSEP a[i] SUBSEP view "_in"; opened[a[i]] = 1; named[a[i]] = 1
      if (!(a[i] in opener)) opener[a[i]] = where
    }
  }
  END {
    for (r = 1; r <= nrefs; r++) {  # one line per stale name, with the nodes that name it
      split(refs[r], x, SUBSEP)
      key = x[3] "=\"" x[2] "\""
      if (!(x[2] in kind)) why = "the " toupper(view) " model has no such module, process or socket"
      else if (x[3] ~ /_in$/ && kind[x[2]] != "sc_module") why = "a " kind[x[2]] ", not a module"
      else continue
      if (!(key in stale)) { stale_order[++nstale] = key; stale[key] = why; where_of[key] = x[1] }
      else where_of[key] = where_of[key] ", " x[1]
    }
    for (i = 1; i <= nstale; i++)
      printf("stale: %s (%s): %s\n", stale_order[i], where_of[stale_order[i]], stale[stale_order[i]])
    for (i = 1; i <= count; i++) {
      o = order[i]; p = parent(o); why = ""
      if (p == "" && kind[o] == "sc_module") why = "a module of the testbench"
      else if (p == board && p != "") why = "directly under the board " board
      else if ((p in opened) && kind[o] ~ /^sc_module$|process$/) why = "directly under " p ", which " opener[p] " opens"
      if (why != "" && !(o in named) && !(o in opened))
        printf("missing: %s %s %s (%s): no node or cluster names it in its %s attribute\n", toupper(view), kind[o], o, why, view)
    }
  }' "$work/model" "$work/dot" >"$work/problems"

# Files named in the labels: "RTL ..." lines for rtl, "TLM ..." lines for tlm, other lines for rtl.
while IFS=$'\037' read -r what id _ _ label; do  # (a tab would merge empty fields)
  printf '%s\n' "$label" | sed 's#<br/>#\n#g; s#<[^>]*>##g' | while IFS= read -r line; do
    case "$line" in
      "TLM "*) [[ "$view" == tlm ]] || continue ;;
      *) [[ "$view" == rtl ]] || continue ;;
    esac
    # paths of .h/.cpp files, and folders written as "name/" (followed by a space, a comma or the end)
    for f in $(printf '%s\n' "$line" | grep -oE '[A-Za-z0-9_.-]+(/[A-Za-z0-9_.-]+)*\.(h|cpp)|[A-Za-z0-9_-]+/([ ,;]|$)' | tr -d ' ,;' || true); do
      [[ -e "$src/$f" || -e "$src/systemc_modules/$f" ]] \
        || printf 'stale: %s %s: its label names %s, which is neither in the repository nor under systemc_modules/\n' "$what" "$id" "$f"
    done
  done
done < <(tr '\t' '\037' <"$work/dot") >>"$work/problems"

objects=$(grep -vc '^board ' "$work/model" || true)
if [[ -s "$work/problems" ]]; then
  sed 's/^/  /' "$work/problems" >&2
  die "$(wc -l <"$work/problems") problem(s) between docs/architecture.dot and the ${view^^} model (above; the attributes are explained at the top of the .dot): edit the .dot, then run scripts/render_architecture.sh and commit both"
fi
printf '%s: docs/architecture.dot draws every block of the %s model (%s modules, processes and sockets listed)\n' \
  "$name" "${view^^}" "$objects"
