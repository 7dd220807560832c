#!/bin/bash
# docs/ice's figures and thresholds are what scripts/growth makes from the committed results
# they name (each docs/ice/<study>.json records its results file): the threshold table must come
# back line for line, and every curve's f_gro to 1e-12.
# Usage: growth_docs.sh SAND SOURCE_DIR
set -euo pipefail
SAND=$1
SRC=$2
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
cd "$SRC"
files=()
for j in docs/ice/*.json; do
  files+=($(/usr/bin/python3 -c 'import json,sys; print(" ".join(json.load(open(sys.argv[1]))["inputs"]["results"]))' "$j"))
done
[[ ${#files[@]} -gt 0 ]] || { echo "FAIL: no docs/ice/*.json"; exit 1; }
SAND="$SAND" BOOTSTRAP=1000 scripts/growth "$DIR/out" "${files[@]}" > /dev/null
diff -u docs/ice/thresholds.md "$DIR/out/thresholds.md" || { echo "FAIL: docs/ice/thresholds.md is not what scripts/growth makes"; exit 1; }
for j in docs/ice/*.json; do
  /usr/bin/python3 - "$j" "$DIR/out/$(basename "$j")" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert len(a["curves"]) == len(b["curves"]), sys.argv[1]
for ca, cb in zip(a["curves"], b["curves"]):
    assert ca["class"] == cb["class"] and ca["model"] == cb["model"]
    for pa, pb in zip(ca["points"], cb["points"]):
        assert abs(pa["f_gro"] - pb["f_gro"]) < 1e-12, (ca["class"], pa["velocity"], pa["f_gro"], pb["f_gro"])
    assert ca["threshold"] == cb["threshold"], (ca["class"], ca["threshold"], cb["threshold"])
PY
done
echo PASS
