#pragma once
/// \file neighbor_list.hpp
/// O(N) candidate-pair search: a Verlet list built with the hashed cell grid
/// (core/cell_grid.hpp, the one the generators use too), cells of edge `cutoff`; every pair
/// closer than `cutoff` is found by scanning the 27 cells around each monomer. The grid is
/// hashed, so a sparse system (two aggregates far apart, a fragment flying away) costs no
/// memory for empty space. The result is sorted by (i, j), i < j, so it does not depend on
/// hashing or thread count. The search may be shared: bin() once, then search() for disjoint
/// ranges of i on several threads at once; their outputs, concatenated in range order, are the
/// one-thread list. Where the monomers' bounding box is at most 64 columns of cells per
/// monomer across (the common case: one or two aggregates, however fluffy), the bins are a
/// dense array of columns (x, y) whose monomers are sorted by their cell in z: the 27 cells
/// around a monomer are 9 direct lookups and a short scan each, no hashing. The hashed grid
/// takes sparse systems (fragments far apart). Both find the same pairs.
#include <cmath>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "sand/core/cell_grid.hpp"
#include "sand/core/vec3.hpp"

namespace sand::physics {

using PairList = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

class NeighborList {
 public:
  /// Bins the monomers x into cells of edge `cutoff` [cm].
  void bin(std::span<const Vec3> x, double cutoff);
  /// Candidate pairs (i, j), begin <= i < end, i < j, with |x_i - x_j| < cutoff, plus every
  /// pair of `keep` (sorted by (i, j), unique) whose i is in the range; sorted by (i, j).
  /// Reads the bins of the last bin(x, ...) only: several threads may search at once, each
  /// with its own `out` and `scratch`.
  void search(std::span<const Vec3> x, std::size_t begin, std::size_t end,
              std::span<const std::pair<std::uint32_t, std::uint32_t>> keep, PairList& out,
              std::vector<std::uint32_t>& scratch) const;
  /// bin() and search() over every monomer, on the calling thread.
  void build(std::span<const Vec3> x, double cutoff, std::span<const std::pair<std::uint32_t, std::uint32_t>> keep,
             PairList& out);

 private:
  CellGrid grid_;
  double cutoff_ = 0.0;
  // The column bins (dense_ = true): columns of edge cell from origin_, n_[0] x n_[1],
  // column (ix, iy) at ix n_1 + iy; its monomers entries_[start_[c] .. start_[c + 1]), sorted
  // by their cell in z (counted from origin_.z).
  struct Entry {
    std::int32_t zcell;
    std::uint32_t index;
  };
  bool dense_ = false;
  Vec3 origin_{};
  double inv_cell_ = 0.0;
  std::int64_t n_[2] = {0, 0};
  std::vector<std::uint32_t> start_, column_of_, next_;
  std::vector<Entry> entries_;
  std::vector<std::uint32_t> scratch_;
  [[nodiscard]] std::int64_t cell(double v, double o) const {
    return static_cast<std::int64_t>(std::floor((v - o) * inv_cell_));
  }
};

}  // namespace sand::physics
