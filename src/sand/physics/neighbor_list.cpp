#include "sand/physics/neighbor_list.hpp"

#include <algorithm>

namespace sand::physics {

void NeighborList::bin(std::span<const Vec3> x, double cutoff) {
  cutoff_ = cutoff;
  grid_.reset(cutoff);
  grid_.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) grid_.insert(static_cast<std::uint32_t>(i), x[i]);
}

void NeighborList::search(std::span<const Vec3> x, std::size_t begin, std::size_t end,
                          std::span<const std::pair<std::uint32_t, std::uint32_t>> keep, PairList& out,
                          std::vector<std::uint32_t>& scratch) const {
  out.clear();
  const double c2 = cutoff_ * cutoff_;
  // The kept pairs of this range: keep is sorted by i.
  auto k = std::lower_bound(keep.begin(), keep.end(), begin, [](const auto& p, std::size_t i) { return p.first < i; });
  for (std::size_t i = begin; i < end; ++i) {
    scratch.clear();
    const Vec3 xi = x[i];
    grid_.for_each_near(xi, [&](std::uint32_t j) {
      if (j > i && norm2(xi - x[j]) < c2) scratch.push_back(j);
    });
    for (; k != keep.end() && k->first == i; ++k) scratch.push_back(k->second);
    std::sort(scratch.begin(), scratch.end());
    scratch.erase(std::unique(scratch.begin(), scratch.end()), scratch.end());
    for (const std::uint32_t j : scratch) out.emplace_back(static_cast<std::uint32_t>(i), j);
  }
}

void NeighborList::build(std::span<const Vec3> x, double cutoff,
                         std::span<const std::pair<std::uint32_t, std::uint32_t>> keep, PairList& out) {
  out.clear();
  if (x.empty()) return;
  bin(x, cutoff);
  search(x, 0, x.size(), keep, out, scratch_);
}

}  // namespace sand::physics
