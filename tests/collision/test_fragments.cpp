// Unit tests of the fragment analysis, classification and set-up geometry (no engine run).
#include <gtest/gtest.h>


#include <cmath>
#include <limits>

#include "sand/collision/classify.hpp"
#include "sand/collision/fragments.hpp"
#include "sand/collision/setup.hpp"
#include "sand/collision/source_spec.hpp"
#include "sand/core/error.hpp"
#include "sand/core/quaternion.hpp"
#include "sand/core/rng.hpp"

using namespace sand;
using namespace sand::collision;

TEST(Fragments, ComponentsOfHandGraph) {
  // 0-1-2 chain, 3 alone, 4-5 pair; labels ordered by the smallest member index.
  const std::vector<std::pair<std::uint32_t, std::uint32_t>> c{{1, 2}, {4, 5}, {0, 1}};
  const auto l = connected_components(6, c);
  EXPECT_EQ(l, (std::vector<int>{0, 0, 0, 1, 2, 2}));
}

TEST(Fragments, NoContactsMeansEveryMonomerAlone) {
  const auto l = connected_components(4, {});
  EXPECT_EQ(l, (std::vector<int>{0, 1, 2, 3}));
}

TEST(Fragments, RigidRotationHasNoInternalKineticEnergy) {
  // A dimer spinning rigidly about z with omega: v = omega x r for both monomers, spins = omega.
  const double m = 2.0, inertia = 0.3, w = 5.0;
  const std::vector<Vec3> x{{-1, 0, 0}, {1, 0, 0}};
  const std::vector<Vec3> v{{0, -w, 0}, {0, w, 0}};
  const std::vector<Vec3> om{{0, 0, w}, {0, 0, w}};
  const std::vector<int> labels{0, 0};
  const auto f = fragment_motion(labels, x, v, om, m, inertia);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NEAR(f[0].internal_kinetic, 0.0, 1e-12 * (m * w * w));
  // Now make them vibrate along x: internal energy = 2 * 1/2 m u^2.
  const std::vector<Vec3> v2{{-0.5, -w, 0}, {0.5, w, 0}};
  const auto g = fragment_motion(labels, x, v2, om, m, inertia);
  EXPECT_NEAR(g[0].internal_kinetic, m * 0.25, 1e-12);
}

