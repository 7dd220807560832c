// The engine: particle state, velocity-Verlet integration of translation and rotation, the
// Verlet pair list and the parallel pair loop. The contact physics is in contact_law.hpp.
//
// One step (dt):
//   1. v += dt/2 F/m, omega += dt/2 M/I; x += dt v  (isotropic spheres: the lab-frame spin is
//      integrated directly; orientations enter only through the contact pointers, which the
//      pair loop turns by dt omega, contact_law.hpp);
//   2. if any monomer moved more than skin/2 since the list was built, rebuild it;
//   3. pair loop over fixed chunks of the pair table: the batched SIMD kernel for the common
//      case (pair_batch.hpp), the scalar reference for the rest; per-pair forces and torques;
//   4. per-monomer sum over its pairs in a fixed (CSR) order;
//   5. (fused with 4) v += dt/2 F/m, omega += dt/2 M/I; finiteness check; when no contact
//      formed or broke, also step 1 of the next step in the same pass;
//   6. event impulses (first contact, event-energy correction) in pair order, by one thread;
//   7. optional relaxation damping (exact velocity scaling, loss booked).
// Threads: OpenMP starts a team once per run(). Monomers are kept in a spatial order (slabs
// along the longest extent, a Morton curve inside each: spatial_order.hpp), so that a thread's
// contiguous share of the pair chunks and of the monomers is a slab. Two modes:
//   - the domain mode (threads > 1, no relaxation damping; run_domain, struct Domain): each
//     thread owns its monomers and chunks, evaluates private copies of the other chunks' pairs
//     that touch its monomers (ghost pairs: no force crosses between the cores), reads the
//     other threads' monomers from copies they send once per step, and meets the others at one
//     spinning barrier per step (team.hpp); a step with a contact event redoes its event
//     monomers from their saved state, as the shared mode moves them;
//   - the shared mode (one thread, or relaxation damping; run_team): one set of arrays, the
//     phases meeting at the barrier twice per step.
// Results are bitwise independent of the thread count and the mode: no floating-point sum
// depends on the partition of work among threads, and a ghost pair is the same arithmetic on
// the same inputs as its original.
#include "sand/physics/system.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_set>

#include <fmt/format.h>

#include "sand/core/error.hpp"
#include "sand/core/quaternion.hpp"
#include "sand/physics/contact_law.hpp"
#include "sand/physics/first_contact.hpp"
#include "sand/physics/neighbor_list.hpp"
#include "sand/physics/pair_batch.hpp"
#include "sand/physics/pair_table.hpp"
#include "sand/physics/spatial_order.hpp"
#include "sand/physics/team.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif
#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#endif

namespace sand::physics {
namespace {

// Pairs per accumulation chunk. The chunks fix the order of every floating-point sum (results
// do not depend on the thread count) and are the unit of work the threads share: small enough
// that two threads get equal shares of a 1000-pair list, a multiple of the SIMD width.
constexpr std::size_t kChunk = 32;
static_assert(kChunk % batch::kWidth == 0);

/// The monomer state one thread reads and writes: in the shared mode and on thread 0 the
/// global arrays; on the other threads of the domain mode their own copies.
struct StateView {
  Vec3* x;
  Vec3* v;
  Vec3* w;
};

/// A monomer's state as its owner sends it to a thread whose pairs read it.
struct GhostState {
  Vec3 x, v, w;
};

constexpr std::uint32_t kNoPair = std::numeric_limits<std::uint32_t>::max();

}  // namespace

/// One thread's domain in the domain mode (run_domain): the monomers it owns and moves, the
/// pair chunks it evaluates, and what it needs of the others. A pair of another thread's chunks
/// that touches an own monomer is a ghost pair: this thread evaluates a private copy of it
/// (same state, same inputs, same path, so the same bits) and sums its force itself, so no
/// force crosses between cores. Monomers of other threads that its pairs read are ghost
/// monomers: their owners send their x, v, w once per step into this domain's inbox (double
/// buffered by step parity, so one barrier per step suffices), and this thread copies them
/// into its own full-length arrays, which its pairs then read like any other monomer.
struct alignas(64) Domain {
  StateView state{};
  std::vector<Vec3> px, pv, pw;  // threads > 0: own copy of the state (own and ghost entries current)
  Slice monomers{0, 0}, chunks{0, 0};
  PairTable ghost;               // the ghost pairs: [0, ghost_batch) the batch path (padded), the rest scalar
  std::size_t ghost_batch = 0;
  std::vector<std::uint32_t> ghost_src;  // main-table index of each ghost pair (kNoPair: padding)
  // Own monomers with a ghost pair, ascending, and their sums' terms in pair order: for the
  // k-th, the forces of its pairs as the second monomer at special_start[2k] ..
  // special_start[2k + 1], then as the first up to special_start[2k + 2] (pointers into the
  // table or the ghost copies, valid until the domain is built again).
  std::vector<std::uint32_t> special, special_start;
  std::vector<const PairForce*> special_terms;
  std::vector<std::uint32_t> need;                // ghost monomers, ascending
  std::array<std::vector<GhostState>, 2> inbox;   // their states, by step parity; written by owners
  /// An own monomer in a contact event this step: its state before the speculative kicks.
  struct Saved {
    std::uint32_t i;
    Vec3 x, v, w, built;
  };
  std::vector<Saved> saved;
  std::vector<std::uint32_t> scratch;
};

struct System::Impl {
  Material material;
  DerivedConstants dc;
  EngineOptions opt;
  ModelEnergies model{};  // the contact model's extra losses, resolved for the material
  ContactParams cp{};
  double dt = 0, time = 0;
  std::uint64_t steps = 0;
  double mass = 0, inertia = 0, inv_mass = 0, inv_inertia = 0;
  double skin = 0, cutoff = 0;
  int threads = 1;

  std::vector<Vec3> x, v, w, f, t, x_built;

  PairTable pairs, old_pairs;
  // Per monomer m, its pairs in pair order: first those where it is j (the CSR adj: pair
  // indices, their i < m), then those where it is i (a contiguous run of the table, which is
  // sorted by i: pair_start[m] .. pair_start[m + 1]).
  std::vector<std::uint32_t> adj_start, adj, pair_start;
  std::vector<std::uint32_t> fill;
  std::vector<PairTally> tallies;
  PairList scratch_pairs, keep_pairs;
  // Per thread: its own bins of every monomer. Each thread bins for itself (reading x once,
  // in order) rather than searching bins another core wrote: in a 2-thread team, a search in
  // thread 0's bins took twice the time per monomer of one thread alone (cache lines from the
  // other core at every lookup).
  std::vector<NeighborList> grids;
  std::vector<PairList> found;                         // per thread: its range's candidate pairs
  std::vector<std::vector<std::uint32_t>> search_scratch;  // per thread
  std::unordered_set<std::uint64_t> touched;

