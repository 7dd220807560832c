#!/bin/bash
# sand analyse --plots on a fake sweep: the four figures are written and are PNG files.
# Usage: plots.sh SAND SOURCE_DIR
set -euo pipefail
SAND=$1
SRC=$2
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
cd "$DIR"
"$SAND" sweep "$SRC/data/studies/fake.toml" -o f.jsonl --jobs 2 --fake 0 2> /dev/null
"$SAND" analyse f.jsonl -o out > /dev/null
/usr/bin/python3 "$SRC/scripts/plot_study.py" out/analysis.json out/plots
for f in distro-baver remnant psig-baver slopes; do
  head -c 8 "out/plots/$f.png" | od -An -c | grep -q "P   N   G" || { echo "FAIL: $f.png is not a PNG"; exit 1; }
done
# --plots runs the script without a shell: a quote, a space and a $ in the folder name are fine.
ODD="out 'quoted' \$HOME"
"$SAND" analyse f.jsonl -o "$ODD" --plots > /dev/null
for f in distro-baver remnant psig-baver slopes; do
  head -c 8 "$ODD/plots/$f.png" | od -An -c | grep -q "P   N   G" || { echo "FAIL: --plots into '$ODD': $f.png"; exit 1; }
done
# Through a pipe, the summary is flushed before the script runs: it comes first and whole.
"$SAND" analyse f.jsonl -o piped > summary.txt 2> /dev/null
"$SAND" analyse f.jsonl -o piped --plots 2> /dev/null | cat > piped.txt
head -c "$(wc -c < summary.txt)" piped.txt | cmp -s - summary.txt ||
  { echo "FAIL: --plots into a pipe: the summary does not come first and whole"; diff summary.txt piped.txt | head; exit 1; }
grep -q "^wrote" piped.txt || { echo "FAIL: --plots printed no 'wrote' line"; exit 1; }
echo "PASS"
