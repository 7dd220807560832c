// small_sort: the same order as std::sort on either side of its insertion limit, and equal keys
// kept in their order below it.
#include <gtest/gtest.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "sand/core/rng.hpp"
#include "sand/core/small_sort.hpp"

TEST(SmallSort, OrdersAsStdSortAboveAndBelowItsLimit) {
  sand::Rng rng(7);
  for (std::size_t m = 0; m <= 100; ++m) {
    std::vector<int> a(m);
    for (int& v : a) v = static_cast<int>(rng.uniform() * 20.0);  // many ties
    std::vector<int> b = a;
    sand::small_sort(a.data(), m, [](int x, int y) { return x < y; });
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b) << m;
  }
}

TEST(SmallSort, KeepsEqualKeysInOrderBelowTheLimit) {
  std::vector<std::pair<int, int>> a = {{3, 0}, {1, 1}, {3, 2}, {1, 3}, {2, 4}, {3, 5}};
  sand::small_sort(a.data(), a.size(), [](const auto& x, const auto& y) { return x.first < y.first; });
  const std::vector<std::pair<int, int>> expect = {{1, 1}, {1, 3}, {2, 4}, {3, 0}, {3, 2}, {3, 5}};
  EXPECT_EQ(a, expect);
}
