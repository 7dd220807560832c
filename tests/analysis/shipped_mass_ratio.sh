#!/bin/bash
# The shipped tables over the mass ratio (data/recipe/mass-ratio, docs/mass-ratio.md) are what
# `scripts/ship_recipe --mass-ratio` makes of the committed quartz results, line by line but the
# analysing program's version line; the default recipe takes its mass-ratio branch from them; at
# a node it gives the table's value and between two ratio nodes the interpolation in log ratio
# (along constant E/N for the quantities on E/(N E_br), along the row for those on E/(N_mu E_br)).
# Usage: shipped_mass_ratio.sh SAND SOURCE_DIR
set -euo pipefail
SAND=$1
SRC=$2
SHIPPED="$SRC/data/recipe/mass-ratio"
RES="$SRC/data/studies/results"
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
[[ -d "$SHIPPED" ]] || { echo "FAIL: $SHIPPED missing"; exit 1; }
FILES=("$RES"/mass-ratio-quartz.share-*-of-4.jsonl)
[[ ${#FILES[@]} -eq 4 ]] || { echo "FAIL: ${#FILES[@]} shares of mass-ratio-quartz, 4 expected"; exit 1; }
# The committed study is whole: 2 classes x 7 ratios x 6 velocities, every b, no duplicates.
"$SAND" analyse "${FILES[@]}" --json > "$DIR/a.json"
/usr/bin/python3 - "$DIR/a.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))
assert a["collisions"] == 1512 and a["duplicates"] == 0, (a["collisions"], a["duplicates"])
assert len(a["points"]) == 2 * 7 * 6, len(a["points"])
assert all(len(p["b_values"]) == 6 for p in a["points"])
assert a["model"] == "first-contact-every", a["model"]
PY
SAND="$SAND" "$SRC/scripts/ship_recipe" --mass-ratio "$DIR/fresh" "${FILES[@]}" > /dev/null
n=$(/usr/bin/python3 "$SRC/tests/analysis/same_tables.py" --dirs "$SHIPPED" "$DIR/fresh" 15) || { echo "$n"; exit 1; }
n=${n%% *}
# The default recipe (data/recipe, with mass-ratio/ in it) at the nodes m_p/m_t = 1/4 and 1/2 and
# between them, on the fluffy class's phi column and the 2 m/s row.
/usr/bin/python3 - "$SAND" "$SHIPPED" <<'PY'
import json, math, subprocess, sys
sand, shipped = sys.argv[1], sys.argv[2]
m0 = 2.39766351321973e-12  # quartz monomer [g]
table = {}
phi = None
for line in open(f"{shipped}/M_G.csv"):
    if line.startswith("#"):
        continue
    cells = line.strip().split(",")
    if cells[0] == "mass_ratio":
        phi = float(cells[2])  # the first class's column
        continue
    table[(float(cells[0]), float(cells[1]))] = float(cells[2])
def recipe(ratio, extra=(), v=200.0):
    out = subprocess.run([sand, "recipe", "--m1", repr(ratio * 1000 * m0), "--m2", repr(1000 * m0), "--phi1", repr(phi),
                          "--phi2", repr(phi), "--v", repr(v), "--json", *extra], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)
lo, hi, mid = recipe(0.25), recipe(0.5), recipe(0.35)
for r in (lo, hi, mid):
    assert r["branch"] == "mass-ratio" and r["in_domain"], (r["branch"], r["in_domain"])
    assert r["inputs"]["mass_ratio_tables"]["dir"].endswith("mass-ratio"), r["inputs"]
row = min({e for (_, e) in table}, key=lambda e: abs(e - lo["E_over_Nmu_Ebr"]))
assert math.isclose(row, lo["E_over_Nmu_Ebr"], rel_tol=1e-6), (row, lo["E_over_Nmu_Ebr"])
assert math.isclose(lo["M_G"], table[(0.25, row)], rel_tol=1e-9), (lo["M_G"], table[(0.25, row)])
assert math.isclose(hi["M_G"], table[(0.5, row)], rel_tol=1e-9), (hi["M_G"], table[(0.5, row)])
w = math.log(0.35 / 0.25) / math.log(2.0)
# the quantities on E/(N_mu E_br) along the row: the node values at the same velocity
for k in ("largest_over_target", "transferred_mass", "p_fragmentation"):
    want = (1 - w) * lo["quantities"][k] + w * hi["quantities"][k]
    assert math.isclose(mid["quantities"][k], want, rel_tol=1e-9, abs_tol=1e-12), (k, mid["quantities"][k], want)
# M_G, M_r and q (E/(N E_br)) along constant E/N: the nodes at the velocities with the query's E/N
g = lambda q: q / (1 + q) ** 2
lo_n, hi_n = (recipe(q, v=200.0 * math.sqrt(g(0.35) / g(q))) for q in (0.25, 0.5))
assert math.isclose(lo_n["E_over_N_Ebr"], mid["E_over_N_Ebr"], rel_tol=1e-12)
for k in ("M_G", "M_r", "q"):
    want = (1 - w) * lo_n["quantities"][k] + w * hi_n["quantities"][k]
    assert math.isclose(mid["quantities"][k], want, rel_tol=1e-9, abs_tol=1e-12), (k, mid["quantities"][k], want)
assert lo["M_G"] != hi["M_G"], "the test needs two different node values"
seed = recipe(0.35, ("--branch", "seed"))
assert seed["branch"] in ("global", "local"), seed["branch"]
PY
echo "PASS: $n shipped mass-ratio tables equal analyse's output; the recipe reads them between the nodes"
