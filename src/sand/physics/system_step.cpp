// The integrator of the engine (system_impl.hpp): the pair loop (batched kernel and scalar
// law), the per-monomer sums in CSR order fused with the kicks and the drift, the contact
// events in pair order, the relaxation damping, and the step loop of the shared mode.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>

#include "sand/core/error.hpp"
#include "sand/physics/contact_model.hpp"
#include "sand/physics/system_impl.hpp"

namespace sand::physics {

// Not inlined: the main table and the ghost copies must be evaluated by one compiled body (a
// second inlined copy could contract its multiply-adds differently and break the bitwise
// agreement of a ghost pair with its original).
[[gnu::noinline]] void System::Impl::evaluate_range(PairTable& tab, std::size_t begin, std::size_t end, bool twist, bool use_batch,
                                  const StateView& st, PairTally& tally) const {
  const ContactParams& p = cp;
  const Vec3* xs = st.x;
  const Vec3* ws = st.w;
  const Vec3* vs = st.v;
  const double m = mass, inert = inertia;
  auto scalar = [&](std::size_t k) {
    PairState ps = tab.load(k);
    PairForce out = tab.load_force(k);
    evaluate_pair(p, ps, xs[ps.i], xs[ps.j], vs[ps.i], vs[ps.j], ws[ps.i], ws[ps.j], m, inert, twist, out, tally);
    tab.store_state(k, ps);
    tab.store_force(k, out);
  };
  std::size_t k = begin;
  if (use_batch) {
    batch::RollSlips slips;
    for (; k + batch::kWidth <= end; k += batch::kWidth) {
      const unsigned rest = batch::evaluate(p, tab, k, xs, ws, slips);
      // The lanes handed back and the rolling slips booked, in pair order.
      for (unsigned todo = rest | slips.lanes; todo != 0; todo &= todo - 1) {
        const auto l = static_cast<unsigned>(std::countr_zero(todo));
        if ((rest >> l) & 1u)
          scalar(k + l);
        else
          tally.rolling += slips.energy[l];
      }
    }
  }
  for (; k < end; ++k) scalar(k);
}

int System::Impl::pair_loop(bool twist, Slice chunks, const StateView& st) {
  const std::size_t np = pairs.size();
  PairTally* tl = tallies.data();
  int events = 0;
  for (std::size_t c = chunks.begin; c < chunks.end; ++c) {
    PairTally tally;
    const std::size_t begin = c * kChunk, end = std::min(np, begin + kChunk);
    evaluate_range(pairs, begin, end, twist, batched(twist), st, tally);
    // Energies accumulate per chunk over steps (booked by book_tallies); event counts are
    // this step's.
    PairTally& acc = tl[c];
    acc.rolling += tally.rolling, acc.sliding += tally.sliding, acc.twisting += tally.twisting;
    acc.breaking += tally.breaking, acc.damping += tally.damping;
    acc.created = tally.created, acc.broken = tally.broken;
    events += static_cast<int>(tally.events());
  }
  return events;
}

namespace {

/// Whether any of a, b, c has a component that is not finite; branch-free (bitwise ORs of
/// compares, so that the monomer loops below vectorise).
inline int any_non_finite(const Vec3& a, const Vec3& b, const Vec3& c) {
  constexpr double kMax = std::numeric_limits<double>::max();
  return !(std::abs(a.x) <= kMax) | !(std::abs(a.y) <= kMax) | !(std::abs(a.z) <= kMax) | !(std::abs(b.x) <= kMax) |
         !(std::abs(b.y) <= kMax) | !(std::abs(b.z) <= kMax) | !(std::abs(c.x) <= kMax) | !(std::abs(c.y) <= kMax) |
         !(std::abs(c.z) <= kMax);
}

}  // namespace

SAND_NO_CONTRACT void System::Impl::reduce_and_kick(bool kick, bool drift_next, Slice mine, const StateView& st,
                                                    const Domain* dom, int& bad, int& rebuild) {
  // Per-monomer sum over its pairs in CSR order; with `kick` the second half kick and the
  // finiteness check; with `drift_next` also the next step's first half kick, drift and list
  // check (the same force kicks twice: v += dt F/m in one pass). Blocks of monomers: first
  // the sums (a gather), then the kicks as plain loops over the block that the compiler
  // vectorises, the block's forces still in L1. In the domain mode a monomer with a ghost
  // pair sums its domain's list of terms instead: the same pairs in the same order, the
  // ghost pairs' forces from the domain's private copies.
  constexpr std::size_t kBlock = 128;
  const std::uint32_t* as = adj_start.data();
  const std::uint32_t* a = adj.data();
  const std::uint32_t* ps = pair_start.data();
  const PairForce* pf = pairs.force.data();
  Vec3* xs = st.x;
  Vec3* fs = f.data();
  Vec3* ts = t.data();
  Vec3* vk = st.v;
  Vec3* wk = st.w;
  const Vec3* xb = x_built.data();
  const double hm = 0.5 * dt * inv_mass, hi = 0.5 * dt * inv_inertia;
  const KickDrift kick_drift{hm, hi, dt, 0.25 * skin * skin};
  int bad_here = 0, rebuild_here = 0;
  // The boundary monomers, ascending, and the cursor of the next one.
  const std::size_t n_special = dom ? dom->special.size() : 0;
  const std::uint32_t* special = dom ? dom->special.data() : nullptr;
  const std::uint32_t* sp_start = dom ? dom->special_start.data() : nullptr;
  const PairForce* const* sp_terms = dom ? dom->special_terms.data() : nullptr;
  std::size_t cursor = 0;
  while (cursor < n_special && special[cursor] < mine.begin) ++cursor;
  std::size_t next_special = cursor < n_special ? special[cursor] : std::numeric_limits<std::size_t>::max();
  for (std::size_t b0 = mine.begin; b0 < mine.end; b0 += kBlock) {
    const std::size_t b1 = std::min(mine.end, b0 + kBlock);
    for (std::size_t i = b0; i < b1; ++i) {
      // In pair order: the pairs where i is the second monomer (-f, t2), then those where it
      // is the first (+f, t1).
      Vec3 fi{}, ti{};
      if (i == next_special) {
        const std::uint32_t* range = sp_start + 2 * cursor;
        for (std::uint32_t e = range[0]; e < range[1]; ++e) {
          fi -= sp_terms[e]->f;
          ti += sp_terms[e]->t2;
        }
        for (std::uint32_t e = range[1]; e < range[2]; ++e) {
          fi += sp_terms[e]->f;
          ti += sp_terms[e]->t1;
        }
        ++cursor;
        next_special = cursor < n_special ? special[cursor] : std::numeric_limits<std::size_t>::max();
      } else {
        for (std::uint32_t e = as[i]; e < as[i + 1]; ++e) {
          const PairForce& pk = pf[a[e]];
          fi -= pk.f;
          ti += pk.t2;
        }
        for (std::uint32_t k = ps[i]; k < ps[i + 1]; ++k) {
          fi += pf[k].f;
          ti += pf[k].t1;
        }
      }
      fs[i] = fi;
      ts[i] = ti;
    }
    if (!kick) continue;
    for (std::size_t i = b0; i < b1; ++i) {
      vk[i] += hm * fs[i];
      wk[i] += hi * ts[i];
      bad_here |= any_non_finite(vk[i], wk[i], xs[i]);
    }
    if (!drift_next) continue;
    for (std::size_t i = b0; i < b1; ++i) kick_drift.move(xs[i], vk[i], wk[i], fs[i], ts[i]);
    for (std::size_t i = b0; i < b1; ++i) rebuild_here |= kick_drift.moved_far(xs[i], xb[i]);
  }
  bad = bad_here;
  if (drift_next) rebuild = rebuild_here;
}

SAND_NO_CONTRACT void System::Impl::drift(Slice mine, const StateView& st, int& rebuild) {
  const KickDrift kick_drift{0.5 * dt * inv_mass, 0.5 * dt * inv_inertia, dt, 0.25 * skin * skin};
  int rebuild_here = 0;
  for (std::size_t i = mine.begin; i < mine.end; ++i) kick_drift.move(st.x[i], st.v[i], st.w[i], f[i], t[i]);
  for (std::size_t i = mine.begin; i < mine.end; ++i) rebuild_here |= kick_drift.moved_far(st.x[i], x_built[i]);
  rebuild = rebuild_here;
}

void System::Impl::book_tallies() {
  for (PairTally& tally : tallies) {
    dissipated.dissipated_rolling += tally.rolling;
    dissipated.dissipated_sliding += tally.sliding;
    dissipated.dissipated_twisting += tally.twisting;
    dissipated.dissipated_breaking += tally.breaking;
    dissipated.dissipated_damping += tally.damping;
    tally.rolling = tally.sliding = tally.twisting = tally.breaking = tally.damping = 0.0;
  }
}

// Not inlined, for the same reason as evaluate_range: one body for both modes.
[[gnu::noinline]] void System::Impl::process_events(bool correct_events, int count) {
  // Monomer i's current position and velocity: the global arrays, or (count > 0, the domain
  // mode) its owner's arrays. One function for both, so that the two compile to the same
  // arithmetic.
  auto pos = [&](std::uint32_t i) -> const Vec3& { return count > 0 ? owner_state(i, count).x[i] : x[i]; };
  auto vel = [&](std::uint32_t i) -> Vec3& { return count > 0 ? owner_state(i, count).v[i] : v[i]; };
  for (std::size_t c = 0; c < tallies.size(); ++c) {
    if (tallies[c].events() == 0) continue;
    const std::size_t end = std::min(pairs.size(), (c + 1) * kChunk);
    for (std::size_t k = c * kChunk; k < end; ++k) {
      if (!pairs.event[k]) continue;
      const std::uint32_t ev = pairs.event[k];
      pairs.event[k] = 0;
      const std::uint32_t i = pairs.i[k], j = pairs.j[k];
      const Vec3 nc = normalized(pos(i) - pos(j));
      Vec3& vi = vel(i);
      Vec3& vj = vel(j);
      if (opt.event_energy_correction && correct_events) {
        // Energy made up at an event whose pair moves too slowly to give it back is carried
        // over and taken at the next events that can pay it (events are processed in pair
        // order by one thread, so this does not depend on the thread count).
        const double want = pairs.event_energy[k] + event_residual;
        const impulse::Impulse imp = impulse::remove_normal_energy(vi, vj, nc, mass, want);
        vi += imp.dv1;
        vj += imp.dv2;
        event_residual = want - imp.dissipated;
      }
      // The preset's event policy (contact_model.hpp): its velocity changes, booked in the
      // event's channel.
      if (ev != kCreated) {
        ++broken;
        const EventOutcome r = on_contact_broken(model, vi, vj, nc, mass);
        if (r.kind != EventOutcome::Kind::none) {
          vi += r.dv1;
          vj += r.dv2;
        }
        if (r.kind == EventOutcome::Kind::charged) dissipated.dissipated_breaking_extra += r.dissipated;
        if (r.kind == EventOutcome::Kind::refused) ++refused;
        continue;
      }
      ++made;
      const bool first = touched.insert(touch_key(i, j));
      const EventOutcome r = on_contact_formed(model, vi, vj, nc, mass, first);
      if (r.kind == EventOutcome::Kind::charged) {
        vi += r.dv1;
        vj += r.dv2;
        dissipated.dissipated_first_contact += r.dissipated;
      }
    }
  }
  for (PairTally& tally : tallies) tally.created = tally.broken = 0;
}

void System::Impl::relax() {
  if (relax_rate <= 0.0) return;
  const double fac = std::exp(-relax_rate * dt);
  double ke = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    ke += 0.5 * mass * norm2(v[i]) + 0.5 * inertia * norm2(w[i]);
    v[i] *= fac;
    w[i] *= fac;
  }
  dissipated.dissipated_relaxation += (1.0 - fac * fac) * ke;
}