  EnergyBudget dissipated;  // only the dissipated_* fields are used
  std::uint64_t made = 0, broken = 0, refused = 0;
  double event_residual = 0;  // event energy not yet removed (the pairs moved too slowly), carried to later events [erg]
  bool list_valid = false, forces_valid = false, non_finite = false;
  double relax_rate = 0;

  // Monomers are stored in a spatial order (spatial_order.hpp), so that a thread's slice of
  // monomers and of pairs is a slab and the threads rarely touch each other's data. The
  // public interface speaks of the order of add_particle: `order` maps internal -> external,
  // `slot` external -> internal; the external views of the state are refreshed on demand.
  std::vector<std::uint32_t> order, slot;
  bool order_identity = true, order_dirty = false;
  static constexpr unsigned kRebuildsPerSort = 8;
  unsigned rebuilds_since_sort = 0;
  mutable std::vector<Vec3> ext_x, ext_v, ext_w;
  mutable bool ext_valid = false;

  /// Key of a pair in the set of pairs that ever touched (external indices, any order).
  [[nodiscard]] std::uint64_t touch_key(std::uint32_t i, std::uint32_t j) const {
    std::uint32_t a = order[i], b = order[j];
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | b;
  }

  void sort_spatially();
  void refresh_external_views() const;

  void rebuild_list();
  // The rebuild in three parts, so that the team shares the search: begin (one thread: book,
  // sort, bin), search (every thread, its range of monomers), finish (one thread: the table).
  void rebuild_begin(int count);
  void rebuild_search(int id, int count);
  void rebuild_finish();
  void rebuild_as_team(int id, int count, SpinBarrier& barrier);
  // The step's parts; thread `id` of `count` takes its slice (team.hpp) of chunks or
  // monomers. The flags they return are this thread's: list rebuild needed, non-finite state.
  [[nodiscard]] bool batched(bool twist) const { return twist && cp.damp_coef == 0.0; }
  /// Evaluates pairs [begin, end) of `tab` (the batch in SIMD groups from `begin`, the rest
  /// and the lanes it hands back by the scalar law), reading monomers from `st`.
  void evaluate_range(PairTable& tab, std::size_t begin, std::size_t end, bool twist, bool use_batch,
                      const StateView& st, PairTally& tally) const;
  int pair_loop(bool twist, Slice chunks, const StateView& st);  // returns the chunks' event count
  [[nodiscard]] StateView global_state() { return {x.data(), v.data(), w.data()}; }
  [[nodiscard]] Slice monomer_slice(int id, int count) const;
  /// Thread `id`'s pair chunks: equal shares of the estimated work (pairs and the monomers
  /// their sums cover), set at each list rebuild for the configured thread count.
  [[nodiscard]] Slice chunk_slice(int id, int count) const;
  void balance_chunks();
  void update_shares();
  std::vector<std::size_t> chunk_bounds;  // threads + 1 entries
  // Measured balance: each thread's pair-loop time since the last rebuild (its own cache
  // line; read by thread 0 after a barrier) and each thread's share of the modelled work. The
  // cost model (pairs and monomers) misses what makes a pair dear -- the scalar path's slips
  // and events gather where the aggregates meet -- so the shares follow the clock. Only who
  // evaluates which chunk changes: every sum keeps its order, the results do not move.
  struct alignas(64) ThreadClock {
    std::uint64_t ticks = 0;
  };
  std::vector<ThreadClock> loop_ticks;
  std::vector<double> work_share;
  void reduce_and_kick(bool kick, bool drift_next, Slice mine, const StateView& st, const Domain* dom, int& bad,
                       int& rebuild);
  void drift(Slice mine, const StateView& st, int& rebuild);
  /// Runs n steps as thread `id` of `count`; returns the steps done (fewer only when the
  /// state stopped being finite, which sets `non_finite`).
  std::uint64_t run_team(std::uint64_t n, int id, int count, SpinBarrier& barrier);
  // The domain mode (threads > 1, no relaxation damping): see Domain and run_domain.
  std::vector<Domain> domains;
  std::uint64_t run_domain(std::uint64_t n, int id, int count, SpinBarrier& barrier);
  void build_domain(int id, int count);
  void sync_in(int id);   // own entries and ghosts from the global arrays (threads > 0)
  void sync_out(int id);  // own entries to the global arrays (threads > 0)
  void pack(int id, int count, unsigned parity);
  void unpack(int id, unsigned parity);
  void save_event_monomers(int id, bool events_here, bool ghost_events);
  void redo_kick(int count);
  void redo_drift(int count, int& rebuild);
  [[nodiscard]] StateView& owner_state(std::uint32_t i, int count);
  void book_tallies();
  /// The events of this step in pair order (count > 0: the domain mode's owners hold the state).
  void process_events(bool correct_events, int count = 0);
  void relax();
  [[noreturn]] void report_non_finite() const;
};

void System::Impl::sort_spatially() {
  order_dirty = false;
  rebuilds_since_sort = 0;
  const std::size_t n = x.size();
  // Slabs along the longest extent, a Morton curve inside each (spatial_order.hpp); cells of
  // the list's cutoff. Ties (monomers in one cell) go by the caller's numbering.
  const std::vector<std::uint64_t> keys = spatial_keys(x, cutoff);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> code(n);  // (key, external index)
  std::vector<std::uint32_t> internal_of(n);                     // external -> old internal
  for (std::size_t k = 0; k < n; ++k) {
    code[k] = {keys[k], order[k]};
    internal_of[order[k]] = static_cast<std::uint32_t>(k);
  }
  std::sort(code.begin(), code.end());
  std::vector<std::uint32_t> moved_to(n);  // old internal -> new internal
  for (std::size_t k = 0; k < n; ++k) moved_to[internal_of[code[k].second]] = static_cast<std::uint32_t>(k);
  for (auto* a : {&x, &v, &w, &f, &t}) {
    std::vector<Vec3> b(n);
    for (std::size_t k = 0; k < n; ++k) b[moved_to[k]] = (*a)[k];
    a->swap(b);
  }
  order_identity = true;
  for (std::size_t k = 0; k < n; ++k) {
    order[k] = code[k].second;
    slot[order[k]] = static_cast<std::uint32_t>(k);
    order_identity = order_identity && order[k] == k;
  }
  // Pairs: renumber, keep i < j (the sides swap: pointers, torques, the force's sign; the
  // twist angle and every energy are symmetric), and sort by (i, j) again.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> pair_key(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    PairState st = pairs.load(k);
    PairForce pf = pairs.load_force(k);
    st.i = moved_to[st.i];
    st.j = moved_to[st.j];
    if (st.i > st.j) {
      std::swap(st.i, st.j);
      std::swap(st.b1, st.b2);
      pf = PairForce{-pf.f, pf.t2, pf.t1};
    }
    pairs.store(k, st);
    pairs.store_force(k, pf);
    pair_key[k] = {(static_cast<std::uint64_t>(st.i) << 32) | st.j, static_cast<std::uint32_t>(k)};
  }
  std::sort(pair_key.begin(), pair_key.end());
  old_pairs.resize(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    old_pairs.store(k, pairs.load(pair_key[k].second));
    old_pairs.store_force(k, pairs.load_force(pair_key[k].second));
  }
  std::swap(old_pairs, pairs);
  ext_valid = false;
}

