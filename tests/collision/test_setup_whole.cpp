// The set-up keeps every aggregate whole (issue 22): tree aggregates start with their bonds at
// the JKR equilibrium, an aggregate that splits anyway is refused with a message, and the
// aggregates whose branches broke off before they were hit now arrive whole.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "sand/aggregate/generate.hpp"
#include "sand/collision/collision.hpp"
#include "sand/collision/setup.hpp"
#include "sand/core/error.hpp"

using namespace sand;
using namespace sand::collision;

namespace {

aggregate::Aggregate generated(const std::string& method, std::size_t n, std::uint64_t seed, double df = 2.0) {
  aggregate::GeneratorSpec g;
  g.method = method;
  g.n = n;
  g.df = df;
  g.kf = 1.6;
  g.seed = seed;
  g.monomer_radius = Material::quartz().radius;
  return aggregate::generate(g);
}

/// Distances of the pairs that were touching (within 2a (1 + 1e-6)) in `before`, measured in `after`.
std::vector<double> bond_lengths(const std::vector<Vec3>& before, const std::vector<Vec3>& after, double a) {
  std::vector<double> d;
  for (std::size_t i = 0; i < before.size(); ++i)
    for (std::size_t j = i + 1; j < before.size(); ++j)
      if (norm(before[i] - before[j]) < 2.0 * a * (1.0 + 1e-6)) d.push_back(norm(after[i] - after[j]));
  return d;
}

}  // namespace

TEST(SetUpWhole, TreeBondsArePlacedAtTheJkrEquilibrium) {
  const Material q = Material::quartz();
  const double delta_0 = derive(q).delta_0;
  for (const auto& [method, df] : {std::pair{"tpca", 2.0}, std::pair{"pca", 0.0}, std::pair{"tpca", 2.5}}) {
    const auto agg = generated(method, 150, 11, df);
    std::vector<Vec3> x = agg.positions;
    ASSERT_EQ(place_contacts_at_equilibrium(x, q.radius, delta_0), 149u) << method;
    const auto d = bond_lengths(agg.positions, x, q.radius);
    ASSERT_EQ(d.size(), 149u);
    for (double l : d) EXPECT_NEAR(l, 2.0 * q.radius - delta_0, 1e-12 * q.radius) << method;
  }
}

TEST(SetUpWhole, AggregateWithLoopsIsLeftAsItIs) {
  const Material q = Material::quartz();
  const auto agg = generated("bam2", 60, 4);  // about 3 contacts per arrival: loops
  std::vector<Vec3> x = agg.positions;
  EXPECT_EQ(place_contacts_at_equilibrium(x, q.radius, derive(q).delta_0), 0u);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(x[i], agg.positions[i]);
}

TEST(SetUpWhole, SplitAggregateIsRefusedNamingItsPieces) {
  CollisionSpec spec;
  spec.target.generator.method = "pca";
  spec.target.generator.n = 5;
  spec.target.generator.seed = 77;
  spec.seed = 9;
  // Projectile 0-2 whole; target 3-7 in pieces of 3 and 2.
  const std::vector<std::pair<std::uint32_t, std::uint32_t>> contacts{{0, 1}, {1, 2}, {3, 4}, {4, 5}, {6, 7}};
  try {
    require_whole(contacts, 3, 5, spec);
    FAIL() << "a split target was accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("target"), std::string::npos) << m;
    EXPECT_NE(m.find("2 pieces of 3, 2 monomers"), std::string::npos) << m;
    EXPECT_NE(m.find("seed=77"), std::string::npos) << m;
  }
  const std::vector<std::pair<std::uint32_t, std::uint32_t>> whole{{0, 1}, {1, 2}, {3, 4}, {4, 5}, {5, 6}, {6, 7}};
  EXPECT_NO_THROW(require_whole(whole, 3, 5, spec));
}

// The aggregate and orientation of a miss in the committed N = 1000 study's PCA class, and one of
// a 200-monomer PCA found by the whole-aggregate check: with the old relaxation (a pull-in from
// touching distance at drag 1/t_c; 10/t_c broke others) their branches broke off (60 of 1000,
// 62 of 200) before anything touched them.
TEST(SetUpWhole, AggregatesThatLostABranchInTheSetUpArriveWhole) {
  struct Case {
    std::size_t n;
    std::uint64_t aggregate_seed, collision_seed;
  };
  for (const Case c : {Case{1000, 15078653716293633921ULL, 6810883617997471419ULL},
                       Case{200, 14805469108490387839ULL, 11036086390616527337ULL}}) {
    CollisionSpec spec;
    aggregate::Aggregate agg = generated("pca", c.n, c.aggregate_seed);
    spec.projectile.monomers = agg;
    spec.target.monomers = agg;
    spec.velocity = 5.0;  // 0.05 m/s
    spec.b_frac = 0.95;
    spec.seed = c.collision_seed;
    const auto r = collide_json(spec);
    EXPECT_EQ(r["classification"], "miss");
    ASSERT_EQ(r["fragments"].size(), 2u) << r["fragments"].dump();
    for (const auto& f : r["fragments"]) EXPECT_EQ(f["n"].get<std::size_t>(), c.n);
  }
}
