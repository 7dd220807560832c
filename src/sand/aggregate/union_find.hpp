#pragma once
/// \file union_find.hpp
/// Disjoint sets of monomer indices with path halving; the root of a set is its smallest
/// index, so the labels (0..k-1 in the order of each set's smallest member) are deterministic.
/// The one union-find of the code: touching components of an aggregate, the pieces of an input
/// file, and the fragments of a collision (collision/fragments.hpp) all use it.
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace sand::aggregate {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }

  [[nodiscard]] std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    const std::uint32_t ra = find(a), rb = find(b);
    if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);
  }
  /// Number of sets.
  [[nodiscard]] std::size_t count() {
    std::size_t k = 0;
    for (std::uint32_t i = 0; i < parent_.size(); ++i) k += find(i) == i;
    return k;
  }
  /// Label of every element: 0..k-1, ordered by the smallest index in each set.
  [[nodiscard]] std::vector<int> labels() {
    const auto n = static_cast<std::uint32_t>(parent_.size());
    std::vector<int> root_label(n, -1), out(n);
    int next = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::uint32_t r = find(i);
      if (root_label[r] < 0) root_label[r] = next++;
      out[i] = root_label[r];
    }
    return out;
  }

 private:
  std::vector<std::uint32_t> parent_;
};

}  // namespace sand::aggregate
