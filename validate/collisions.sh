#!/usr/bin/env bash
# Collision checks at the seed's size (too long for the test suite): one line each, PASS or
# FAIL against its limit; exits 1 if any fails.
#  1. a monomer on a 1000-monomer target at 8 m/s ejects mass (seed Table "mass-different"):
#     at least one monomer ejected;
#  2. equal 1000-monomer tpca aggregates head-on at 14.6 N E_br (8 m/s) shatter: largest < 0.5;
#  3. the same at 0.05 m/s (E << N E_roll... 8.4e-4 N E_roll) stick into one fragment.
# Every run must settle and close its energy budget to |closure| < 2e-2 of the impact energy
# (at the default dt = 0.1 t_c, head on at 8 N E_br closes to ~1e-2: docs/engine.md).
# Usage: validate/collisions.sh   (env: SAND=build/sand THREADS=2 N=1000)
set -euo pipefail
cd "$(dirname "$0")/.."
sand=${SAND:-build/sand}
threads=${THREADS:-2}
n=${N:-1000}
[ -x "$sand" ] || { echo "validate/collisions.sh: $sand not found (build it or set SAND=...)" >&2; exit 1; }
failed=0
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/check.py" <<'PY'
import json, sys
name, limit = sys.argv[1], sys.argv[2]
r = json.load(sys.stdin)
ej = sum(f["n"] for f in r["fragments"][1:])
closure = r["energy"]["closure"]
ok = bool(eval(limit)) and r["settled"] and abs(closure) < 2e-2
print(f"{name}: outcome={r['classification']} fragments={r['n_fragments']} "
      f"largest={r['largest_fraction']:.3f} ejected_monomers={ej} E/(N E_br)={r['E_over_N_Ebr']:.3g} "
      f"E/(N_mu E_br)={r['E_over_Nmu_Ebr']:.3g} closure={closure:.1e} "
      f"settled={r['settled']} wall={r['timing']['wall_seconds']:.1f}s  "
      + ("PASS" if ok else f"FAIL (limit: {limit}, settled, |closure| < 2e-2)"))
sys.exit(0 if ok else 1)
PY
# run NAME LIMIT A B ARGS...: LIMIT is a Python expression of r (the record) and ej (monomers ejected).
run() {
  local name=$1 limit=$2
  shift 2
  "$sand" collide "$@" --seed 1 --threads "$threads" --json > "$dir/r.json"
  /usr/bin/python3 "$dir/check.py" "$name" "$limit" < "$dir/r.json" || failed=1
}
run "monomer on PCA-$n at 8 m/s" 'ej >= 1' "tpca:n=1,seed=1" "pca:n=$n,seed=5" --v 8m/s
run "tpca-$n pair head-on at 8 m/s" 'r["largest_fraction"] < 0.5' \
  "tpca:n=$n,df=2.0,kf=1.6,seed=1" "tpca:n=$n,df=2.0,kf=1.6,seed=2" --v 8m/s
run "tpca-$n pair head-on at 0.05 m/s" 'r["n_fragments"] == 1' \
  "tpca:n=$n,df=2.0,kf=1.6,seed=1" "tpca:n=$n,df=2.0,kf=1.6,seed=2" --v 0.05m/s
[ "$failed" -eq 0 ] || { echo "validate/collisions.sh: FAIL (a check above is outside its limit)" >&2; exit 1; }
echo "validate/collisions.sh: PASS"
