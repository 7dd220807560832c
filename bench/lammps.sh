#!/usr/bin/env bash
# sand against LAMMPS (Debian's `lammps`, pair_style granular) on the same deck, in one run:
# two 1000-monomer BPCA aggregates (sand's pca generator, seeds 1 and 2), head on at 1 m/s,
# quartz monomers (r0 = 0.6 um), dt = 1e-10 s, STEPS steps (default 20000), on 1 core and on 2
# (sand: 2 threads; LAMMPS: 2 MPI ranks). Prints monomer-steps per second for each and the ratio.
#   LAMMPS: jkr normal (E, nu, gamma as sand's quartz), mindlin tangential, sds rolling, marshall
#           twisting; its own loop time ("Loop time of ...").
#   sand:   `sand collide` with --max-time STEPS x dt, so every step of the run is the same work;
#           its record's monomer-steps per second (the run's steps) and the whole process's time
#           (set-up, relaxation and output included) are both printed.
# The two codes do not compute the same physics to the digit (LAMMPS has no pull-off
# hysteresis of sand's kind, no first-contact loss): this compares the cost of a step of a
# granular JKR code with friction on the same particles and contacts.
# Usage: bench/lammps.sh   (env: SAND=build/sand STEPS=20000 N=1000 CORES="1 2")
set -euo pipefail
cd "$(dirname "$0")/.."
sand=${SAND:-build/sand}
source bench/native_note.sh && native_note "$sand"
steps=${STEPS:-20000}
n=${N:-1000}
cores=${CORES:-1 2}
command -v lmp > /dev/null || { echo "bench/lammps.sh: error: lmp not found (scripts/install-deps --bench installs lammps)" >&2; exit 1; }
[[ -x "$sand" ]] || { echo "bench/lammps.sh: error: $sand not built" >&2; exit 1; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$sand" generate -m pca -n "$n" --seed 1 -o "$dir/a.xyz" > /dev/null
"$sand" generate -m pca -n "$n" --seed 2 -o "$dir/b.xyz" > /dev/null
# The LAMMPS data file: B shifted along +x until its nearest monomer is 1e-3 r0 from A's
# surface, the two moving towards each other at 0.5 m/s each.
/usr/bin/python3 - "$dir" <<'PY'
import sys, numpy as np
d = sys.argv[1]
def read(p):
    lines = open(p).read().splitlines()
    n = int(lines[0]); rows = [l.split() for l in lines[2:2 + n]]
    return np.array([[float(x) for x in r[1:4]] for r in rows])
a, b = read(f"{d}/a.xyz"), read(f"{d}/b.xyz")
r0 = 6e-5
a -= a.mean(0); b -= b.mean(0)
lo, hi = 0.0, float(np.ptp(a[:, 0]) + np.ptp(b[:, 0]) + 4 * r0)
def min_gap(s):
    bb = b + [s, 0, 0]
    dmin = np.inf
    for i in range(0, len(a), 256):
        dd = np.linalg.norm(a[i:i + 256, None, :] - bb[None, :, :], axis=2)
        dmin = min(dmin, dd.min())
    return dmin - 2 * r0
for _ in range(60):
    mid = 0.5 * (lo + hi)
    lo, hi = (mid, hi) if min_gap(mid) < 1e-3 * r0 else (lo, mid)
b += [hi, 0, 0]
x = np.vstack([a, b]); v = np.zeros_like(x); v[:len(a), 0] = 50.0; v[len(a):, 0] = -50.0
ext = np.abs(x).max() + 40 * r0
with open(f"{d}/pair.data", "w") as f:
    f.write(f"two aggregates\n\n{len(x)} atoms\n1 atom types\n\n")
    for k in "xyz":
        f.write(f"{-ext:.10e} {ext:.10e} {k}lo {k}hi\n")
    f.write("\nAtoms # sphere\n\n")
    for i, p in enumerate(x, 1):
        f.write(f"{i} 1 {2 * r0:.10e} 2.65 {p[0]:.15e} {p[1]:.15e} {p[2]:.15e}\n")
    f.write("\nVelocities\n\n")
    for i, u in enumerate(v, 1):
        f.write(f"{i} {u[0]:.6e} {u[1]:.6e} {u[2]:.6e} 0 0 0\n")
PY
cat > "$dir/in.pair" <<EOF2
units cgs
atom_style sphere
boundary f f f
newton off
comm_modify vel yes
read_data $dir/pair.data
pair_style granular
pair_coeff * * jkr 5.4e11 0.0 0.17 25.0 tangential mindlin NULL 1.0 0.5 rolling sds 942.48 0.0 0.1 twisting marshall damping velocity
neighbor 1.2e-5 bin
neigh_modify every 1 delay 0 check yes
fix 1 all nve/sphere
timestep 1e-10
thermo 5000
run $steps
EOF2
max_time=$(/usr/bin/python3 -c "print($steps * 1e-10)")
monomers=$((2 * n))
rates=()
printf "%-6s %-6s %-14s %-14s %-10s %s\n" code cores "monomer-steps/s" "wall [s]" steps note
for c in $cores; do
  if [[ $c -eq 1 ]]; then lcmd=(lmp -in "$dir/in.pair" -log none -screen "$dir/lmp.out"); else
    lcmd=(mpirun --allow-run-as-root --oversubscribe -np "$c" lmp -in "$dir/in.pair" -log none -screen "$dir/lmp.out"); fi
  "${lcmd[@]}" > /dev/null 2>&1 || { echo "bench/lammps.sh: error: LAMMPS failed:"; tail -5 "$dir/lmp.out"; exit 1; }
  loop=$(grep -m1 "^Loop time of" "$dir/lmp.out" | awk '{print $4}')
  lrate=$(/usr/bin/python3 -c "print(f'{$monomers * $steps / $loop:.3g}')")
  printf "%-6s %-6s %-14s %-14s %-10s %s\n" lammps "$c" "$lrate" "$loop" "$steps" "loop time"
  t0=$(date +%s.%N)
  "$sand" collide "$dir/a.xyz" "$dir/b.xyz" --v 1m/s --seed 1 --dt 1e-10s --max-time "${max_time}s" --threads "$c" \
    --json > "$dir/sand.json"
  t1=$(date +%s.%N)
  read -r srate ssteps swall sloop lrun < <(/usr/bin/python3 -c "
import json; r = json.load(open('$dir/sand.json')); t = r['timing']
print(f\"{t['monomer_steps_per_second']:.3g} {r['steps']} {t['wall_seconds']:.3f} {r['steps'] * $monomers / t['step_seconds']:.3g} {t['step_seconds']:.3f}\")")
  whole=$(/usr/bin/python3 -c "print(f'{$t1 - $t0:.2f}')")
  printf "%-6s %-6s %-14s %-14s %-10s %s\n" sand "$c" "$srate" "$swall" "$ssteps" "process ${whole} s (set-up, relaxation, output)"
  # The stepping loop alone, timed by the record (the figure that compares with LAMMPS's loop time).
  printf "%-6s %-6s %-14s %-14s %-10s %s\n" sand "$c" "$sloop" "$lrun" "$ssteps" "stepping only (record's step_seconds)"
  /usr/bin/python3 -c "print(f'ratio sand/lammps on $c core(s): {float(\"$srate\") / float(\"$lrate\"):.2f} (stepping only: {float(\"$sloop\") / float(\"$lrate\"):.2f})')"
  rates+=("$c $lrate $sloop")
done
if ((${#rates[@]} > 1)); then
  read -r c1 l1 s1 <<< "${rates[0]}"
  for entry in "${rates[@]:1}"; do
    read -r c l sl <<< "$entry"
    /usr/bin/python3 -c "print(f'gain of $c cores over $c1: lammps {$l / $l1:.2f}x, sand (stepping) {$sl / $s1:.2f}x')"
  done
fi
