// The settling comparison (collision/settling.hpp): which changes of the fragment sizes count.
#include <gtest/gtest.h>

#include <vector>

#include "sand/collision/settling.hpp"

using sand::collision::settling::same_outcome;
using Sizes = std::vector<std::size_t>;

namespace {

/// One large fragment of `large` monomers and `small` single monomers.
Sizes eroded(std::size_t large, std::size_t small) {
  Sizes s{large};
  s.insert(s.end(), small, 1);
  return s;
}

}  // namespace

TEST(Settling, EmptyAndIdenticalOutcomes) {
  EXPECT_TRUE(same_outcome({}, {}));
  EXPECT_FALSE(same_outcome({}, {10}));
  EXPECT_FALSE(same_outcome({10}, {}));
  EXPECT_TRUE(same_outcome({600, 400}, {600, 400}));
}

TEST(Settling, LargeFragmentsMustKeepTheirNumberAndMass) {
  // N = 1000: a large fragment holds >= 10; its mass may move by 2% (or one monomer).
  EXPECT_TRUE(same_outcome({600, 400}, {599, 401}));
  EXPECT_FALSE(same_outcome({600, 400}, {580, 420}));    // 20 > 2% of 600 (12)
  EXPECT_FALSE(same_outcome({990, 10}, {1000}));          // a large fragment merged
  EXPECT_FALSE(same_outcome({500, 480, 20}, {500, 500}));
}

TEST(Settling, AFewSmallFragmentsChangingIsNoChange) {
  // 1000 monomers, 101 fragments: the count may move by 1.
  EXPECT_TRUE(same_outcome(eroded(900, 100), eroded(899, 101)));
  // 3 more monomers chipped off: count +3 > 1 and small mass +3 > max(1, 0.001 N) = 1.
  EXPECT_FALSE(same_outcome(eroded(897, 103), eroded(900, 100)));
}

TEST(Settling, SlowErosionOfALargeSystemIsNoChange) {
  // N = 1e5, one body and 300 eroded monomers: 50 more monomers leave in a window. The count
  // moves by 17% (> 1%), the mass in small fragments by 5e-4 of N (< 0.1%): settled.
  const std::size_t n = 100000;
  EXPECT_TRUE(same_outcome(eroded(n - 350, 350), eroded(n - 300, 300)));
  // 150 monomers (1.5e-3 of N) is a change.
  EXPECT_FALSE(same_outcome(eroded(n - 450, 450), eroded(n - 300, 300)));
}

TEST(Settling, SmallFragmentsSplittingWithoutLosingMassIsNoChange) {
  // 20 trimers become 20 dimers and 20 monomers: the count moves by 20 (of 21), the mass in
  // small fragments not at all.
  Sizes before{940};
  before.insert(before.end(), 20, 3);
  Sizes after{940};
  after.insert(after.end(), 20, 2);
  after.insert(after.end(), 20, 1);
  EXPECT_TRUE(same_outcome(after, before));
}