void System::Impl::refresh_external_views() const {
  if (ext_valid) return;
  const std::size_t n = x.size();
  ext_x.resize(n), ext_v.resize(n), ext_w.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    ext_x[order[k]] = x[k];
    ext_v[order[k]] = v[k];
    ext_w[order[k]] = w[k];
  }
  ext_valid = true;
}

void System::Impl::rebuild_list() {
  rebuild_begin(1);
  rebuild_search(0, 1);
  rebuild_finish();
}

void System::Impl::rebuild_begin(int count) {
  book_tallies();  // the chunks change
  // Re-sort every few rebuilds: fragments that fly apart mix monomers across the planes
  // between the threads' slabs. The schedule counts rebuilds only, so it is the same on any
  // thread count (and so are the results).
  if (order_dirty || ++rebuilds_since_sort >= kRebuildsPerSort) sort_spatially();
  // Keep every active contact in the list whatever its distance.
  keep_pairs.clear();
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (pairs.active[k]) keep_pairs.emplace_back(pairs.i[k], pairs.j[k]);
  found.resize(static_cast<std::size_t>(count));
  if (grids.size() < found.size()) grids.resize(found.size());
  if (search_scratch.size() < found.size()) search_scratch.resize(found.size());
}

void System::Impl::rebuild_search(int id, int count) {
  const Slice mine = slice(x.size(), id, count);
  NeighborList& grid = grids[static_cast<std::size_t>(id)];
  grid.bin(x, cutoff);
  grid.search(x, mine.begin, mine.end, keep_pairs, found[static_cast<std::size_t>(id)],
              search_scratch[static_cast<std::size_t>(id)]);
}

void System::Impl::rebuild_finish() {
  // The threads' lists, in range order, are the one-thread list.
  scratch_pairs.clear();
  for (const PairList& part : found) scratch_pairs.insert(scratch_pairs.end(), part.begin(), part.end());
  std::swap(old_pairs, pairs);
  pairs.resize(scratch_pairs.size());
  std::size_t o = 0;
  const std::size_t n_old = old_pairs.size();
  for (std::size_t k = 0; k < scratch_pairs.size(); ++k) {
    const auto [i, j] = scratch_pairs[k];
    while (o < n_old && (old_pairs.i[o] < i || (old_pairs.i[o] == i && old_pairs.j[o] < j))) ++o;
    if (o < n_old && old_pairs.i[o] == i && old_pairs.j[o] == j) {
      // A kept pair keeps its state and its last force (which a breaking contact's event
      // energy needs, contact_law.hpp).
      pairs.store(k, old_pairs.load(o));
      pairs.store_force(k, old_pairs.load_force(o));
    } else {
      pairs.store(k, PairState{i, j, 0, 0, cp.s_touch, 0.0, 0.0, 0.0, 0.0, {}, {}});
      pairs.store_force(k, PairForce{});
    }
  }
  tallies.assign((pairs.size() + kChunk - 1) / kChunk, PairTally{});
  // CSR adjacency in pair order: deterministic summation order per monomer.
  const std::size_t n = x.size();
  adj_start.assign(n + 1, 0);
  pair_start.assign(n + 1, 0);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    ++pair_start[pairs.i[k] + 1];
    ++adj_start[pairs.j[k] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) {
    adj_start[i + 1] += adj_start[i];
    pair_start[i + 1] += pair_start[i];
  }
  adj.resize(adj_start[n]);
  fill.assign(adj_start.begin(), adj_start.end() - 1);
  for (std::size_t k = 0; k < pairs.size(); ++k) adj[fill[pairs.j[k]]++] = static_cast<std::uint32_t>(k);
  balance_chunks();
  x_built = x;
  list_valid = true;
}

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

Slice System::Impl::chunk_slice(int id, int count) const {
  if (chunk_bounds.size() != static_cast<std::size_t>(count) + 1) return slice(tallies.size(), id, count);
  return {chunk_bounds[static_cast<std::size_t>(id)], chunk_bounds[static_cast<std::size_t>(id) + 1]};
}

void System::Impl::balance_chunks() {
  // Work of chunk c: its pairs plus the monomers whose sums start in it, a monomer's sum,
  // kick and drift costing about 0.6 of a pair evaluation (profile of the 1000-monomer
  // cluster). Cut the running total into equal shares.
  const std::size_t nchunks = tallies.size(), n = x.size();
  const auto team = static_cast<std::size_t>(threads);
  chunk_bounds.assign(team + 1, nchunks);
  chunk_bounds[0] = 0;
  if (team == 1 || nchunks == 0) return;
  auto first_monomer = [&](std::size_t c) { return c * kChunk < pairs.size() ? pairs.i[c * kChunk] : n; };
  std::vector<double> cumulative(nchunks + 1, 0.0);
  for (std::size_t c = 0; c < nchunks; ++c) {
    const std::size_t np = std::min(pairs.size(), (c + 1) * kChunk) - c * kChunk;
    const std::size_t nm = (c + 1 < nchunks ? first_monomer(c + 1) : n) - (c == 0 ? 0 : first_monomer(c));
    cumulative[c + 1] = cumulative[c] + static_cast<double>(np) + 0.6 * static_cast<double>(nm);
  }
  update_shares();
  std::size_t c = 0;
  double upto = 0.0;
  for (std::size_t k = 1; k < team; ++k) {
    upto += work_share[k - 1];
    const double share = cumulative[nchunks] * upto;
    while (c < nchunks && cumulative[c] < share) ++c;
    chunk_bounds[k] = std::max(c, chunk_bounds[k - 1]);
  }
}

