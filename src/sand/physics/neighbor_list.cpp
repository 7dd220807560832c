#include "sand/physics/neighbor_list.hpp"

#include "sand/core/small_sort.hpp"

#include <algorithm>
#include <cmath>

namespace sand::physics {

void NeighborList::bin(std::span<const Vec3> x, double cutoff) {
  cutoff_ = cutoff;
  dense_ = false;
  if (x.empty()) return;
  Vec3 lo = x[0], hi = x[0];
  for (const Vec3& p : x) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  // A cell a hair wider than the cutoff, so that rounding in a cell index can never put a
  // pair closer than the cutoff two cells apart.
  const double edge = cutoff * (1.0 + 1e-9);
  const double nx = std::floor((hi.x - lo.x) / edge) + 1.0, ny = std::floor((hi.y - lo.y) / edge) + 1.0;
  const double nz = std::floor((hi.z - lo.z) / edge) + 1.0;
  const double max_columns = std::max(1024.0, 64.0 * static_cast<double>(x.size()));
  if (!(nx * ny <= max_columns) || !(nz < 2e9)) {
    grid_.reset(cutoff);
    grid_.reserve(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) grid_.insert(static_cast<std::uint32_t>(i), x[i]);
    return;
  }
  dense_ = true;
  origin_ = lo;
  inv_cell_ = 1.0 / edge;
  n_[0] = static_cast<std::int64_t>(nx);
  n_[1] = static_cast<std::int64_t>(ny);
  const auto n_columns = static_cast<std::size_t>(n_[0] * n_[1]);
  start_.assign(n_columns + 1, 0);
  column_of_.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const std::int64_t c = cell(x[i].x, lo.x) * n_[1] + cell(x[i].y, lo.y);
    column_of_[i] = static_cast<std::uint32_t>(c);
    ++start_[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 0; c < n_columns; ++c) start_[c + 1] += start_[c];
  // Counting sort by column, then each column by its cells in z.
  entries_.resize(x.size());
  next_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < x.size(); ++i)
    entries_[next_[column_of_[i]]++] = Entry{static_cast<std::int32_t>(cell(x[i].z, lo.z)), static_cast<std::uint32_t>(i)};
  for (std::size_t c = 0; c < n_columns; ++c) {
    if (start_[c + 1] - start_[c] < 2) continue;
    std::sort(entries_.begin() + start_[c], entries_.begin() + start_[c + 1],
              [](const Entry& a, const Entry& b) { return a.zcell < b.zcell || (a.zcell == b.zcell && a.index < b.index); });
  }
}

void NeighborList::search(std::span<const Vec3> x, std::size_t begin, std::size_t end,
                          std::span<const std::pair<std::uint32_t, std::uint32_t>> keep, PairList& out_list,
                          std::vector<std::uint32_t>& scratch_out) const {
  // The lists work on this thread's stack: the caller's vector objects (their end pointers)
  // may share a cache line with another thread's, and every push would move that line.
  PairList out;
  out.swap(out_list);
  out.clear();
  std::vector<std::uint32_t> scratch;
  scratch.swap(scratch_out);
  const double c2 = cutoff_ * cutoff_;
  // The kept pairs of this range: keep is sorted by i.
  auto k = std::lower_bound(keep.begin(), keep.end(), begin, [](const auto& p, std::size_t i) { return p.first < i; });
  // Locals, so that what the loop writes (scratch) cannot make the compiler reload them.
  const std::uint32_t* st = start_.data();
  const Entry* ent = entries_.data();
  const std::int64_t n0 = n_[0], n1 = n_[1];
  const double inv = inv_cell_, ox = origin_.x, oy = origin_.y, oz = origin_.z;
  const bool dense = dense_;
  const Vec3* xs = x.data();
  // The candidates of one monomer go into `scratch` without a branch on the distance or the
  // index (both are unpredictable), then are ordered by an insertion sort (a handful each).
  std::size_t cap = std::max<std::size_t>(scratch.size(), 64);
  scratch.resize(cap);
  for (std::size_t i = begin; i < end; ++i) {
    const Vec3 xi = xs[i];
    const auto ii = static_cast<std::uint32_t>(i);
    std::size_t m = 0;
    auto room = [&](std::size_t more) {
      if (m + more > cap) {
        cap = 2 * (m + more);
        scratch.resize(cap);
      }
    };
    auto consider = [&](std::uint32_t j) {
      scratch[m] = j;
      m += (j > ii) & (norm2(xi - xs[j]) < c2) ? 1 : 0;
    };
    if (dense) {
      const auto cx = static_cast<std::int64_t>(std::floor((xi.x - ox) * inv));
      const auto cy = static_cast<std::int64_t>(std::floor((xi.y - oy) * inv));
      const auto cz = static_cast<std::int32_t>(std::floor((xi.z - oz) * inv));
      const std::int64_t x0 = std::max<std::int64_t>(cx - 1, 0), x1 = std::min<std::int64_t>(cx + 1, n0 - 1);
      const std::int64_t y0 = std::max<std::int64_t>(cy - 1, 0), y1 = std::min<std::int64_t>(cy + 1, n1 - 1);
      for (std::int64_t ax = x0; ax <= x1; ++ax)
        for (std::int64_t ay = y0; ay <= y1; ++ay) {
          const auto col = static_cast<std::size_t>(ax * n1 + ay);
          const Entry* e = ent + st[col];
          const Entry* e1 = ent + st[col + 1];
          // A column through an aggregate can hold dozens: a binary search to the cells in reach.
          if (e1 - e > 8)
            e = std::lower_bound(e, e1, cz - 1, [](const Entry& a, std::int32_t z) { return a.zcell < z; });
          else
            while (e < e1 && e->zcell < cz - 1) ++e;
          room(static_cast<std::size_t>(e1 - e));
          for (; e < e1 && e->zcell <= cz + 1; ++e) consider(e->index);
        }
    } else {
      grid_.for_each_near(xi, [&](std::uint32_t j) {
        room(1);
        consider(j);
      });
    }
    for (; k != keep.end() && k->first == i; ++k) {
      room(1);
      scratch[m++] = k->second;
    }
    std::uint32_t* c = scratch.data();
    small_sort(c, m, [](std::uint32_t a, std::uint32_t b) { return a < b; });
    for (std::size_t a = 0; a < m; ++a)
      if (a == 0 || c[a] != c[a - 1]) out.emplace_back(ii, c[a]);
  }
  out.swap(out_list);
  scratch.swap(scratch_out);
}

void NeighborList::build(std::span<const Vec3> x, double cutoff,
                         std::span<const std::pair<std::uint32_t, std::uint32_t>> keep, PairList& out) {
  out.clear();
  if (x.empty()) return;
  bin(x, cutoff);
  search(x, 0, x.size(), keep, out, scratch_);
}

}  // namespace sand::physics
