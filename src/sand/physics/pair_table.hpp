#pragma once
/// \file pair_table.hpp
/// The candidate pairs' contact state, stored field by field (structure of arrays) so that
/// the batched kernel (pair_batch.hpp) loads a lane per pair with one vector load, and their
/// last forces, stored per pair. The scalar reference (contact_law.hpp) works on one pair at a time through
/// load() / store(), which copy between a row of the table and a PairState / PairForce.
#include <array>
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#include "sand/physics/contact_law.hpp"

namespace sand::physics {

/// Allocates on cache-line boundaries. The threads' shares of the table are whole chunks of
/// 32 pairs, so with every column starting on a line no line holds two threads' pairs: no
/// line moves between the cores at each step (false sharing at the boundary chunk).
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  static constexpr std::align_val_t kLine{64};
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kLine)); }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, kLine); }
  friend bool operator==(const CacheLineAllocator&, const CacheLineAllocator&) { return true; }
};
template <class T>
using LineVector = std::vector<T, CacheLineAllocator<T>>;

struct PairTable {
  LineVector<std::uint32_t> i, j;        // monomers, i < j
  LineVector<std::uint32_t> active;      // 1 = in contact
  LineVector<std::uint32_t> event;       // 0, kCreated or kBroken in the current step
  LineVector<double> s;                  // sqrt(a/a0) of the last step
  LineVector<double> phi;                // twist angle [rad]
  LineVector<double> delta_prev;         // overlap of the last step [cm]
  LineVector<double> event_energy;       // [erg], see contact_law.hpp
  LineVector<double> energy;             // elastic energy held at the last evaluation [erg]
  std::array<LineVector<double>, 3> b1, b2;  // contact pointers (lab frame), x y z
  // Last forces, one record per pair: the per-monomer sum reads a pair's force and one of its
  // torques from one place (PairForce: f on i, -f on j [dyn]; t1 on i, t2 on j [dyn cm]).
  LineVector<PairForce> force;

  [[nodiscard]] std::size_t size() const { return i.size(); }

  void resize(std::size_t n) {
    for (auto* u : {&i, &j, &active, &event}) u->resize(n);
    for (auto* d : {&s, &phi, &delta_prev, &event_energy, &energy}) d->resize(n);
    for (auto& d : b1) d.resize(n);
    for (auto& d : b2) d.resize(n);
    force.resize(n);
  }

  [[nodiscard]] PairState load(std::size_t k) const {
    return PairState{i[k], j[k], active[k], event[k], s[k], phi[k], delta_prev[k], event_energy[k], energy[k],
                     {b1[0][k], b1[1][k], b1[2][k]}, {b2[0][k], b2[1][k], b2[2][k]}};
  }
  void store(std::size_t k, const PairState& p) {
    i[k] = p.i, j[k] = p.j;
    store_state(k, p);
  }
  /// Everything but the pair's monomers, which the pair loop never changes: it writes this, so
  /// that another thread may read i and j (the slice bounds, find_remote) during the loop
  /// without a data race (scripts/sanitize --tsan found the write of the unchanged values).
  void store_state(std::size_t k, const PairState& p) {
    active[k] = p.active, event[k] = p.event;
    s[k] = p.s, phi[k] = p.phi, delta_prev[k] = p.delta_prev, event_energy[k] = p.event_energy, energy[k] = p.energy;
    b1[0][k] = p.b1.x, b1[1][k] = p.b1.y, b1[2][k] = p.b1.z;
    b2[0][k] = p.b2.x, b2[1][k] = p.b2.y, b2[2][k] = p.b2.z;
  }
  [[nodiscard]] PairForce load_force(std::size_t k) const { return force[k]; }
  void store_force(std::size_t k, const PairForce& p) { force[k] = p; }
};

}  // namespace sand::physics
