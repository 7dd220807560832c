#!/bin/bash
# Shipped tables (data/recipe/sand-NAME, default the N = 1000 ones) are the ones `sand analyse` makes from the
# committed results (scripts/ship_recipe), line by line except the analysing program's own
# version line; they load in `sand recipe`; the committed results parse with the expected counts.
# Usage: shipped_recipe.sh SAND SOURCE_DIR [NAME GLOBAL LOCAL MIN_GLOBAL_COLLISIONS]
#   (default: n1000 seed-global-n1000 seed-local-n1000 216): data/recipe/sand-NAME against
#   data/studies/results/GLOBAL.jsonl and LOCAL.jsonl; GLOBAL may be several stems joined by
#   commas (a study committed in shares, each file under the repository's size limit).
set -euo pipefail
SAND=$1
SRC=$2
NAME=${3:-n1000}
GLOBAL=${4:-seed-global-n1000}
LOCAL=${5:-seed-local-n1000}
MIN_GLOBAL=${6:-216}
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
RES="$SRC/data/studies/results"
IFS=, read -r -a GLOBAL_STEMS <<< "$GLOBAL"
GLOBAL_FILES=()
for g in "${GLOBAL_STEMS[@]}"; do GLOBAL_FILES+=("$RES/$g.jsonl"); done
SHIPPED="$SRC/data/recipe/sand-$NAME"
RES="$SRC/data/studies/results"
[[ -d "$SHIPPED" ]] || { echo "FAIL: $SHIPPED missing"; exit 1; }
# The committed results parse (sand analyse reads every line) and hold what the docs say.
"$SAND" analyse "${GLOBAL_FILES[@]}" --json > "$DIR/g.json"
"$SAND" analyse "$RES/$LOCAL.jsonl" --json > "$DIR/l.json"
/usr/bin/python3 - "$DIR/g.json" "$DIR/l.json" "$MIN_GLOBAL" <<'PY'
import json, sys
g, l = (json.load(open(p)) for p in sys.argv[1:3])
assert g["collisions"] >= int(sys.argv[3]) and g["duplicates"] == 0, (g["collisions"], g["duplicates"])
assert len(g["points"]) == 36, len(g["points"])          # 4 classes x 9 velocities: every cell
assert all(p["orientations_min"] >= 1 and len(p["b_values"]) == 6 for p in g["points"])
assert l["collisions"] == 144 and len(l["points"]) == 24, (l["collisions"], len(l["points"]))
assert all(p["orientations_min"] == 6 for p in l["points"])
assert g["model"] == l["model"] == "first-contact-every", (g["model"], l["model"])
PY
ANALYSE_OPTIONS=$(cat "$SHIPPED/analyse-options" 2>/dev/null || true) \
  SAND="$SAND" "$SRC/scripts/ship_recipe" "$DIR/fresh" "${GLOBAL_FILES[@]}" "$RES/$LOCAL.jsonl" > /dev/null
n=$(/usr/bin/python3 "$SRC/tests/analysis/same_tables.py" --dirs "$SHIPPED" "$DIR/fresh" 7) || { echo "$n"; exit 1; }
n=${n%% *}
# The shipped tables drive the recipe.
"$SAND" recipe --tables "$SHIPPED" --m1 2.4e-9 --m2 2.4e-9 --phi1 0.15 --phi2 0.15 --v 1m/s --json > "$DIR/r.json"
# ... and a recipe drawn from them is a distribution: finite parameters, positive masses.
/usr/bin/python3 - "$DIR/r.json" <<'PY'
import json, math, sys
r = json.load(open(sys.argv[1]))
d = r["distribution"]
assert r["branch"] in ("global", "local", "hit-and-stick"), r["branch"]
for k in ("M_G", "M_r", "E_over_N_Ebr"):
    assert isinstance(r[k], (int, float)) and math.isfinite(r[k]), (k, r[k])
parts = [d[c]["mass"] for c in ("gaussian", "power_law") if c in d]
assert parts and all(m >= 0 for m in parts) and sum(parts) > 0, d
PY
echo "PASS: $n shipped tables equal analyse's output"