TEST(Fragments, TranslationIsNotInternal) {
  const std::vector<Vec3> x{{0, 0, 0}, {2, 0, 0}, {10, 0, 0}};
  const std::vector<Vec3> v{{3, 1, 0}, {3, 1, 0}, {-1, 0, 0}};
  const std::vector<Vec3> om(3);
  const std::vector<int> labels{0, 0, 1};
  const auto f = fragment_motion(labels, x, v, om, 1.0, 0.4);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_NEAR(f[0].internal_kinetic, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(f[0].velocity.x, 3.0);
  EXPECT_DOUBLE_EQ(f[1].centre.x, 10.0);
  // Fragment 1 is ahead in x and moves at -1 while fragment 0 moves at (3, 1): they approach,
  // with a closest approach of the centres of sqrt(81 - 36^2/17) = 2.18; fragment 0 reaches 1
  // from its centre, fragment 1 (a monomer) 0.
  EXPECT_TRUE(all_receding(f, 1.1));   // 1 + 0 + 1.1 < 2.18: they pass
  EXPECT_FALSE(all_receding(f, 1.3));  // 1 + 0 + 1.3 > 2.18: they would touch
}

TEST(Fragments, RecedingAndApproaching) {
  std::vector<FragmentMotion> f(2);
  f[0].centre = {0, 0, 0};
  f[1].centre = {1, 0, 0};
  f[0].velocity = {-1, 0, 0};
  f[1].velocity = {1, 0, 0};
  f[0].extent = f[1].extent = 0.2;
  EXPECT_TRUE(all_receding(f, 0.1));
  f[1].velocity = {-2, 0, 0};
  EXPECT_FALSE(all_receding(f, 0.1));
}

TEST(Fragments, ApproachingPairsThatPassTooFarApartCannotMeet) {
  // Fragment 1 at (10, 3): moving at -1 along x it passes fragment 0 at a closest distance of 3.
  std::vector<FragmentMotion> f(2);
  f[1].centre = {10, 3, 0};
  f[1].velocity = {-1, 0, 0};
  f[0].extent = 1.0;
  f[1].extent = 1.0;
  EXPECT_TRUE(all_receding(f, 0.5));   // 3 > 1 + 1 + 0.5
  EXPECT_FALSE(all_receding(f, 1.5));  // 3 < 1 + 1 + 1.5: they would touch
}

TEST(Fragments, GyrationEigenvaluesOfALine) {
  const std::vector<Vec3> x{{-1, 0, 0}, {1, 0, 0}};
  const auto e = gyration_eigenvalues(x);
  EXPECT_NEAR(e[0], 1.0, 1e-14);
  EXPECT_NEAR(e[1], 0.0, 1e-14);
  EXPECT_NEAR(e[2], 0.0, 1e-14);
}

TEST(Classify, EachBranch) {
  ClassifyInput in;
  in.n_total = 100;
  in.touched = false;
  in.fragment_sizes = {50, 50};
  EXPECT_EQ(classify(in), "miss");
  in.touched = true;
  EXPECT_EQ(classify(in), "bouncing");
  in.fragment_sizes = {48, 47, 1, 1, 1, 1, 1};
  EXPECT_EQ(classify(in), "erosion");  // two big remnants keep 95%
  in.fragment_sizes = {90, 5, 5};
  EXPECT_EQ(classify(in), "erosion");
  in.fragment_sizes = {40, 20, 10, 10, 10, 10};
  EXPECT_EQ(classify(in), "fragmentation");
  in.fragment_sizes = std::vector<std::size_t>(100, 1);
  EXPECT_EQ(classify(in), "catastrophic-destruction");
  in.fragment_sizes = {100};
  in.touching.phi_sigma = 0.1;
  in.touching.gyration = {4, 1, 1};
  in.final.phi_sigma = 0.1;
  in.final.gyration = {4, 1, 1};
  EXPECT_EQ(classify(in), "hit-and-stick");
  in.final.phi_sigma = 0.12;
  EXPECT_EQ(classify(in), "compaction");
  in.final.phi_sigma = 0.1;
  in.final.gyration = {4, 1, 0.5};
  EXPECT_EQ(classify(in), "flattening");
  in.final.gyration = {6, 1, 1};
  EXPECT_EQ(classify(in), "stretching");
}

TEST(Classify, BouncingNeedsEachRemnantToBeOneAggregatesOwn) {
  ClassifyInput in;
  in.n_total = 100;
  in.touched = true;
  in.fragment_sizes = {50, 50};
  in.from_projectile = {50, 0};
  EXPECT_EQ(classify(in), "bouncing");
  in.from_projectile = {2, 47};  // each mostly one aggregate, 96% and 94%
  EXPECT_EQ(classify(in), "bouncing");
  in.from_projectile = {25, 25};  // a 50/50 split of mixed material
  EXPECT_EQ(classify(in), "erosion");
  in.fragment_sizes = {60, 40};
  in.from_projectile = {0, 0};    // both from the target
  EXPECT_EQ(classify(in), "erosion");
}

TEST(Classify, TwoMonomersThatStickAreHitAndStick) {
  ClassifyInput in;
  in.n_total = 2;
  in.touched = true;
  in.fragment_sizes = {2};
  in.touching.phi_sigma = 0.5;
  in.touching.gyration = {1, 0, 0};  // a dimer: no second axis, the ratios would be 0/0
  in.final.phi_sigma = 0.6;  // the old code called a dimer with a tiny overlap change "compaction"
  in.final.gyration = {1, 0, 0};
  EXPECT_EQ(classify(in), "hit-and-stick");
}

TEST(SetUpGeometry, TwoMonomersTouchAtTheContactDistance) {
  const double r = 1.0;
  const std::vector<Vec3> one{{0, 0, 0}};
  EXPECT_NEAR(touching_separation(one, one, 0.0, r), 2.0 * r, 1e-15);
  const double b = 1.2;
  EXPECT_NEAR(touching_separation(one, one, b, r), std::sqrt(4.0 * r * r - b * b), 1e-15);
  EXPECT_LT(touching_separation(one, one, 2.0 * r + 1e-9, r), 0.0);  // never touch
}

TEST(SetUpGeometry, ChainsHeadOnTouchAtTheirTips) {
  // Projectile chain along x centred at 0 (tips at +-2r), target the same: X = 4r + 2r.
  const double r = 1.0;
  const std::vector<Vec3> chain{{-2, 0, 0}, {0, 0, 0}, {2, 0, 0}};
  EXPECT_NEAR(touching_separation(chain, chain, 0.0, r), 6.0, 1e-14);
}

TEST(SetUpGeometry, GridSearchEqualsEveryPairForRandomClouds) {
  // The O(N) search must return the very maximum that the all-pairs loop finds.
  const double r = 1.0;
  sand::Rng rng(31);
  for (int trial = 0; trial < 6; ++trial) {
    std::vector<Vec3> p, t;
    for (int k = 0; k < 300; ++k) p.push_back({rng.uniform(-9, 9), rng.uniform(-9, 9), rng.uniform(-9, 9)});
    for (int k = 0; k < 400; ++k) t.push_back({rng.uniform(-12, 12), rng.uniform(-12, 12), rng.uniform(-12, 12)});
    const double b = rng.uniform(-15, 15);
    double brute = -std::numeric_limits<double>::infinity();
    for (const auto& a : p)
      for (const auto& c : t) {
        const double dy = a.y + b - c.y, dz = a.z - c.z;
        if (dy * dy + dz * dz < 4.0 * r * r) brute = std::max(brute, std::sqrt(4.0 * r * r - dy * dy - dz * dz) + a.x - c.x);
      }
    EXPECT_EQ(touching_separation(p, t, b, r), std::isfinite(brute) ? brute : -1.0) << "trial " << trial;
  }
}

TEST(SourceSpec, ParsesGeneratorSpecs) {
  const auto s = parse_source("tpca:n=50,df=1.8,kf=1.3,seed=7");
  EXPECT_TRUE(s.file.empty());
  EXPECT_EQ(s.generator.method, "tpca");
  EXPECT_EQ(s.generator.n, 50u);
  EXPECT_DOUBLE_EQ(s.generator.df, 1.8);
  EXPECT_DOUBLE_EQ(s.generator.kf, 1.3);
  EXPECT_EQ(s.generator.seed, 7u);
}

TEST(SourceSpec, RejectsBadSpecs) {
  EXPECT_THROW((void)parse_source("no-such-file.xyz"), Error);
  EXPECT_THROW((void)parse_source("nosuchmethod:n=5"), Error);
  EXPECT_THROW((void)parse_source("tpca:n=-3"), Error);
  EXPECT_THROW((void)parse_source("tpca:n=2.5"), Error);
  EXPECT_THROW((void)parse_source("tpca:colour=red"), Error);
  EXPECT_THROW((void)parse_source("tpca:n=nan"), Error);
}

namespace {

FragmentMotion moving(Vec3 centre, Vec3 velocity, double extent) {
  FragmentMotion f;
  f.n = 10;
  f.centre = centre;
  f.velocity = velocity;
  f.extent = extent;
  return f;
}

}  // namespace

TEST(Settling, PairsThatCanMeetCountOnlyApproachesWithinTheHorizon) {
  // Head on: 10 apart, reach 1 + 1 + 0.5, closing at 2 per unit time: they come within reach at
  // t = (10 - 2.5) / 2 = 3.75.
  const std::vector<FragmentMotion> head_on = {moving({0, 0, 0}, {1, 0, 0}, 1), moving({10, 0, 0}, {-1, 0, 0}, 1)};
  EXPECT_EQ(pairs_that_can_meet(head_on, 0.5, 3.8), 1u);
  EXPECT_EQ(pairs_that_can_meet(head_on, 0.5, 3.7), 0u);
  // Receding, even with overlapping extents: never.
  const std::vector<FragmentMotion> apart = {moving({0, 0, 0}, {-1, 0, 0}, 3), moving({1, 0, 0}, {1, 0, 0}, 3)};
  EXPECT_EQ(pairs_that_can_meet(apart, 0.5, 1e9), 0u);
  // Passing 5 apart with a reach of 2.5: never.
  const std::vector<FragmentMotion> wide = {moving({0, 0, 0}, {1, 0, 0}, 1), moving({10, 5, 0}, {-1, 0, 0}, 1)};
  EXPECT_EQ(pairs_that_can_meet(wide, 0.5, 1e9), 0u);
  // Approaching and already within reach: now.
  const std::vector<FragmentMotion> close = {moving({0, 0, 0}, {1, 0, 0}, 1), moving({2, 0, 0}, {-1, 0, 0}, 1)};
  EXPECT_EQ(pairs_that_can_meet(close, 0.5, 0.0), 1u);
}

TEST(Settling, ARecedingFragmentStillInsideAnotherIsHeldWhileItsArmsAreNear) {
  // Fragment 0: a rod of 11 monomers along x (centre at 5, extent 5); fragment 1: two
  // monomers above its middle, at y = 2.5 and 4.5 (nearest gap 2.5 centre to centre), moving
  // away in +y. Contact distance 2.
  std::vector<Vec3> x;
  std::vector<int> labels;
  for (int k = 0; k <= 10; ++k) {
    x.push_back({static_cast<double>(k), 0, 0});
    labels.push_back(0);
  }
  x.push_back({5, 2.5, 0});
  x.push_back({5, 4.5, 0});
  labels.push_back(1);
  labels.push_back(1);
  FragmentMotion rod = moving({5, 0, 0}, {0, 0, 0}, 5);
  FragmentMotion pair = moving({5, 3.5, 0}, {0, 1, 0}, 1);
  rod.n = 11;
  pair.n = 2;
  const std::vector<int> both{0, 1};
  // Receding at 1: in a window of 0.4 the gap can close by 0.4 < 0.5: free; in 0.6, held.
  EXPECT_EQ(receding_pairs_in_reach(labels, x, std::vector<FragmentMotion>{rod, pair}, both, 2.0, 0.4), 0u);
  EXPECT_EQ(receding_pairs_in_reach(labels, x, std::vector<FragmentMotion>{rod, pair}, both, 2.0, 0.6), 1u);
  // The rod's spin (0.2 rad per unit time at extent 5) adds 1 to the closing speed: 0.3 holds it.
  FragmentMotion spinning = rod;
  spinning.spin = {0, 0, 0.2};
  EXPECT_EQ(receding_pairs_in_reach(labels, x, std::vector<FragmentMotion>{spinning, pair}, both, 2.0, 0.3), 1u);
  EXPECT_EQ(receding_pairs_in_reach(labels, x, std::vector<FragmentMotion>{spinning, pair}, both, 2.0, 0.2), 0u);
  // Only the listed fragments count.
  EXPECT_EQ(receding_pairs_in_reach(labels, x, std::vector<FragmentMotion>{rod, pair}, std::vector<int>{0}, 2.0, 1.0),
            0u);
  // Approaching pairs are the straight-line test's, not this one's.
  FragmentMotion coming = pair;
  coming.velocity = {0, -1, 0};
  EXPECT_EQ(receding_pairs_in_reach(labels, x, std::vector<FragmentMotion>{rod, coming}, both, 2.0, 1.0), 0u);
  // Extents apart (the pair moved to y = 20): free whatever the window.
  std::vector<Vec3> far = x;
  far[11].y = 19.0;
  far[12].y = 21.0;
  FragmentMotion gone = moving({5, 20, 0}, {0, 1, 0}, 1);
  gone.n = 2;
  EXPECT_EQ(receding_pairs_in_reach(labels, far, std::vector<FragmentMotion>{rod, gone}, both, 2.0, 3.0), 0u);
}

TEST(Settling, BodyFramePhiDoesNotChangeWhenTheFragmentTurns) {
  const double a = 1.0;
  std::vector<Vec3> x = {{0, 0, 0}, {2, 0, 0}, {4, 0, 0}, {4, 2, 0}, {4, 2, 2}, {6, 2, 2}, {1, 1.7, 0.3}};
  const double phi = body_frame_phi(x, a);
  EXPECT_GT(phi, 0.0);
  EXPECT_LT(phi, 1.0);
  const Quaternion q = normalized(Quaternion{0.3, -0.5, 0.7, 0.2});
  std::vector<Vec3> turned;
  for (const auto& p : x) turned.push_back(rotate(q, p) + Vec3{5, -3, 1});
  EXPECT_NEAR(body_frame_phi(turned, a), phi, 1e-9 * phi);
  // A sphere of one monomer: sigma = pi a^2, phi = 1.
  EXPECT_NEAR(body_frame_phi(std::vector<Vec3>{{1, 2, 3}}, a), 1.0, 1e-12);
}
