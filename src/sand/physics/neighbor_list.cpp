#include "sand/physics/neighbor_list.hpp"

#include <algorithm>

namespace sand::physics {

void NeighborList::build(std::span<const Vec3> x, double cutoff,
                         std::span<const std::pair<std::uint32_t, std::uint32_t>> keep,
                         std::vector<std::pair<std::uint32_t, std::uint32_t>>& out) {
  out.clear();
  const std::size_t n = x.size();
  if (n == 0) return;
  grid_.reset(cutoff);
  grid_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) grid_.insert(static_cast<std::uint32_t>(i), x[i]);
  const double c2 = cutoff * cutoff;
  std::size_t k = 0;  // cursor in keep
  for (std::size_t i = 0; i < n; ++i) {
    scratch_.clear();
    const Vec3 xi = x[i];
    grid_.for_each_near(xi, [&](std::uint32_t j) {
      if (j > i && norm2(xi - x[j]) < c2) scratch_.push_back(j);
    });
    while (k < keep.size() && keep[k].first == i) scratch_.push_back(keep[k++].second);
    std::sort(scratch_.begin(), scratch_.end());
    scratch_.erase(std::unique(scratch_.begin(), scratch_.end()), scratch_.end());
    for (const std::uint32_t j : scratch_) out.emplace_back(static_cast<std::uint32_t>(i), j);
  }
}

}  // namespace sand::physics
