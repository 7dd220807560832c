#!/usr/bin/env bash
# The benchmark collision of issue 5: two tunable-PCA aggregates (D_f = 2.0, k_f = 1.6) of
# 1000 monomers each, head-on at 1 m/s, on 1 and 2 threads. Prints wall time, steps and
# monomer-steps per second (relaxation included in the wall time) and the outcome.
# The one-thread run is made once pinned to each core (taskset): on this project's virtual
# machines one core is often slower than the other by 10-40 %, so a single unpinned run times
# whichever core the scheduler chose. The speed-up printed is against the faster core.
# Usage: bench/collision.sh   (env: SAND=build/sand N=1000 ROUNDS=1)
set -euo pipefail
cd "$(dirname "$0")/.."
sand=${SAND:-build/sand}
source bench/native_note.sh && native_note "$sand"
n=${N:-1000}
rounds=${ROUNDS:-1}
cores=$(nproc 2>/dev/null || echo 1)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
run() {  # run THREADS OUT [CORE]
  local pin=()
  [[ -n "${3:-}" ]] && command -v taskset > /dev/null && pin=(taskset -c "$3")
  "${pin[@]}" "$sand" collide "tpca:n=$n,df=2.0,kf=1.6,seed=1" "tpca:n=$n,df=2.0,kf=1.6,seed=2" --v 1m/s --seed 1 \
    --threads "$1" --json > "$2"
}
for ((r = 1; r <= rounds; r++)); do
  for ((c = 0; c < cores && c < 2; c++)); do run 1 "$dir/one_${r}_core$c.json" "$c"; done
  run 2 "$dir/two_$r.json"
done
/usr/bin/python3 - "$dir" "$rounds" <<'PY'
import glob, json, statistics, sys
d, rounds = sys.argv[1], int(sys.argv[2])
def line(label, r):
    t = r["timing"]
    print(f"{label:<14} N={r['N1']}+{r['N2']} wall={t['wall_seconds']:.2f}s "
          f"steps={r['steps']} (+{t['relax_steps']} relax) dt={r['dt']:.3g}s "
          f"monomer_steps_per_s={t['monomer_steps_per_second']:.3g} "
          f"outcome={r['classification']} fragments={r['n_fragments']} largest={r['largest_fraction']:.3f} "
          f"E/(N E_br)={r['E_over_N_Ebr']:.3g} closure={r['energy']['closure']:.1e} settled={r['settled']}")
ups = []
for k in range(1, rounds + 1):
    ones = {}
    for path in sorted(glob.glob(f"{d}/one_{k}_core*.json")):
        r = json.load(open(path))
        core = path.rsplit("core", 1)[1].split(".")[0]
        ones[core] = r["timing"]["wall_seconds"]
        line(f"threads=1 core{core}", r)
    two = json.load(open(f"{d}/two_{k}.json"))
    line("threads=2", two)
    best = min(ones.values())
    ups.append(best / two["timing"]["wall_seconds"])
    print(f"round {k}: whole collision, 2 threads over the faster core: {ups[-1]:.2f}x "
          f"(over the slower: {max(ones.values()) / two['timing']['wall_seconds']:.2f}x)")
if rounds > 1:
    print(f"median speed-up over {rounds} rounds: {statistics.median(ups):.2f}x")
PY
