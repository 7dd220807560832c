#!/usr/bin/env bash
# Cost as N grows (issue 12, items 3-4): for N = 1e3, 1e4, 1e5 (env NS), one BPCA aggregate per N
#   - `sand measure` with the exact area (256 directions) and with the pixel method: seconds;
#   - a head-on collision of two such aggregates at 1 m/s run for STEPS steps of dt = 0.1 t_c
#     (set-up, relaxation and the run; 1 and 2 threads): seconds of set-up (whole process minus
#     the run), seconds per step, monomer-steps per second, and memory (peak RSS per monomer).
# Prints one table row per N and thread count and the exponent of time per step in N.
# Usage: bench/scaling.sh   (env: SAND=build/sand NS="1000 10000 100000" STEPS=2000 THREADS="1 2")
set -euo pipefail
cd "$(dirname "$0")/.."
sand=${SAND:-build/sand}
source bench/native_note.sh && native_note "$sand"
ns=${NS:-1000 10000 100000}
steps=${STEPS:-2000}
threads=${THREADS:-1 2}
[[ -x "$sand" ]] || { echo "bench/scaling.sh: error: $sand not built" >&2; exit 1; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
t_c=2.3243e-9   # quartz (sand material)
dt=$(/usr/bin/python3 -c "print(0.1 * $t_c)")
max_time=$(/usr/bin/python3 -c "print($steps * 0.1 * $t_c)")
printf "%-7s %-3s %-9s %-10s %-10s %-10s %-12s %-14s %-10s\n" N thr "gen [s]" "meas [s]" "pixel [s]" "setup [s]" "step [ms]" "mon-steps/s" "RSS B/mon"
rows=()
for n in $ns; do
  g0=$(date +%s.%N)
  "$sand" generate -m pca -n "$n" --seed 1 -o "$dir/a$n.xyz" > /dev/null 2>&1
  "$sand" generate -m pca -n "$n" --seed 2 -o "$dir/b$n.xyz" > /dev/null 2>&1
  g1=$(date +%s.%N)
  "$sand" measure "$dir/a$n.xyz" --json > /dev/null
  g2=$(date +%s.%N)
  "$sand" measure "$dir/a$n.xyz" --area pixel --json > /dev/null
  g3=$(date +%s.%N)
  for t in $threads; do
    /usr/bin/time -f "%M" -o "$dir/rss" "$sand" collide "$dir/a$n.xyz" "$dir/b$n.xyz" --v 1m/s --seed 1 \
      --max-time "${max_time}s" --threads "$t" --json > "$dir/c.json"
    c1=$(date +%s.%N)
    /usr/bin/python3 - "$dir/c.json" "$dir/rss" "$n" "$t" "$g0" "$g1" "$g2" "$g3" "$c1" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); rss_kb = float(open(sys.argv[2]).read().split()[-1])
n, t = int(sys.argv[3]), int(sys.argv[4]); g0, g1, g2, g3, c1 = map(float, sys.argv[5:10])
tim = r["timing"]; steps = r["steps"]; mon = r["N1"] + r["N2"]
run = steps * mon / tim["monomer_steps_per_second"]            # the stepping loop's own seconds
print(f"{n:<7} {t:<3} {g1 - g0:<9.2f} {g2 - g1:<10.2f} {g3 - g2:<10.2f} {tim['wall_seconds'] - run:<10.2f} "
      f"{1e3 * run / steps:<12.4g} {tim['monomer_steps_per_second']:<14.3g} {1024 * rss_kb / mon:<10.0f}")
open(sys.argv[1] + ".rows", "a").write(f"{t} {mon} {run / steps}\n")
PY
    cat "$dir/c.json.rows" >> "$dir/rows" && rm "$dir/c.json.rows"
  done
done
/usr/bin/python3 - "$dir/rows" <<'PY'
import sys, math
rows = [l.split() for l in open(sys.argv[1])]
for t in sorted({r[0] for r in rows}):
    pts = [(math.log(float(r[1])), math.log(float(r[2]))) for r in rows if r[0] == t]
    if len(pts) < 2:
        continue
    mx = sum(p[0] for p in pts) / len(pts); my = sum(p[1] for p in pts) / len(pts)
    k = sum((p[0] - mx) * (p[1] - my) for p in pts) / sum((p[0] - mx) ** 2 for p in pts)
    print(f"time per step ~ N^{k:.2f} on {t} thread(s) (least squares over {len(pts)} sizes)")
PY
