#pragma once
/// \file team.hpp
/// What the step's threads share: their number, each one's slice of a range, and a spinning
/// barrier. OpenMP only starts the threads (system.cpp); the step's phases meet here instead
/// of at libgomp's barriers, which end with a futex system call (about 1 us on this project's
/// virtual machines, a tenth of a 1000-monomer step on two threads).
#include <atomic>
#include <cstddef>
#include <thread>

namespace sand::physics {

/// Contiguous slice [begin, end) of [0, n) for thread `id` of `count`: equal shares, in order.
struct Slice {
  std::size_t begin, end;
};
[[nodiscard]] constexpr Slice slice(std::size_t n, int id, int count) {
  const auto c = static_cast<std::size_t>(count), i = static_cast<std::size_t>(id);
  return {n * i / c, n * (i + 1) / c};
}

/// Centralised barrier for a fixed team that also ORs the threads' flags: wait(f) returns the
/// OR of every thread's f for this crossing. The flags travel on the cache lines the barrier
/// moves anyway, so a thread learns what the others found (a list rebuild needed, an event,
/// a non-finite state) at no extra transfer. The last thread to arrive collects the flags,
/// resets the count and bumps the generation; the others spin on the generation (pausing,
/// and yielding after a while so an oversubscribed machine is not starved).
class SpinBarrier {
 public:
  explicit SpinBarrier(int count) : count_(static_cast<unsigned>(count)) {}
  /// Re-sizes an unused barrier (no thread waiting).
  SpinBarrier& operator=(const SpinBarrier& o) {
    count_ = o.count_;
    arrived_.store(0);
    pending_.store(0);
    generation_.store(0);
    result_.store(0);
    return *this;
  }

  unsigned wait(unsigned flags = 0) {
    if (count_ <= 1) return flags;
    const unsigned gen = generation_.load(std::memory_order_acquire);
    if (flags) pending_.fetch_or(flags, std::memory_order_relaxed);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == count_) {
      // Every other thread's fetch_or came before its fetch_add, which this one has seen.
      const unsigned all = pending_.exchange(0, std::memory_order_acquire);
      arrived_.store(0, std::memory_order_relaxed);
      result_.store(all, std::memory_order_relaxed);
      generation_.store(gen + 1, std::memory_order_release);
      return all;
    }
    for (unsigned spins = 0; generation_.load(std::memory_order_acquire) == gen; ++spins) {
      if (spins < kSpinsBeforeYield) {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
      } else {
        std::this_thread::yield();
      }
    }
    // result_ cannot change before this thread has arrived at the next crossing.
    return result_.load(std::memory_order_relaxed);
  }

 private:
  // A few microseconds of pausing, then a yield at every turn: on a quiet machine the partner
  // arrives within it, or the yield returns at once; on a loaded one (another job on the other
  // core) the partner may be waiting for the very CPU this thread holds. With 2^16 pauses
  // (about 2 ms) before the first yield, a 2-thread run beside another job ran at 0.03x of one
  // thread; with 2^7, at 0.75x (bench/threads.sh, docs/performance-engine.md).
  static constexpr unsigned kSpinsBeforeYield = 1u << 7;
  unsigned count_;
  alignas(64) std::atomic<unsigned> arrived_{0};
  std::atomic<unsigned> pending_{0};  // same line as arrived_: one transfer for both
  alignas(64) std::atomic<unsigned> generation_{0};
  std::atomic<unsigned> result_{0};   // same line as generation_
};

}  // namespace sand::physics
