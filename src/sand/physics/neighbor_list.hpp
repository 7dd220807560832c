#pragma once
/// \file neighbor_list.hpp
/// O(N) candidate-pair search: a Verlet list built with the hashed cell grid
/// (core/cell_grid.hpp, the one the generators use too), cells of edge `cutoff`; every pair
/// closer than `cutoff` is found by scanning the 27 cells around each monomer. The grid is
/// hashed, so a sparse system (two aggregates far apart, a fragment flying away) costs no
/// memory for empty space. The result is sorted by (i, j), i < j, so it does not depend on
/// hashing or thread count.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "sand/core/cell_grid.hpp"
#include "sand/core/vec3.hpp"

namespace sand::physics {

class NeighborList {
 public:
  /// Candidate pairs (i < j) with |x_i - x_j| < cutoff, plus every pair in `keep` (sorted,
  /// unique). The output is sorted by (i, j).
  void build(std::span<const Vec3> x, double cutoff, std::span<const std::pair<std::uint32_t, std::uint32_t>> keep,
             std::vector<std::pair<std::uint32_t, std::uint32_t>>& out);

 private:
  CellGrid grid_;
  std::vector<std::uint32_t> scratch_;
};

}  // namespace sand::physics
