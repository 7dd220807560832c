#!/usr/bin/env bash
# The engine's physics validations: `sand validate all --json`, the sticking threshold without
# first-contact dissipation, and its convergence with the time step. Prints the figures
# quoted in docs/engine.md; exits 1 if any validation fails.
# Usage: validate/engine.sh [BUILD_DIR=build]
set -euo pipefail
build=${1:-build}
cd "$(dirname "$0")/.."
sand="$build/sand"
if [[ ! -x "$sand" ]]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" --target sand -j2 >/dev/null
fi
status=0
out=$(mktemp)
"$sand" validate all --json >"$out" || status=1
/usr/bin/python3 - "$out" <<'PY'
import json, sys
items = json.load(open(sys.argv[1]))
for r in items:
    print(f"{r['name']:<40} {'PASS' if r['pass'] else 'FAIL'}  measured {r['measured']:.6g}  expected {r['expected']:.6g} {r['unit']}  (tol {r['tolerance']:.3g} {r['tolerance_kind']})")
    if r['name'].startswith('sticking'):
        for p in r['details']['restitution_curve']:
            print(f"    v = {p['v']/100:6.2f} m/s   e = {p['restitution']:.4f}")
PY
echo "--- sticking with the jkr model (no extra loss), dt = 0.1, 0.05, 0.02 t_c"
for f in 0.1 0.05 0.02; do
  "$sand" validate sticking --model jkr --dt-fraction "$f" || status=1
done
echo "--- every contact-model preset: sticking velocity and separation energy"
"$sand" validate models || status=1
echo "--- every check with every preset (the registry's, sand models --options: each point of a family too)"
presets=$("$sand" models --options) || { echo "sand models --options: FAIL"; exit 1; }
while read -r options; do
  # shellcheck disable=SC2086  # the options are words
  if "$sand" validate all $options > /dev/null; then echo "validate all $options: PASS"; else echo "validate all $options: FAIL"; status=1; fi
done <<< "$presets"
echo "--- ice (Wada et al. material)"
"$sand" validate jkr sticking rolling breaking --material ice || status=1
rm -f "$out"
exit $status