void System::Impl::update_shares() {
  const std::size_t team = work_share.size();  // the configured thread count
  // Thread k took ticks_k for share_k: its cost per unit share is ticks_k / share_k. New shares
  // in inverse proportion to those costs equalise the times; half a step towards them, so that
  // one noisy interval does not swing the split, and none below a tenth of an equal share.
  auto speed = [&](std::size_t k) { return work_share[k] / static_cast<double>(loop_ticks[k].ticks); };
  double total = 0.0;
  for (std::size_t k = 0; k < team; ++k) {
    if (loop_ticks[k].ticks == 0) return;  // not measured (a rebuild outside the team)
    total += speed(k);
  }
  double sum = 0.0;
  for (std::size_t k = 0; k < team; ++k) {
    const double target = speed(k) / total;
    work_share[k] = std::max(0.1 / static_cast<double>(team), 0.5 * (work_share[k] + target));
    sum += work_share[k];
  }
  for (std::size_t k = 0; k < team; ++k) {
    work_share[k] /= sum;
    loop_ticks[k].ticks = 0;
  }
}

Slice System::Impl::monomer_slice(int id, int count) const {
  // Thread `id` takes the monomers from the first i of its first pair chunk on, so that the
  // forces it sums were mostly computed by itself (pairs are sorted by i).
  auto first = [&](int thread) -> std::size_t {
    if (thread == 0) return 0;
    if (thread == count) return x.size();
    const std::size_t k = chunk_slice(thread, count).begin * kChunk;
    return k < pairs.size() ? pairs.i[k] : x.size();
  };
  return {first(id), std::max(first(id), first(id + 1))};
}

// The kicks and drifts are compiled without fused multiply-adds: the fused pass and the
// separate drift then round alike, so run(n) and n calls of step() give the same trajectory
// (the compiler may otherwise contract one loop and not the other).
#define SAND_NO_CONTRACT __attribute__((optimize("fp-contract=off")))

