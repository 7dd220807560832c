#!/usr/bin/env bash
# Engine throughput (monomer-steps per second) on a 1000-monomer cluster and a 2x1000-monomer
# collision, 1 and 2 threads. Runs bench_engine ROUNDS times (each round: every case once,
# 1 and 2 threads back to back, so that the pair sees the same machine) and prints each
# round, then the median and the best of the rates and of the 2-thread speed-up.
# Each round also runs two independent 1-thread cluster benchmarks at once: their summed
# rate over one alone is what the machine gives two jobs that share nothing ("machine"), the
# ceiling for the 2-thread speed-up at that moment (on a VM it depends on where the host
# puts the two vCPUs), and the time a cache line takes to go from one core to the other and
# back (BM_CoreToCore), which sets what the engine's two threads pay to exchange their
# boundary each step.
# Quoted in docs/performance-engine.md.
# Usage: bench/engine.sh [BUILD_DIR=build] [ROUNDS=5]
set -euo pipefail
build=${1:-build}
rounds=${2:-5}
cd "$(dirname "$0")/.."
if [[ ! -x "$build/bench_engine" ]]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DSAND_ENABLE_BENCHMARKS=ON -DSAND_NATIVE=ON >/dev/null
  cmake --build "$build" --target bench_engine -j2 >/dev/null
fi
echo "load: $(uptime)"
out=$(mktemp -d)
for ((r = 1; r <= rounds; r++)); do
  "$build/bench_engine" --benchmark_format=json --benchmark_min_time=0.5 >"$out/round$r.json" 2>/dev/null
  "$build/bench_engine" --benchmark_filter='Cluster/1' --benchmark_format=json --benchmark_min_time=1 >"$out/pairA$r.json" 2>/dev/null &
  "$build/bench_engine" --benchmark_filter='Cluster/1' --benchmark_format=json --benchmark_min_time=1 >"$out/pairB$r.json" 2>/dev/null
  wait
done
/usr/bin/python3 - "$out" "$rounds" <<'PY'
import json, statistics, sys, pathlib
out, rounds = pathlib.Path(sys.argv[1]), int(sys.argv[2])
rates = {}  # (case, threads) -> [rate per round]
dt = None
machine = []
trip = []  # cache-line round trip between the two cores [us], per round
for r in range(1, rounds + 1):
    pair = sum(json.load(open(out / f"{ab}{r}.json"))["benchmarks"][0]["monomer_steps_per_s"] for ab in ("pairA", "pairB"))
    alone = [b for b in json.load(open(out / f"round{r}.json"))["benchmarks"] if b["name"].startswith("BM_Cluster/1")][0]
    machine.append(pair / alone["monomer_steps_per_s"])
    for b in json.load(open(out / f"round{r}.json"))["benchmarks"]:
        if b["name"].startswith("BM_CoreToCore"):
            trip.append(b["round_trip_us"])
            continue
        case, threads = b["name"].split("/")[0:2]
        rates.setdefault((case, int(threads)), []).append(b["monomer_steps_per_s"])
        dt = b.get("dt_s", dt)
print(f"time step dt = {dt:.4g} s (0.1 t_c)")
for case in sorted({c for c, _ in rates}):
    one, two = rates[(case, 1)], rates[(case, 2)]
    speedup = [b / a for a, b in zip(one, two)]
    for r, (a, b) in enumerate(zip(one, two), 1):
        print(f"{case:13s} round {r}: 1 thread {a:.3g}  2 threads {b:.3g}  speed-up {b / a:.2f}x  "
              f"(machine: two 1-thread jobs {machine[r - 1]:.2f}x, core-to-core round trip {trip[r - 1]:.2f} us)")
    print(f"{case:13s} median:  1 thread {statistics.median(one):.3g}  2 threads {statistics.median(two):.3g}  "
          f"speed-up {statistics.median(speedup):.2f}x (best {max(speedup):.2f}x) monomer-steps/s")
PY
rm -rf "$out"
