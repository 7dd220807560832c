// The growth efficiency f_gro and the growth threshold (src/sand/analysis/growth.hpp) on synthetic
// collisions whose answer is known.
#include <gtest/gtest.h>

#include <cmath>

#include <fmt/format.h>

#include "sand/analysis/growth.hpp"
#include "sand/core/error.hpp"
#include "sand/core/rng.hpp"

namespace {

using namespace sand::analysis;

/// Equal masses n + n; the largest fragment holds `largest` monomers, the rest are monomers.
Collision outcome(double n, double largest, double v, double b, int realisation, int orientation = 0) {
  Collision c;
  c.id = fmt::format("v{}-b{}-r{}-o{}", v, b, realisation, orientation);
  c.class_name = "c";
  c.n1 = c.n2 = n;
  c.velocity = v;
  c.b_frac = b;
  c.realisation = realisation;
  c.orientation = orientation;
  c.model = "jkr";
  c.material = "ice 1e-05";
  c.version = "test";
  c.fragments.push_back({largest, 0.2, 1});
  if (2 * n - largest > 0) c.fragments.push_back({1, 1, 2 * n - largest});
  return c;
}

TEST(Growth, EfficiencyOfTheSimpleOutcomes) {
  EXPECT_DOUBLE_EQ(growth_efficiency(outcome(100, 200, 1, 0, 0)), 1.0);   // sticking
  EXPECT_DOUBLE_EQ(growth_efficiency(outcome(100, 100, 1, 0, 0)), 0.0);   // target as it was
  EXPECT_DOUBLE_EQ(growth_efficiency(outcome(100, 40, 1, 0, 0)), -0.6);   // target lost 60 %
  // Unequal masses: 10 onto 1000, 1004 left: 4 of the 10 stayed.
  Collision c;
  c.n1 = 10, c.n2 = 1000;
  c.fragments = {{1004, 0.2, 1}, {1, 1, 6}};
  EXPECT_DOUBLE_EQ(growth_efficiency(c), 0.4);
}

TEST(Growth, CrossingInterpolatesAndSaysWhenOutside) {
  const Crossing c = growth_crossing({10, 20, 30, 40}, {0.8, 0.4, -0.2, -0.6});
  ASSERT_TRUE(c.found());
  EXPECT_NEAR(c.v, 20 + 10 * 0.4 / 0.6, 1e-12);
  EXPECT_TRUE(growth_crossing({10, 20}, {-0.1, -0.5}).below);
  EXPECT_TRUE(growth_crossing({10, 20}, {0.3, 0.1}).above);
  // The first downward crossing, also when f rises again later.
  EXPECT_NEAR(growth_crossing({1, 2, 3, 4}, {0.5, -0.5, 0.5, -0.5}).v, 1.5, 1e-12);
  EXPECT_THROW((void)growth_crossing({1, 2}, {1}), sand::Error);
}

TEST(Growth, CurveIsTheAreaWeightedAverageAndFindsAKnownThreshold) {
  // f_gro = 1 - v / 50 at every b and realisation: threshold at v = 50 exactly.
  std::vector<Collision> cs;
  const std::vector<double> bs = {0.0, 0.5, 0.9};
  for (double v : {20.0, 40.0, 60.0, 80.0})
    for (double b : bs)
      for (int r = 0; r < 3; ++r) cs.push_back(outcome(1000, 1000 * (2 - v / 50), v, b, r));
  GrowthOptions o;
  o.bootstrap = 200;
  const auto curves = growth_curves(cs, o);
  ASSERT_EQ(curves.size(), 1u);
  const auto& g = curves.front();
  ASSERT_EQ(g.points.size(), 4u);
  EXPECT_NEAR(g.points[0].f_gro, 0.6, 1e-12);
  EXPECT_NEAR(g.points[3].f_gro, -0.6, 1e-12);
  ASSERT_TRUE(g.threshold.found());
  EXPECT_NEAR(g.threshold.v, 50, 1e-9);
  // No scatter between realisations: the interval collapses onto the estimate.
  EXPECT_NEAR(g.threshold_lo, 50, 1e-9);
  EXPECT_NEAR(g.threshold_hi, 50, 1e-9);
  EXPECT_EQ(g.realisations, 3u);
}

TEST(Growth, BWeightsFollowTheSeedRings) {
  // f = 1 head-on, 0 at b = 0.5 and above: the average is the head-on ring's weight.
  std::vector<Collision> cs;
  const std::vector<double> bs = {0.0, 0.5, 0.9};
  for (double b : bs) cs.push_back(outcome(100, b == 0 ? 200 : 100, 10, b, 0));
  GrowthOptions o;
  o.bootstrap = 0;
  const auto g = growth_curves(cs, o).front();
  EXPECT_NEAR(g.points[0].f_gro, b_weights(bs).front(), 1e-12);
  ASSERT_EQ(g.points[0].f_per_b.size(), 3u);
  EXPECT_DOUBLE_EQ(g.points[0].f_per_b[0], 1.0);
}

TEST(Growth, IntervalCoversTheTruthAndWidensWithScatter) {
  // Realisations scatter: f = 1 - v / (50 + s_r) with s_r drawn per realisation; the true
  // threshold of the mean curve lies near 50, and the interval must be wider than with no scatter.
  sand::Rng rng(7);
  std::vector<Collision> cs;
  for (int r = 0; r < 8; ++r) {
    const double s = 10 * (rng.uniform() - 0.5);
    for (double v : {30.0, 40.0, 50.0, 60.0, 70.0})
      for (double b : {0.0, 0.5}) cs.push_back(outcome(1000, 1000 * (2 - v / (50 + s)), v, b, r));
  }
  GrowthOptions o;
  o.bootstrap = 400;
  const auto g = growth_curves(cs, o).front();
  ASSERT_TRUE(g.threshold.found());
  EXPECT_GT(g.threshold_hi - g.threshold_lo, 0.5);
  EXPECT_LT(g.threshold_lo, g.threshold.v);
  EXPECT_GT(g.threshold_hi, g.threshold.v);
  EXPECT_NEAR(g.threshold.v, 50, 4);
  // Same inputs and seed, same interval; another seed, another draw.
  const auto g2 = growth_curves(cs, o).front();
  EXPECT_EQ(g.threshold_lo, g2.threshold_lo);
  o.bootstrap_seed = 1;
  EXPECT_NE(growth_curves(cs, o).front().threshold_lo, g.threshold_lo);
}

TEST(Growth, SeparatesModelsAndRefusesAnIncompleteGrid) {
  std::vector<Collision> cs;
  for (double v : {10.0, 20.0})
    for (double b : {0.0, 0.5}) {
      cs.push_back(outcome(100, 150, v, b, 0));
      Collision c = outcome(100, 50, v, b, 0);
      c.id += "-pd09";
      c.model = "pd09";
      cs.push_back(c);
    }
  GrowthOptions o;
  o.bootstrap = 0;
  const auto curves = growth_curves(cs, o);
  ASSERT_EQ(curves.size(), 2u);
  EXPECT_EQ(curves[0].model, "jkr");
  EXPECT_NEAR(curves[0].points[0].f_gro, 0.5, 1e-12);
  EXPECT_NEAR(curves[1].points[0].f_gro, -0.5, 1e-12);
  o.model = "pd09";
  EXPECT_EQ(growth_curves(cs, o).size(), 1u);
  o.model = "nope";
  EXPECT_THROW((void)growth_curves(cs, o), sand::Error);
  o.model = "";
  cs.pop_back();  // pd09 at v = 20, b = 0.5 missing: that velocity is left out and listed
  const auto partial = growth_curves(cs, o);
  ASSERT_EQ(partial[1].points.size(), 1u);
  EXPECT_EQ(partial[1].dropped_velocities, std::vector<double>{20.0});
  EXPECT_TRUE(partial[0].dropped_velocities.empty());
  // pd09 at v = 10, b = 0 missing too: no velocity is complete over the b values run (0 and 0.5)
  std::erase_if(cs, [](const Collision& c) { return c.model == "pd09" && c.velocity == 10.0 && c.b_frac == 0.0; });
  EXPECT_THROW((void)growth_curves(cs, o), sand::Error);
}

}  // namespace
