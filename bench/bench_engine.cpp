// Engine throughput: monomer-steps per second of sand::physics::System.
//   Cluster/T:   a 1000-monomer random tree cluster vibrating (2 cm/s random velocities)
//   Collision/T: two 1000-monomer clusters colliding head on at 1 m/s (contacts forming,
//                breaking, slipping), measured over the first 2000 steps after contact
//   NeighborSearch/N: the candidate-pair search (bin + search) of two N-monomer random tree
//                clusters side by side, the list rebuild's main cost; reports cycles/monomer
//                as time per monomer (session 7: 1080 cycles with the hashed grid, 490 with
//                the column bins, docs/performance-engine.md)
// T = OpenMP threads. Run through bench/engine.sh (repetitions, medians).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

#include "sand/core/material.hpp"
#include "sand/core/rng.hpp"
#include "sand/physics/neighbor_list.hpp"
#include "sand/physics/system.hpp"
#include "sand/physics/validation.hpp"

namespace {

using namespace sand;

physics::System make_cluster(int threads, std::size_t n) {
  const Material m;
  const DerivedConstants d = derive(m);
  physics::EngineOptions eo;
  eo.threads = threads;
  physics::System s(m, eo);
  Rng rng(7);
  for (const Vec3& x : physics::random_tree_cluster(n, m.radius, d.delta_0, 42))
    s.add_particle(x, 2.0 * rng.unit_vector(), (2.0 / m.radius) * rng.unit_vector());
  s.bond_touching_pairs();
  return s;
}

physics::System make_collision(int threads, std::size_t n) {
  const Material m;
  const DerivedConstants d = derive(m);
  physics::EngineOptions eo;
  eo.threads = threads;
  physics::System s(m, eo);
  const auto a = physics::random_tree_cluster(n, m.radius, d.delta_0, 42);
  const auto b = physics::random_tree_cluster(n, m.radius, d.delta_0, 43);
  double amax = -1e300, bmin = 1e300;
  for (const Vec3& x : a) amax = std::max(amax, x.x);
  for (const Vec3& x : b) bmin = std::min(bmin, x.x);
  for (const Vec3& x : a) s.add_particle(x, {50.0, 0, 0});
  for (const Vec3& x : b) s.add_particle(x + Vec3{amax - bmin + 2.2 * m.radius, 0.5 * m.radius, 0}, {-50.0, 0, 0});
  s.bond_touching_pairs();
  // Run until the first contact between the two bodies forms.
  while (s.contacts_made() == 0) s.run(10);
  return s;
}

void BM_Cluster(benchmark::State& state) {
  physics::System s = make_cluster(static_cast<int>(state.range(0)), 1000);
  s.run(10);
  for (auto _ : state) s.run(1000);
  state.counters["monomer_steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 1000.0 * static_cast<double>(s.size()), benchmark::Counter::kIsRate);
  state.counters["dt_s"] = s.dt();
  state.counters["contacts"] = static_cast<double>(s.contact_count());
}
BENCHMARK(BM_Cluster)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Collision(benchmark::State& state) {
  const physics::System proto = make_collision(static_cast<int>(state.range(0)), 1000);
  std::uint64_t steps = 0;
  std::size_t n = 0;
  for (auto _ : state) {
    state.PauseTiming();
    physics::System s = make_collision(static_cast<int>(state.range(0)), 1000);
    state.ResumeTiming();
    s.run(2000);
    steps += 2000;
    n = s.size();
    benchmark::DoNotOptimize(s.positions().data());
  }
  state.counters["monomer_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps) * static_cast<double>(n), benchmark::Counter::kIsRate);
  state.counters["dt_s"] = proto.dt();
}
BENCHMARK(BM_Collision)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// What one cache line costs to move between two cores right now: two threads pass a counter
// back and forth. On a VM it depends on where the host puts the vCPUs, and the 2-thread
// speed-up of the cases above follows it (docs/performance-engine.md).
void BM_NeighborSearch(benchmark::State& state) {
  const Material m;
  const DerivedConstants d = derive(m);
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<Vec3> x = physics::random_tree_cluster(n, m.radius, d.delta_0, 42);
  const auto b = physics::random_tree_cluster(n, m.radius, d.delta_0, 43);
  double amax = -1e300, bmin = 1e300;
  for (const Vec3& p : x) amax = std::max(amax, p.x);
  for (const Vec3& p : b) bmin = std::min(bmin, p.x);
  for (const Vec3& p : b) x.push_back(p + Vec3{amax - bmin + 2.0 * m.radius, 0, 0});
  const double cutoff = 2.0 * m.radius + d.delta_c + 0.1 * m.radius;  // the engine's
  physics::NeighborList list;
  physics::PairList out;
  for (auto _ : state) {
    list.build(x, cutoff, {}, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["pairs"] = static_cast<double>(out.size());
  state.counters["ns_per_monomer"] = benchmark::Counter(static_cast<double>(x.size()),
                                                        benchmark::Counter::kIsIterationInvariantRate |
                                                            benchmark::Counter::kInvert);
}
BENCHMARK(BM_NeighborSearch)->Arg(1000)->Arg(50000)->Unit(benchmark::kMicrosecond);

void BM_CoreToCore(benchmark::State& state) {
  constexpr int kTrips = 20000;
  double seconds = 0.0;
  for (auto _ : state) {
    std::atomic<int> ball{0};
    const auto t0 = std::chrono::steady_clock::now();
    std::thread other([&] {
      for (int k = 0; k < kTrips; ++k) {
        while (ball.load(std::memory_order_acquire) != 2 * k + 1) {
        }
        ball.store(2 * k + 2, std::memory_order_release);
      }
    });
    for (int k = 0; k < kTrips; ++k) {
      ball.store(2 * k + 1, std::memory_order_release);
      while (ball.load(std::memory_order_acquire) != 2 * k + 2) {
      }
    }
    other.join();
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  state.counters["round_trip_us"] = 1e6 * seconds / (static_cast<double>(state.iterations()) * kTrips);
}
BENCHMARK(BM_CoreToCore)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