/// The first half kick of a step, the drift and the list check of one monomer: written once
/// for the fused pass and the separate drift, so that the two are the same arithmetic.
struct KickDrift {
  double hm, hi, h, half_skin2;  // dt/(2 m), dt/(2 I), dt, (skin/2)^2
  // Inlined into the SAND_NO_CONTRACT callers, whose options it takes. Two functions, so that
  // the callers' loops over monomers are each simple enough to vectorise.
  /// The first half kick and the drift.
  void move(Vec3& x, Vec3& v, Vec3& w, const Vec3& f, const Vec3& t) const {
    v += hm * f;
    w += hi * t;
    x += h * v;
  }
  /// Whether the monomer moved more than half the skin since the list was built.
  [[nodiscard]] bool moved_far(const Vec3& x, const Vec3& built) const { return norm2(x - built) > half_skin2; }
};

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
        const first_contact::Impulse imp = first_contact::remove_normal_energy(vi, vj, nc, mass, want);
        vi += imp.dv1;
        vj += imp.dv2;
        event_residual = want - imp.dissipated;
      }
      if (ev != kCreated) {
        ++broken;
        if (model.break_extra > 0.0) {
          // The break costs model.break_extra on top of the JKR hysteresis. A pair whose
          // separating normal motion holds less cannot pay: its normal motion is reversed (no
          // energy change, an impulse along n_c), so it falls back into contact and loses the
          // JKR cycle again -- the contact has not broken (break-scaled, docs/contact-models.md).
          const double u = dot(vi - vj, nc);
          if (0.25 * mass * u * u >= model.break_extra && u > 0.0) {
            const first_contact::Impulse imp = first_contact::remove_normal_energy(vi, vj, nc, mass, model.break_extra);
            vi += imp.dv1;
            vj += imp.dv2;
            dissipated.dissipated_breaking_extra += imp.dissipated;
          } else {
            const Vec3 dv = (u > 0.0 ? -u : 0.0) * nc;  // reverse the separating motion
            vi += dv;
            vj -= dv;
            ++refused;
          }
        }
        continue;
      }
      ++made;
      const bool first = touched.insert(touch_key(i, j)).second;
      if (model.first_contact > 0.0 && (first || model.every_contact)) {
        const first_contact::Impulse imp = first_contact::apply(vi, vj, nc, mass, model.first_contact);
        vi += imp.dv1;
        vj += imp.dv2;
        dissipated.dissipated_first_contact += imp.dissipated;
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

// ---------------------------------------------------------------------------------------------

System::System(const Material& material, const EngineOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  material.validate();
  s.material = material;
  s.dc = derive(material);
  s.opt = options;
  if (options.model == ContactModel::break_cost) check_break_cost(options.break_cost, "engine");
  s.model = model_energies(options.model, s.dc, options.break_cost);
  if (options.threads < 1) throw Error(fmt::format("engine: threads must be >= 1, got {}", options.threads));
  if (!std::isfinite(options.dt) || options.dt < 0.0)
    throw Error(fmt::format("engine: dt must be >= 0 (0 = automatic), got {}", options.dt));
  if (!std::isfinite(options.dt_fraction) || options.dt_fraction <= 0.0)
    throw Error(fmt::format("engine: dt_fraction must be positive, got {}", options.dt_fraction));
  if (!std::isfinite(options.viscoelastic_tvis) || options.viscoelastic_tvis < 0.0)
    throw Error(fmt::format("engine: viscoelastic_tvis must be >= 0, got {}", options.viscoelastic_tvis));
  for (const auto& [name, value] : {std::pair{"rolling_modifier", options.rolling_modifier},
                                    std::pair{"sliding_modifier", options.sliding_modifier},
                                    std::pair{"twisting_modifier", options.twisting_modifier}})
    if (!std::isfinite(value) || value <= 0.0) throw Error(fmt::format("engine: {} must be positive, got {}", name, value));
  s.threads = options.threads;
  s.loop_ticks.assign(static_cast<std::size_t>(options.threads), Impl::ThreadClock{});
  s.work_share.assign(static_cast<std::size_t>(options.threads), 1.0 / options.threads);
  const DerivedConstants& d = s.dc;
  s.mass = d.mass;
  s.inertia = d.moment_of_inertia;
  s.inv_mass = 1.0 / d.mass;
  s.inv_inertia = 1.0 / d.moment_of_inertia;
  const double k_s = d.k_s * options.sliding_modifier;
  const double dt_max = 0.05 * 2.0 * std::numbers::pi * std::sqrt(d.mass / k_s);
  s.dt = options.dt > 0.0 ? options.dt : options.dt_fraction * d.t_c;
  if (s.dt > dt_max)
    throw Error(fmt::format("engine: time step {:.4g} s exceeds the stability limit {:.4g} s (0.05 * 2 pi sqrt(m0/k_s))",
                            s.dt, dt_max));
  s.cp = contact_params(material, d, d.k_r * options.rolling_modifier, k_s, d.k_t * options.twisting_modifier,
                        2.0 * d.e_star * options.viscoelastic_tvis, s.dt, options.inelastic, options.breaking);
  s.skin = 0.1 * material.radius;
  s.cutoff = 2.0 * material.radius + d.delta_c + s.skin;
}

System::~System() = default;
System::System(System&&) noexcept = default;
System& System::operator=(System&&) noexcept = default;

void System::reserve(std::size_t n) {
  Impl& s = *impl_;
  s.x.reserve(n), s.v.reserve(n), s.w.reserve(n), s.f.reserve(n), s.t.reserve(n);
}

std::size_t System::add_particle(const Vec3& x, const Vec3& v, const Vec3& omega) {
  Impl& s = *impl_;
  if (!is_finite(x) || !is_finite(v) || !is_finite(omega))
    throw Error(fmt::format("engine: add_particle: non-finite position, velocity or spin for particle {}", s.x.size()));
  if (s.x.size() >= std::numeric_limits<std::uint32_t>::max() / 2) throw Error("engine: too many particles");
  s.x.push_back(x);
  s.v.push_back(v);
  s.w.push_back(omega);
  s.f.push_back({});
  s.t.push_back({});
  const auto index = static_cast<std::uint32_t>(s.x.size() - 1);
  s.order.push_back(index);
  s.slot.push_back(index);
  s.order_dirty = true;
  s.ext_valid = false;
  s.list_valid = false;
  s.forces_valid = false;
  return index;
}

std::size_t System::size() const { return impl_->x.size(); }

std::size_t System::bond_touching_pairs(double relative_tolerance) {
  Impl& s = *impl_;
  if (!std::isfinite(relative_tolerance) || relative_tolerance < 0.0)
    throw Error(fmt::format("engine: bond_touching_pairs: relative_tolerance must be >= 0, got {}", relative_tolerance));
  const double reach = 2.0 * s.material.radius * (1.0 + relative_tolerance);
  const double saved = s.cutoff;
  s.cutoff = std::max(s.cutoff, reach * (1.0 + 1e-12));
  s.rebuild_list();
  s.cutoff = saved;
  std::size_t count = 0;
  PairTable& tab = s.pairs;
  for (std::size_t k = 0; k < tab.size(); ++k) {
    PairState p = tab.load(k);
    if (p.active) continue;
    const Vec3 dx = s.x[p.i] - s.x[p.j];
    const double d = norm(dx);
    if (d >= reach) continue;
    const Vec3 nc = dx / d;
    p.active = 1;
    p.event = 0;
    p.b1 = -nc;
    p.b2 = nc;
    p.phi = 0.0;
    p.delta_prev = 2.0 * s.material.radius - d;
    p.s = jkr::solve_s(p.delta_prev * s.cp.inv_delta_c, 1.0, s.cp.inv_cbrt6, s.cp.s_break);
    tab.store(k, p);
    s.touched.insert(s.touch_key(p.i, p.j));
    ++count;
  }
  s.forces_valid = false;
  return count;
}

void System::step() { run(1); }

void System::run(std::uint64_t n) {
  Impl& s = *impl_;
  if (s.x.empty()) {
    s.steps += n;
    s.time += static_cast<double>(n) * s.dt;
    return;
  }
  if (n == 0) return;
  if (!s.list_valid) s.rebuild_list();
  if (!s.forces_valid) {
    int ignored = 0;
    s.pair_loop(false, Slice{0, s.tallies.size()}, s.global_state());
    s.reduce_and_kick(false, false, Slice{0, s.x.size()}, s.global_state(), nullptr, ignored, ignored);
    s.process_events(false);
    s.forces_valid = true;
  }
  std::uint64_t done = 0;
  const std::uint64_t base = s.steps;
#ifdef _OPENMP
  if (s.threads > 1) {
    SpinBarrier barrier(1);
    s.domains.resize(static_cast<std::size_t>(s.threads));
#pragma omp parallel num_threads(s.threads)
    {
      // The team may be smaller than asked (nested parallelism, thread limits): the barrier
      // counts the threads there are.
#pragma omp single
      barrier = SpinBarrier(omp_get_num_threads());
      // The domain mode unless relaxation damping is on (its loss is one sum over all
      // monomers each step, which the shared mode keeps in the global arrays).
      const int id = omp_get_thread_num(), count = omp_get_num_threads();
      const std::uint64_t mine =
          count > 1 && s.relax_rate == 0.0 ? s.run_domain(n, id, count, barrier) : s.run_team(n, id, count, barrier);
      if (omp_get_thread_num() == 0) done = mine;
    }
  } else
#endif
  {
    SpinBarrier alone(1);
    done = s.run_team(n, 0, 1, alone);
  }
  s.book_tallies();
  s.ext_valid = false;
  s.steps = base + done;
  s.time = static_cast<double>(s.steps) * s.dt;
  if (s.non_finite) {
    s.non_finite = false;
    s.report_non_finite();
  }
}

namespace {
/// A cheap clock for the balance (cycles where the CPU has a time-stamp counter).
inline std::uint64_t ticks() {
#if defined(__x86_64__) || defined(__i386__)
  return __rdtsc();
#else
  return static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}
}  // namespace

/// The list rebuild as thread `id` of a team of `count`: thread 0 begins and finishes, every
/// thread searches its range; the state must be in the global arrays.
void System::Impl::rebuild_as_team(int id, int count, SpinBarrier& barrier) {
  if (id == 0) rebuild_begin(count);
  barrier.wait();
  rebuild_search(id, count);
  barrier.wait();
  if (id == 0) rebuild_finish();
  barrier.wait();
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

// --- the domain mode ---------------------------------------------------------------------

void System::Impl::build_domain(int id, int count) {
  Domain& d = domains[static_cast<std::size_t>(id)];
  d.monomers = monomer_slice(id, count);
  d.chunks = chunk_slice(id, count);
  const std::size_t np = pairs.size(), n = x.size();
  const std::size_t pb = std::min(np, d.chunks.begin * kChunk), pe = std::min(np, d.chunks.end * kChunk);
  auto own_pair = [&](std::size_t k) { return k >= pb && k < pe; };
  auto own_monomer = [&](std::size_t q) { return q >= d.monomers.begin && q < d.monomers.end; };
  // The ghost pairs: the other chunks' pairs that touch an own monomer, in pair order.
  std::vector<std::uint32_t>& gl = d.scratch;
  gl.clear();
  for (std::size_t q = d.monomers.begin; q < d.monomers.end; ++q) {
    for (std::uint32_t e = adj_start[q]; e < adj_start[q + 1]; ++e)
      if (!own_pair(adj[e])) gl.push_back(adj[e]);
    for (std::uint32_t k = pair_start[q]; k < pair_start[q + 1]; ++k)
      if (!own_pair(k)) gl.push_back(k);
  }
  std::sort(gl.begin(), gl.end());
  gl.erase(std::unique(gl.begin(), gl.end()), gl.end());
  // A ghost takes the path its original takes: the batch for pairs in whole SIMD groups (the
  // chunks are whole groups; only the table's last group can be short), the scalar law for
  // the rest. The batch part is padded to whole groups with copies of its last pair.
  constexpr std::size_t kW = batch::kWidth;
  const std::size_t batch_end = np / kW * kW;
  const auto n_batch = static_cast<std::size_t>(std::lower_bound(gl.begin(), gl.end(), batch_end) - gl.begin());
  const std::size_t padded = (n_batch + kW - 1) / kW * kW;
  auto slot_of = [&](std::size_t idx) { return idx < n_batch ? idx : idx + (padded - n_batch); };
  d.ghost_batch = padded;
  d.ghost.resize(padded + gl.size() - n_batch);
  d.ghost_src.assign(d.ghost.size(), kNoPair);
  for (std::size_t idx = 0; idx < gl.size(); ++idx) {
    const std::size_t g = slot_of(idx);
    d.ghost.store(g, pairs.load(gl[idx]));
    d.ghost.store_force(g, pairs.load_force(gl[idx]));
    d.ghost_src[g] = gl[idx];
  }
  for (std::size_t g = n_batch; g < padded; ++g) {
    d.ghost.store(g, pairs.load(gl[n_batch - 1]));
    d.ghost.store_force(g, pairs.load_force(gl[n_batch - 1]));
  }
  // The sums of the own monomers with a ghost pair: their pairs in the order of the CSR sum.
  auto term = [&](std::uint32_t k) -> const PairForce* {
    if (own_pair(k)) return &pairs.force[k];
    const auto idx = static_cast<std::size_t>(std::lower_bound(gl.begin(), gl.end(), k) - gl.begin());
    return &d.ghost.force[slot_of(idx)];
  };
  d.special.clear();
  d.special_terms.clear();
  d.special_start.assign(1, 0);
  for (std::size_t q = d.monomers.begin; q < d.monomers.end; ++q) {
    bool boundary = false;
    for (std::uint32_t e = adj_start[q]; e < adj_start[q + 1] && !boundary; ++e) boundary = !own_pair(adj[e]);
    for (std::uint32_t k = pair_start[q]; k < pair_start[q + 1] && !boundary; ++k) boundary = !own_pair(k);
    if (!boundary) continue;
    d.special.push_back(static_cast<std::uint32_t>(q));
    for (std::uint32_t e = adj_start[q]; e < adj_start[q + 1]; ++e) d.special_terms.push_back(term(adj[e]));
    d.special_start.push_back(static_cast<std::uint32_t>(d.special_terms.size()));
    for (std::uint32_t k = pair_start[q]; k < pair_start[q + 1]; ++k) d.special_terms.push_back(term(k));
    d.special_start.push_back(static_cast<std::uint32_t>(d.special_terms.size()));
  }
  // The ghost monomers: the other threads' monomers that this thread's pairs read.
  d.need.clear();
  auto read = [&](std::uint32_t q) {
    if (!own_monomer(q)) d.need.push_back(q);
  };
  for (std::size_t k = pb; k < pe; ++k) read(pairs.i[k]), read(pairs.j[k]);
  for (const std::uint32_t k : gl) read(pairs.i[k]), read(pairs.j[k]);
  std::sort(d.need.begin(), d.need.end());
  d.need.erase(std::unique(d.need.begin(), d.need.end()), d.need.end());
  for (auto& box : d.inbox) box.resize(d.need.size());
  if (id == 0) {
    d.state = global_state();
  } else {
    for (auto* a : {&d.px, &d.pv, &d.pw}) a->resize(n);
    d.state = {d.px.data(), d.pv.data(), d.pw.data()};
  }
}

void System::Impl::sync_in(int id) {
  if (id == 0) return;  // thread 0 works on the global arrays
  Domain& d = domains[static_cast<std::size_t>(id)];
  for (std::size_t i = d.monomers.begin; i < d.monomers.end; ++i)
    d.state.x[i] = x[i], d.state.v[i] = v[i], d.state.w[i] = w[i];
  for (const std::uint32_t q : d.need) d.state.x[q] = x[q], d.state.v[q] = v[q], d.state.w[q] = w[q];
}

void System::Impl::sync_out(int id) {
  if (id == 0) return;
  const Domain& d = domains[static_cast<std::size_t>(id)];
  for (std::size_t i = d.monomers.begin; i < d.monomers.end; ++i)
    x[i] = d.state.x[i], v[i] = d.state.v[i], w[i] = d.state.w[i];
}

void System::Impl::pack(int id, int count, unsigned parity) {
  const Domain& mine = domains[static_cast<std::size_t>(id)];
  for (int u = 0; u < count; ++u) {
    if (u == id) continue;
    Domain& r = domains[static_cast<std::size_t>(u)];
    // r.need is ascending and this thread's monomers are one range: its part is one run.
    const auto lo = std::lower_bound(r.need.begin(), r.need.end(), mine.monomers.begin) - r.need.begin();
    const auto hi = std::lower_bound(r.need.begin(), r.need.end(), mine.monomers.end) - r.need.begin();
    GhostState* box = r.inbox[parity].data();
    for (auto k = lo; k < hi; ++k) {
      const std::uint32_t q = r.need[static_cast<std::size_t>(k)];
      box[k] = GhostState{mine.state.x[q], mine.state.v[q], mine.state.w[q]};
    }
  }
}

void System::Impl::unpack(int id, unsigned parity) {
  Domain& d = domains[static_cast<std::size_t>(id)];
  const GhostState* box = d.inbox[parity].data();
  for (std::size_t k = 0; k < d.need.size(); ++k) {
    const std::uint32_t q = d.need[k];
    d.state.x[q] = box[k].x, d.state.v[q] = box[k].v, d.state.w[q] = box[k].w;
  }
}

StateView& System::Impl::owner_state(std::uint32_t i, int count) {
  for (int u = 0; u + 1 < count; ++u)
    if (i < domains[static_cast<std::size_t>(u)].monomers.end) return domains[static_cast<std::size_t>(u)].state;
  return domains[static_cast<std::size_t>(count - 1)].state;
}

void System::Impl::save_event_monomers(int id, bool events_here, bool ghost_events) {
  Domain& d = domains[static_cast<std::size_t>(id)];
  d.saved.clear();
  if (!events_here && !ghost_events) return;
  std::vector<std::uint32_t>& ev = d.scratch;
  ev.clear();
  auto add = [&](std::uint32_t q) {
    if (q >= d.monomers.begin && q < d.monomers.end) ev.push_back(q);
  };
  const std::size_t np = pairs.size();
  if (events_here) {
    for (std::size_t c = d.chunks.begin; c < d.chunks.end; ++c) {
      if (tallies[c].events() == 0) continue;
      for (std::size_t k = c * kChunk, end = std::min(np, (c + 1) * kChunk); k < end; ++k)
        if (pairs.event[k]) add(pairs.i[k]), add(pairs.j[k]);
    }
  }
  if (ghost_events) {
    for (std::size_t g = 0; g < d.ghost.size(); ++g) {
      if (!d.ghost.event[g]) continue;
      d.ghost.event[g] = 0;  // the original's flag is cleared by process_events
      if (d.ghost_src[g] != kNoPair) add(d.ghost.i[g]), add(d.ghost.j[g]);
    }
  }
  std::sort(ev.begin(), ev.end());
  ev.erase(std::unique(ev.begin(), ev.end()), ev.end());
  // Their list check is left to the redo (a not-a-number reference never counts as moved).
  for (const std::uint32_t q : ev) {
    d.saved.push_back(Domain::Saved{q, d.state.x[q], d.state.v[q], d.state.w[q], x_built[q]});
    x_built[q] = Vec3{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0};
  }
}

// The monomers of this step's contact events, on every thread, moved as the shared mode moves
// them: the second half kick alone from the saved state (redo_kick), the events in pair order
// (process_events), then the next step's first half kick and drift (redo_drift) -- the same
// arithmetic, so the same bits.
SAND_NO_CONTRACT void System::Impl::redo_kick(int count) {
  const double hm = 0.5 * dt * inv_mass, hi = 0.5 * dt * inv_inertia;
  for (int u = 0; u < count; ++u) {
    Domain& d = domains[static_cast<std::size_t>(u)];
    for (const Domain::Saved& sv : d.saved) {
      x_built[sv.i] = sv.built;
      d.state.x[sv.i] = sv.x;
      d.state.v[sv.i] = sv.v + hm * f[sv.i];
      d.state.w[sv.i] = sv.w + hi * t[sv.i];
    }
  }
}

SAND_NO_CONTRACT void System::Impl::redo_drift(int count, int& rebuild) {
  const KickDrift kick_drift{0.5 * dt * inv_mass, 0.5 * dt * inv_inertia, dt, 0.25 * skin * skin};
  int moved = 0;
  for (int u = 0; u < count; ++u) {
    Domain& d = domains[static_cast<std::size_t>(u)];
    for (const Domain::Saved& sv : d.saved) {
      kick_drift.move(d.state.x[sv.i], d.state.v[sv.i], d.state.w[sv.i], f[sv.i], t[sv.i]);
      moved |= kick_drift.moved_far(d.state.x[sv.i], x_built[sv.i]);
    }
    d.saved.clear();
  }
  rebuild = moved;
}

/// The loop of run() in the domain mode, as thread `id` of `count` sees it: one barrier per
/// step in the common case. Each thread evaluates its chunks and its ghost pairs from its own
/// arrays, sums and moves its own monomers (the kicks and drift fused, speculatively: no thread
/// knows before the barrier whether another found a contact event), and sends its boundary
/// monomers to the threads that read them. After the barrier it copies in its ghost monomers.
/// A step with an event anywhere takes one more crossing: thread 0 moves the event monomers
/// again from their saved state, events included, as the shared mode does (redo_event_monomers)
/// and re-sends. A list rebuild gathers the state in the global arrays, rebuilds as the shared
/// mode does, and builds the domains again. The last step of a run ends with the state gathered.
std::uint64_t System::Impl::run_domain(std::uint64_t n, int id, int count, SpinBarrier& barrier) {
  constexpr unsigned kRebuild = 1, kBad = 2, kEvents = 4;
  Domain& d = domains[static_cast<std::size_t>(id)];
  build_domain(id, count);
  sync_in(id);
  barrier.wait();
  unsigned parity = 0;
  int rebuild_here = 0, bad_here = 0;
  drift(d.monomers, d.state, rebuild_here);
  pack(id, count, parity);
  unsigned flags = barrier.wait(rebuild_here ? kRebuild : 0);
  if (!(flags & kRebuild)) unpack(id, parity);
  for (std::uint64_t m = 0; m < n; ++m) {
    if (flags & kRebuild) {
      sync_out(id);
      barrier.wait();
      rebuild_as_team(id, count, barrier);
      build_domain(id, count);
      sync_in(id);
      barrier.wait();
    }
    parity ^= 1u;
    const std::uint64_t t0 = ticks();
    const int events_here = pair_loop(true, d.chunks, d.state);
    PairTally ghost_tally;  // the originals' owners book the energies and events
    evaluate_range(d.ghost, 0, d.ghost_batch, true, batched(true), d.state, ghost_tally);
    evaluate_range(d.ghost, d.ghost_batch, d.ghost.size(), true, false, d.state, ghost_tally);
    const bool last = m + 1 == n;
    if (!last) save_event_monomers(id, events_here != 0, ghost_tally.events() != 0);
    rebuild_here = 0;
    reduce_and_kick(true, !last, d.monomers, d.state, &d, bad_here, rebuild_here);
    for (const Domain::Saved& sv : d.saved) x_built[sv.i] = sv.built;
    if (!last) pack(id, count, parity);
    // The balance follows each thread's whole work before the barrier (pairs, sums, kicks,
    // sending), not the pair loop alone: the sums of a slab with more monomers per pair
    // left the threads 0.9 us apart at 2 x 1000.
    if (count == threads) loop_ticks[static_cast<std::size_t>(id)].ticks += ticks() - t0;
    flags = barrier.wait((bad_here ? kBad : 0) | (rebuild_here ? kRebuild : 0) | (events_here ? kEvents : 0));
    if (last || (flags & kBad)) {
      d.saved.clear();
      sync_out(id);
      barrier.wait();
      if (id == 0) {
        if (flags & kBad)
          non_finite = true;
        else
          process_events(true);
      }
      return (flags & kBad) ? m + 1 : n;
    }
    if (flags & kEvents) {
      int moved = 0;
      if (id == 0) {
        redo_kick(count);
        process_events(true, count);
        redo_drift(count, moved);
        for (int u = 0; u < count; ++u) pack(u, count, parity);
      }
      flags |= barrier.wait(moved ? kRebuild : 0);
    }
    if (!(flags & kRebuild)) unpack(id, parity);
  }
  return n;
}

double System::time() const { return impl_->time; }
double System::dt() const { return impl_->dt; }
std::uint64_t System::step_count() const { return impl_->steps; }

std::span<const Vec3> System::positions() const {
  if (impl_->order_identity) return impl_->x;
  impl_->refresh_external_views();
  return impl_->ext_x;
}
std::span<const Vec3> System::velocities() const {
  if (impl_->order_identity) return impl_->v;
  impl_->refresh_external_views();
  return impl_->ext_v;
}
std::span<const Vec3> System::angular_velocities() const {
  if (impl_->order_identity) return impl_->w;
  impl_->refresh_external_views();
  return impl_->ext_w;
}

void System::set_velocity(std::size_t i, const Vec3& v) {
  if (i >= impl_->x.size()) throw Error(fmt::format("engine: set_velocity: no particle {}", i));
  if (!is_finite(v)) throw Error(fmt::format("engine: set_velocity: non-finite velocity for particle {}", i));
  impl_->v[impl_->slot[i]] = v;
  if (impl_->ext_valid) impl_->ext_v[i] = v;
}
void System::set_angular_velocity(std::size_t i, const Vec3& omega) {
  if (i >= impl_->x.size()) throw Error(fmt::format("engine: set_angular_velocity: no particle {}", i));
  if (!is_finite(omega)) throw Error(fmt::format("engine: set_angular_velocity: non-finite spin for particle {}", i));
  impl_->w[impl_->slot[i]] = omega;
  if (impl_->ext_valid) impl_->ext_w[i] = omega;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> System::contacts() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  const PairTable& tab = impl_->pairs;
  const std::vector<std::uint32_t>& order = impl_->order;
  for (std::size_t k = 0; k < tab.size(); ++k)
    if (tab.active[k]) out.emplace_back(std::minmax(order[tab.i[k]], order[tab.j[k]]));
  std::sort(out.begin(), out.end());
  return out;
}
std::size_t System::contact_count() const {
  std::size_t c = 0;
  for (const std::uint32_t a : impl_->pairs.active) c += a;
  return c;
}
std::uint64_t System::contacts_made() const { return impl_->made; }
std::uint64_t System::contacts_broken() const { return impl_->broken; }
std::uint64_t System::breaks_refused() const { return impl_->refused; }

EnergyBudget System::energy() const {
  const Impl& s = *impl_;
  EnergyBudget e = s.dissipated;
  e.event_energy_pending = s.event_residual;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    e.kinetic_translation += 0.5 * s.mass * norm2(s.v[i]);
    e.kinetic_rotation += 0.5 * s.inertia * norm2(s.w[i]);
  }
  if (s.forces_valid) {
    for (std::size_t k = 0; k < s.pairs.size(); ++k) {
      if (!s.pairs.active[k]) continue;
      const PairState p = s.pairs.load(k);
      const PairEnergy pe = pair_energy(s.cp, p, s.x[p.i], s.x[p.j]);
      e.elastic_normal += pe.normal;
      e.elastic_rolling += pe.rolling;
      e.elastic_sliding += pe.sliding;
      e.elastic_twisting += pe.twisting;
    }
  } else {
    // Before the first step the contact radii are not yet solved: solve them here.
    for (std::size_t k = 0; k < s.pairs.size(); ++k) {
      if (!s.pairs.active[k]) continue;
      const PairState p = s.pairs.load(k);
      PairState tmp = p;
      const double delta = 2.0 * s.material.radius - norm(s.x[p.i] - s.x[p.j]);
      tmp.s = jkr::solve_s(delta * s.cp.inv_delta_c, p.s, s.cp.inv_cbrt6, s.cp.s_break);
      const PairEnergy pe = pair_energy(s.cp, tmp, s.x[p.i], s.x[p.j]);
      e.elastic_normal += pe.normal;
      e.elastic_rolling += pe.rolling;
      e.elastic_sliding += pe.sliding;
      e.elastic_twisting += pe.twisting;
    }
  }
  return e;
}

Vec3 System::momentum() const {
  const Impl& s = *impl_;
  Vec3 p{};
  for (const Vec3& v : s.v) p += s.mass * v;
  return p;
}

Vec3 System::angular_momentum() const {
  const Impl& s = *impl_;
  Vec3 l{};
  for (std::size_t i = 0; i < s.x.size(); ++i) l += s.mass * cross(s.x[i], s.v[i]) + s.inertia * s.w[i];
  return l;
}

void System::set_relaxation_damping(double rate) {
  if (!std::isfinite(rate) || rate < 0.0) throw Error(fmt::format("engine: relaxation damping rate must be >= 0, got {}", rate));
  impl_->relax_rate = rate;
}

void System::reset_dissipation_counters() {
  EnergyBudget& d = impl_->dissipated;
  d.dissipated_rolling = d.dissipated_sliding = d.dissipated_twisting = 0;
  d.dissipated_breaking = d.dissipated_breaking_extra = d.dissipated_first_contact = 0;
  d.dissipated_damping = d.dissipated_relaxation = 0;
}

const Material& System::material() const { return impl_->material; }
const DerivedConstants& System::constants() const { return impl_->dc; }
const EngineOptions& System::options() const { return impl_->opt; }

}  // namespace sand::physics
