#!/bin/bash
# scripts/reproduction_plots.py on a small analysis: the shipped N = 1000 results (the local study
# and whatever part of the global study exists; a fake sweep if none is shipped), compared with the
# seed's tables. Checks that the four figures are PNG files of non-trivial size, that the summary
# names each, and that a missing analysis.json or recipe directory fails with exit 1 and one line.
# Usage: reproduction_plots.sh SAND SOURCE_DIR
set -euo pipefail
SAND=$1
SRC=$2
PY=/usr/bin/python3
SCRIPT="$SRC/scripts/reproduction_plots.py"
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
cd "$DIR"
fail() { echo "FAIL: $*"; exit 1; }

results=()
for f in seed-global-n1000 seed-local-n1000; do
  [ -s "$SRC/data/studies/results/$f.jsonl" ] && results+=("$SRC/data/studies/results/$f.jsonl")
done
if [ ${#results[@]} -eq 0 ]; then
  "$SAND" sweep "$SRC/data/studies/fake.toml" -o f.jsonl --jobs 2 --fake 0 2> /dev/null
  results=(f.jsonl)
fi
"$SAND" analyse "${results[@]}" -o an --compare "$SRC/data/recipe" > /dev/null 2> analyse.err \
  || { cat analyse.err; fail "sand analyse"; }

rc=0
"$PY" "$SCRIPT" an "$SRC/data/recipe" out > summary.txt 2> plots.err || rc=$?
[ "$rc" -eq 0 ] || { cat plots.err; fail "reproduction_plots.py exit $rc"; }
for f in global-quantities local-quantities distro-baver remnant; do
  p="out/$f.png"
  [ -f "$p" ] || fail "$p not written"
  [ "$(head -c 8 "$p" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "$p is not a PNG"
  size=$(stat -c %s "$p")
  [ "$size" -gt 20000 ] || fail "$p is only $size bytes"
  grep -q "^out/$f.png: .*our .*seed" summary.txt || { cat summary.txt; fail "no summary line for $f.png"; }
done
# zscores.png (the fair comparison) is the fifth line: written, or said why not.
grep -q "^out/zscores.png: " summary.txt || { cat summary.txt; fail "no summary line for zscores.png"; }
[ "$(wc -l < summary.txt)" -eq 5 ] || { cat summary.txt; fail "summary is not 5 lines"; }

# bad input: exit 1, one line on stderr, nothing on stdout
check_error() {
  local rc=0
  "$PY" "$SCRIPT" "$@" > err.out 2> err.txt || rc=$?
  [ "$rc" -eq 1 ] || fail "exit $rc (not 1) for: $*"
  [ "$(wc -l < err.txt)" -eq 1 ] || { cat err.txt; fail "stderr is not one line for: $*"; }
  grep -q "^reproduction_plots.py: error: " err.txt || { cat err.txt; fail "no error prefix for: $*"; }
  [ ! -s err.out ] || fail "stdout not empty for: $*"
}
mkdir empty
check_error empty "$SRC/data/recipe" out2            # no analysis.json
check_error an "$DIR/no-such-recipe-dir" out2         # no recipe directory
[ ! -e out2 ] || fail "out2 created on bad input"
echo "PASS"
