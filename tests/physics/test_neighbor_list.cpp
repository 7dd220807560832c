// The candidate-pair search against the brute-force list: dense bins (a compact cloud) and
// the hashed grid (two clouds far apart), kept pairs, and a search split into ranges.
#include <algorithm>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sand/core/rng.hpp"
#include "sand/physics/neighbor_list.hpp"

namespace {

using namespace sand;
using namespace sand::physics;

/// Every pair i < j closer than cutoff, plus `keep`, sorted and unique.
PairList brute_force(const std::vector<Vec3>& x, double cutoff, const PairList& keep) {
  PairList out = keep;
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = i + 1; j < x.size(); ++j)
      if (norm2(x[i] - x[j]) < cutoff * cutoff) out.emplace_back(i, j);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

/// n points in a cube of edge `edge` around `centre`.
void scatter(std::vector<Vec3>& x, std::size_t n, const Vec3& centre, double edge, Rng& rng) {
  for (std::size_t k = 0; k < n; ++k)
    x.push_back(centre + Vec3{rng.uniform(-0.5, 0.5) * edge, rng.uniform(-0.5, 0.5) * edge, rng.uniform(-0.5, 0.5) * edge});
}

void expect_same_as_brute_force(const std::vector<Vec3>& x, double cutoff) {
  // Kept pairs: some far apart (an active contact is kept at any distance), some duplicates
  // of near pairs.
  PairList keep = {{0, 7}, {3, 4}, {5, static_cast<std::uint32_t>(x.size() - 1)}};
  std::sort(keep.begin(), keep.end());
  const PairList want = brute_force(x, cutoff, keep);
  NeighborList list;
  PairList got;
  list.build(x, cutoff, keep, got);
  EXPECT_EQ(got, want);
  // The shared search: ranges concatenated in order give the one-range list.
  list.bin(x, cutoff);
  PairList joined, part;
  std::vector<std::uint32_t> scratch;
  const std::size_t cuts[] = {0, x.size() / 3, x.size() / 2 + 1, x.size()};
  for (int r = 0; r < 3; ++r) {
    list.search(x, cuts[r], cuts[r + 1], keep, part, scratch);
    joined.insert(joined.end(), part.begin(), part.end());
  }
  EXPECT_EQ(joined, want);
}

TEST(NeighborList, CompactCloudFindsEveryNearPair) {
  Rng rng(11);
  std::vector<Vec3> x;
  scatter(x, 600, {1.0, -2.0, 0.5}, 10.0, rng);  // dense bins: about 1.4 points per cell
  const double cutoff = 1.3;
  expect_same_as_brute_force(x, cutoff);
  EXPECT_GT(brute_force(x, cutoff, {}).size(), 300u);  // the test has pairs to find
}

TEST(NeighborList, CloudsFarApartFindEveryNearPair) {
  Rng rng(12);
  std::vector<Vec3> x;
  scatter(x, 300, {0.0, 0.0, 0.0}, 6.0, rng);
  scatter(x, 300, {1e4, -3e3, 2e4}, 6.0, rng);  // a box of ~1e13 cells: the hashed grid
  expect_same_as_brute_force(x, 1.1);
}

TEST(NeighborList, PointsOnCellFacesAndAFlatSheet) {
  // Coordinates on exact multiples of the cell edge, and a sheet one cell thick: pairs at
  // distances just under the cutoff across cell faces.
  std::vector<Vec3> x;
  const double cutoff = 0.5;
  for (int a = 0; a < 12; ++a)
    for (int b = 0; b < 12; ++b) x.push_back({a * cutoff, b * cutoff * 0.999999, 0.0});
  expect_same_as_brute_force(x, cutoff);
}

}  // namespace
