#!/usr/bin/env bash
# A large collision run to its settled end (issue 12, item 3): two BPCA ("pca") aggregates of
# N monomers each (default 5e4), head on at V (default 1 m/s), on THREADS threads (default 2).
# Prints where the wall time went -- generation, one exact `measure`, the collision's set-up,
# relaxation, steps, settling checks, final fragments, pictures and the record's writing -- with
# the steps, ms per step, monomer-steps per second and the peak memory per monomer.
# The record and pictures go to OUT (default: a temporary folder, removed afterwards).
# Usage: bench/large.sh   (env: SAND=build/sand N=50000 V=1m/s THREADS=2 SEED=1 OUT=dir MAX_WALL=0)
set -euo pipefail
cd "$(dirname "$0")/.."
sand=${SAND:-build/sand}
source bench/native_note.sh && native_note "$sand"
n=${N:-50000}
v=${V:-1m/s}
threads=${THREADS:-2}
seed=${SEED:-1}
max_wall=${MAX_WALL:-0}
[[ -x "$sand" ]] || { echo "bench/large.sh: error: $sand not built" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
out=${OUT:-$work/out}
mkdir -p "$out"
now() { date +%s.%N; }

t0=$(now)
"$sand" generate -m pca -n "$n" --seed 1 -o "$work/a.xyz" > /dev/null 2>&1
"$sand" generate -m pca -n "$n" --seed 2 -o "$work/b.xyz" > /dev/null 2>&1
t1=$(now)
OMP_NUM_THREADS="$threads" "$sand" measure "$work/a.xyz" --json > "$work/measure.json"
t2=$(now)
/usr/bin/time -f "%M" -o "$work/rss" "$sand" collide "$work/a.xyz" "$work/b.xyz" --v "$v" --seed "$seed" \
  --threads "$threads" --max-wall "$max_wall" -o "$out" --json > "$work/record.json"
t3=$(now)
/usr/bin/python3 - "$work/record.json" "$work/rss" "$work/measure.json" "$t0" "$t1" "$t2" "$t3" "$threads" "$out" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
rss_kb = float(open(sys.argv[2]).read().split()[-1])
m = json.load(open(sys.argv[3]))
t0, t1, t2, t3 = map(float, sys.argv[4:8])
threads, out = sys.argv[8], sys.argv[9]
t = r["timing"]
n = r["N1"] + r["N2"]
process = t3 - t2
split = [
    ("generate both aggregates", t1 - t0),
    (f"measure one (exact, {m['orientations']} directions)", t2 - t1),
    ("collision set-up (load, measures, placement)", t["set_up_seconds"]),
    (f"relaxation ({t['relax_steps']} steps)", t["relax_seconds"]),
    (f"steps ({r['steps']})", t["step_seconds"]),
    ("settling checks", t["settle_check_seconds"]),
    ("final fragments", t["final_fragments_seconds"]),
    ("pictures", t["pictures_seconds"]),
    ("record, start-up and exit", process - t["wall_seconds"]),
]
print(f"bench/large.sh: {r['N1']} + {r['N2']} monomers (pca), v = {r['inputs']['velocity'] / 100:g} m/s, "
      f"{threads} thread(s), dt = {r['dt']:.4g} s, sand {r['program'].get('git', '?')}")
for name, s in split:
    print(f"  {name:<46} {s:10.2f} s  {100 * s / process:5.1f} %")
print(f"  {'collide, whole process':<46} {process:10.2f} s")
steps = r["steps"]
print(f"  {1e3 * t['step_seconds'] / max(steps, 1):.3f} ms per step, "
      f"{n * steps / max(t['step_seconds'], 1e-9):.3g} monomer-steps/s in the steps, "
      f"set-up + relaxation = {100 * (t['set_up_seconds'] + t['relax_seconds']) / process:.1f} % of the run")
print(f"  peak memory {rss_kb / 1024:.0f} MiB = {1024 * rss_kb / n:.0f} B per monomer")
print(f"  outcome: {r['classification']}, {r['n_fragments']} fragments, largest {r['largest_fraction']:.4f}, "
      f"E/(N E_br) = {r['E_over_N_Ebr']:.3g}, {r['settle_reason']}")
print(f"  simulated {r['sim_time']:.4g} s (limit {r['settling']['max_sim_time']:.4g} s), energy closure "
      f"{r['energy']['closure']:.1e}, momentum drift {r['conservation']['momentum_drift']:.1e}")
print(f"  record: {out}/collision.json")
PY