void System::Impl::report_non_finite() const {
  for (std::size_t i = 0; i < x.size(); ++i) {
    const char* what = !is_finite(x[i]) ? "position" : !is_finite(v[i]) ? "velocity" : !is_finite(w[i]) ? "angular velocity" : nullptr;
    if (what)
      throw Error(fmt::format("engine: non-finite {} of particle {} at step {} (t = {:.6g} s)", what, order[i], steps, time));
  }
  throw Error(fmt::format("engine: non-finite state at step {} (t = {:.6g} s)", steps, time));
}

/// The loop of run() in the shared mode (one thread, or relaxation damping) as one thread of
/// the team sees it. Phases meet at `barrier`: twice per
/// step in the common case (after the pair loop; after the reduction fused with the next
/// drift), three more for a list rebuild (begin, shared search, finish), twice more when
/// contacts formed or broke (events are handled by thread 0, in pair order). Each crossing returns the OR of every thread's
/// flags, so all threads take the same branches.
std::uint64_t System::Impl::run_team(std::uint64_t n, int id, int count, SpinBarrier& barrier) {
  constexpr unsigned kRebuild = 1, kBad = 2, kEvents = 4;
  int rebuild_here = 0, bad_here = 0;
  drift(monomer_slice(id, count), global_state(), rebuild_here);
  unsigned flags = barrier.wait(rebuild_here ? kRebuild : 0);
  for (std::uint64_t m = 0; m < n; ++m) {
    if (flags & kRebuild) rebuild_as_team(id, count, barrier);
    const std::uint64_t t0 = ticks();
    const int events_here = pair_loop(true, chunk_slice(id, count), global_state());
    if (count == threads) loop_ticks[static_cast<std::size_t>(id)].ticks += ticks() - t0;
    const bool events = barrier.wait(events_here ? kEvents : 0) & kEvents;
    const bool last = m + 1 == n;
    const bool fuse = !last && relax_rate == 0.0 && !events;
    rebuild_here = 0;
    reduce_and_kick(true, fuse, monomer_slice(id, count), global_state(), nullptr, bad_here, rebuild_here);
    flags = barrier.wait((bad_here ? kBad : 0) | (rebuild_here ? kRebuild : 0));
    if (flags & kBad) {
      if (id == 0) non_finite = true;
      return m + 1;
    }
    if (!fuse) {
      if (id == 0) {
        process_events(true);
        relax();
      }
      barrier.wait();
      if (!last) {
        drift(monomer_slice(id, count), global_state(), rebuild_here);
        flags = barrier.wait(rebuild_here ? kRebuild : 0);
      }
    }
  }
  return n;
}

}  // namespace sand::physics
