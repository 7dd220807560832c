// The engine's storage order (physics/spatial_order.hpp): slabs along the longest extent, a
// Morton curve inside each, keys that depend on the positions only.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <vector>

#include "sand/core/rng.hpp"
#include "sand/physics/spatial_order.hpp"

using sand::Vec3;
using sand::physics::spatial_keys;

namespace {

/// Interleaves the bits of (a, b, c), a the most significant of each triple: the reference
/// Morton code, written bit by bit.
std::uint64_t morton_by_bits(std::uint64_t a, std::uint64_t b, std::uint64_t c, int bits) {
  std::uint64_t key = 0;
  for (int k = bits - 1; k >= 0; --k) key = key << 3 | ((a >> k) & 1) << 2 | ((b >> k) & 1) << 1 | ((c >> k) & 1);
  return key;
}

}  // namespace

/// The key spatial_keys should give the cell (i along, j, k across) of a system whose shorter
/// extents span 2^bits cells: slabs 2^(bits - 2) cells thick, Morton order inside.
std::uint64_t expected_key(std::uint64_t i, std::uint64_t j, std::uint64_t k, int bits) {
  const int along_bits = std::max(0, bits - 2);
  const std::uint64_t slab = i >> along_bits, in_slab = i & ((std::uint64_t{1} << along_bits) - 1);
  return slab << (3 * bits) | morton_by_bits(in_slab, j, k, bits);
}

TEST(SpatialOrder, InsideASlabTheKeyIsTheMortonCodeOfTheCell) {
  // 16 x 16 x 16 cells of edge 1, a point at each cell's centre (x longest by a hair, so x is
  // the "along" axis): slabs of 4 cells in x, each a Morton-ordered 4 x 16 x 16 box.
  std::vector<Vec3> x;
  std::vector<std::uint64_t> expected;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j)
      for (int k = 0; k < 16; ++k) {
        x.push_back({i + 0.5 + (i == 15 ? 1e-9 : 0.0), j + 0.5, k + 0.5});
        expected.push_back(expected_key(i, j, k, 4));
      }
  const auto keys = spatial_keys(x, 1.0);
  EXPECT_EQ(keys, expected);
  // Every key of slab s is below every key of slab s + 1.
  for (std::size_t m = 0; m < x.size(); ++m)
    for (std::size_t q = 0; q < x.size(); q += 37)
      if (static_cast<int>(x[m].x) / 4 < static_cast<int>(x[q].x) / 4) ASSERT_LT(keys[m], keys[q]) << m << ' ' << q;
}

TEST(SpatialOrder, ALongSystemIsCutIntoSlabsAlongItsLongestAxis) {
  // 64 x 8 x 8 cells: slabs of 2 cells along x (the longest).
  std::vector<Vec3> x;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k) x.push_back({i + 0.5, j + 0.5, k + 0.5});
  // Cell (i, j, k) of point m, along x.
  auto cell = [&](std::size_t m) {
    return std::array<std::uint64_t, 3>{static_cast<std::uint64_t>(x[m].x), static_cast<std::uint64_t>(x[m].y),
                                        static_cast<std::uint64_t>(x[m].z)};
  };
  const auto keys = spatial_keys(x, 1.0);
  for (std::size_t m = 0; m < x.size(); ++m) {
    const auto [i, j, k] = cell(m);
    EXPECT_EQ(keys[m], expected_key(i, j, k, 3)) << m;
  }
  // The longest axis is found whichever it is: the same points with x and z swapped (along =
  // z, then (z + 1) % 3 = x, then y).
  std::vector<Vec3> swapped;
  for (const Vec3& p : x) swapped.push_back({p.z, p.y, p.x});
  const auto keys_z = spatial_keys(swapped, 1.0);
  for (std::size_t m = 0; m < x.size(); ++m) {
    const auto [i, j, k] = cell(m);
    EXPECT_EQ(keys_z[m], expected_key(i, k, j, 3)) << m;
  }
  // A system two cells across: slabs one cell thick, i.e. a sort along x, then (y, z).
  std::vector<Vec3> thin;
  for (int i = 0; i < 10; ++i) thin.push_back({9.5 - i, (i % 2) + 0.5, 0.5});
  const auto keys_thin = spatial_keys(thin, 1.0);
  for (std::size_t m = 1; m < thin.size(); ++m) EXPECT_GT(keys_thin[m - 1], keys_thin[m]);
}

TEST(SpatialOrder, NeighboursEndUpNearInMemory) {
  // A cloud of 20 000 points in a 40^3 box sorted by the keys: the median distance in the
  // order between points one cell apart in y is a few entries (7 when written), where a sort
  // along x alone leaves them anywhere in a slice one cell thick (129 entries).
  sand::Rng rng(7);
  const std::size_t n = 20000;
  std::vector<Vec3> x(n);
  for (Vec3& p : x) p = {40.0 * rng.uniform(), 40.0 * rng.uniform(), 40.0 * rng.uniform()};
  auto median_gap = [&](const std::vector<std::uint64_t>& key) {
    std::vector<std::size_t> idx(n), rank(n);
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
    for (std::size_t r = 0; r < n; ++r) rank[idx[r]] = r;
    std::vector<std::size_t> gaps;
    for (std::size_t a = 0; a < n; a += 7)
      for (std::size_t b = 0; b < n; ++b) {
        const Vec3 d = x[a] - x[b];
        if (std::abs(d.x) < 0.5 && std::abs(d.z) < 0.5 && std::abs(d.y) > 0.8 && std::abs(d.y) < 1.2)
          gaps.push_back(rank[a] > rank[b] ? rank[a] - rank[b] : rank[b] - rank[a]);
      }
    std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
    return gaps[gaps.size() / 2];
  };
  std::vector<std::uint64_t> along_x(n);
  for (std::size_t k = 0; k < n; ++k) along_x[k] = static_cast<std::uint64_t>(x[k].x * 1e6);
  const std::size_t morton = median_gap(spatial_keys(x, 1.0)), slab = median_gap(along_x);
  EXPECT_GT(slab, n / 400) << "one axis " << slab;
  EXPECT_LT(morton, slab / 4) << "morton " << morton << " against one axis " << slab;
}

TEST(SpatialOrder, KeysDependOnPositionsOnlyAndSurviveExtremeSpreads) {
  EXPECT_TRUE(spatial_keys({}, 1.0).empty());
  // One fragment flown 1e9 cells away: the cells coarsen, keys stay ordered along the axis.
  const std::vector<Vec3> x{{0, 0, 0}, {1, 0, 0}, {1e9, 0, 0}, {2, 1, 0}};
  const auto k = spatial_keys(x, 1.0);
  EXPECT_LE(k[0], k[1]);
  EXPECT_LT(k[1], k[2]);
  EXPECT_EQ(spatial_keys(x, 1.0), k);
  // All points in one cell share a key.
  const std::vector<Vec3> same{{0.1, 0.2, 0.3}, {0.4, 0.1, 0.9}, {0.0, 0.0, 0.0}};
  const auto ks = spatial_keys(same, 1.0);
  EXPECT_EQ(ks[0], ks[1]);
  EXPECT_EQ(ks[1], ks[2]);
}
