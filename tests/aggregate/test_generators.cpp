// Generators: connectedness, no overlap, contacts at exactly 2a, the tpca scaling law after every
// addition, tree coordination 2(N-1)/N, migration contact counts, determinism, failure messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sand/aggregate/generate.hpp"
#include "sand/aggregate/generators.hpp"
#include "sand/aggregate/structure.hpp"
#include "sand/core/error.hpp"
#include "sand/core/rng.hpp"

namespace sa = sand::aggregate;

namespace {

sa::GeneratorSpec spec_of(const std::string& method, std::size_t n, std::uint64_t seed = 1, double df = 2.0, double kf = 1.6) {
  sa::GeneratorSpec s;
  s.method = method;
  s.n = n;
  s.seed = seed;
  s.df = df;
  s.kf = kf;
  return s;
}

/// Smallest centre distance over all pairs, brute force [cm].
double min_pair_distance(const sa::Aggregate& a) {
  double m = INFINITY;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = i + 1; j < a.size(); ++j) m = std::min(m, sand::norm(a.positions[i] - a.positions[j]));
  return m;
}

/// Checks shared by every generator.
void expect_valid(const sa::Aggregate& a, std::size_t n) {
  ASSERT_EQ(a.size(), n);
  const auto comp = sa::touching_components(a);
  EXPECT_EQ(*std::max_element(comp.begin(), comp.end()), 0) << "not connected";
  if (n > 1) {
    EXPECT_GE(min_pair_distance(a), 2.0 * a.monomer_radius * (1.0 - 1e-12)) << "overlap";
  }
  // every monomer touches another at 2a to rounding (no contact is "almost")
  for (std::size_t i = 0; i < a.size() && n > 1; ++i) {
    double m = INFINITY;
    for (std::size_t j = 0; j < a.size(); ++j)
      if (j != i) m = std::min(m, sand::norm(a.positions[i] - a.positions[j]));
    EXPECT_NEAR(m / (2.0 * a.monomer_radius), 1.0, 1e-12) << "monomer " << i;
  }
  const sand::Vec3 c = sa::centre_of_mass(a);
  EXPECT_LT(sand::norm(c), 1e-12 * a.monomer_radius * static_cast<double>(n));  // centred on the centre of mass
}

class EveryGenerator : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(EveryGenerator, ConnectedNoOverlapDeterministic) {
  const std::string m = GetParam();
  const std::size_t n = m == "compact" ? 120 : 256;
  const sa::Aggregate a = sa::generate(spec_of(m, n, 11));
  expect_valid(a, n);
  const sa::Aggregate b = sa::generate(spec_of(m, n, 11));
  EXPECT_EQ(a.positions, b.positions) << "same seed, different aggregate";
  const sa::Aggregate c = sa::generate(spec_of(m, n, 12));
  EXPECT_NE(a.positions, c.positions) << "different seeds, same aggregate";
  EXPECT_EQ(a.info.at("generator"), m);
  EXPECT_EQ(a.info.at("seed"), 11);
}

INSTANTIATE_TEST_SUITE_P(Aggregate, EveryGenerator, ::testing::Values("tpca", "pca", "bpca", "bcca", "bam1", "bam2", "compact"));

TEST(Generators, SmallNAndListedMethods) {
  for (const auto& m : sa::generator_methods()) {
    if (m == "compact") continue;  // needs N >= 3
    for (std::size_t n : {1u, 2u, 3u, 5u}) expect_valid(sa::generate(spec_of(m, n, 3)), n);
  }
}

TEST(Tpca, ScalingLawHoldsAfterEveryAddition) {
  // The generator is sequential: the first k monomers are the aggregate after k additions.
  struct Case { double df, kf; };
  for (const Case cs : {Case{1.5, 1.6}, Case{2.0, 1.6}, Case{2.5, 1.6}, Case{1.0, 2.0}, Case{1.8, 1.3}, Case{2.8, 0.9}}) {
    const std::size_t n = 400;
    const sa::Aggregate a = sa::generate(spec_of("tpca", n, 5, cs.df, cs.kf));
    expect_valid(a, n);
    sa::Aggregate part;
    part.monomer_radius = a.monomer_radius;
    double worst = 0;
    for (std::size_t k = 1; k <= n; ++k) {
      part.positions.push_back(a.positions[k - 1]);
      if (k < 3) continue;
      const double rg = sa::radius_of_gyration(part) / a.monomer_radius;
      const double target = std::pow(static_cast<double>(k) / cs.kf, 1.0 / cs.df);
      worst = std::max(worst, std::abs(rg / target - 1.0));
    }
    EXPECT_LT(worst, 1e-10) << "D_f = " << cs.df << ", k_f = " << cs.kf;
  }
}

TEST(Tpca, FilippovConventionLawAndItsN3Infeasibility) {
  // Filippov's convention: R_g^2 = R_g,pm^2 + a^2 obeys the law exactly where it is feasible ...
  sa::GeneratorSpec s = spec_of("tpca", 200, 2, 1.8, 1.0);
  s.rg_convention = "filippov";
  const sa::Aggregate a = sa::generate(s);
  expect_valid(a, 200);
  sa::Aggregate part;
  part.monomer_radius = a.monomer_radius;
  for (std::size_t k = 1; k <= a.size(); ++k) {
    part.positions.push_back(a.positions[k - 1]);
    if (k < 3) continue;
    const double rg = sa::radius_of_gyration(part) / a.monomer_radius;
    EXPECT_NEAR(std::sqrt(rg * rg + 1.0) / std::pow(static_cast<double>(k), 1.0 / 1.8), 1.0, 1e-10) << k;
  }
  // ... and cannot make N = 3 with k_f = 1.6, D_f = 2.5 (the dimer's R_g,F = sqrt(2) a exceeds the
  // target (3/1.6)^(1/2.5) a = 1.286 a), while the point-mass convention can.
  sa::GeneratorSpec f = spec_of("tpca", 100, 1, 2.5, 1.6);
  f.rg_convention = "filippov";
  try {
    (void)sa::generate(f);
    ADD_FAILURE() << "filippov k_f=1.6 D_f=2.5 should be infeasible";
  } catch (const sand::Error& e) {
    EXPECT_NE(std::string(e.what()).find("monomer 3 cannot be placed"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW((void)sa::generate(spec_of("tpca", 100, 1, 2.5, 1.6)));
}

TEST(Tpca, GivesUpWithAClearMessage) {
  // D_f = 1, k_f = 1.6 asks for R_g = N/1.6 a, more than a straight chain's N/sqrt(3) a.
  try {
    (void)sa::generate(spec_of("tpca", 50, 1, 1.0, 1.6));
    ADD_FAILURE() << "expected an error";
  } catch (const sand::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("gave up after"), std::string::npos) << msg;
    EXPECT_NE(msg.find("D_f = 1"), std::string::npos) << msg;
  }
  EXPECT_THROW((void)sa::generate(spec_of("tpca", 10, 1, 3.5, 1.6)), sand::Error);
  EXPECT_THROW((void)sa::generate(spec_of("tpca", 10, 1, 2.0, -1.0)), sand::Error);
  EXPECT_THROW((void)sa::generate(spec_of("nonsense", 10)), sand::Error);
  EXPECT_THROW((void)sa::generate(spec_of("pca", 0)), sand::Error);
}

TEST(Generators, TreeGeneratorsHaveCoordinationTwoNMinusOneOverN) {
  for (const std::string m : {"tpca", "pca", "bcca"}) {
    for (const std::size_t n : {37u, 256u, 1000u}) {
      const sa::Aggregate a = sa::generate(spec_of(m, n, 21));
      EXPECT_EQ(sa::count_contacts(a), n - 1) << m << " N = " << n;
      EXPECT_DOUBLE_EQ(sa::measure(a, {.orientations = 4}).coordination, 2.0 * static_cast<double>(n - 1) / static_cast<double>(n));
    }
  }
}

TEST(Generators, MigrationsAddOneAndTwoContactsPerArrival) {
  // BAM1 arrivals make 2 contacts, BAM2 arrivals 3, except where no position exists (recorded in
  // arrivals_by_contacts); the total contact count must equal what the arrivals made.
  for (const int k : {1, 2}) {
    const std::size_t n = 500;
    const sa::Aggregate a = sa::generate(spec_of(k == 1 ? "bam1" : "bam2", n, 4));
    const auto made = a.info.at("arrivals_by_contacts").get<std::vector<std::size_t>>();
    ASSERT_EQ(made.size(), 3u);
    EXPECT_EQ(made[0] + made[1] + made[2], n - 1);
    EXPECT_EQ(sa::count_contacts(a), made[0] + 2 * made[1] + 3 * made[2]);
    EXPECT_GT(static_cast<double>(made[k]), 0.9 * static_cast<double>(n)) << "most arrivals should migrate fully";
    if (k == 1) {
      EXPECT_EQ(made[2], 0u);
    }
  }
}

TEST(Generators, BallisticFastSearchPicksWhatTheBruteForceLoopsPick) {
  // pca/bam1/bam2 find each trajectory's first hit by walking grid cells along it, and R_max from
  // a list of the outermost monomers; brute_force = true runs the O(N) loops of the original
  // code. They must agree to the bit (seeded aggregates must not change): the same monomer at
  // the same t, the same R_max, so the same positions, trajectory count and random numbers used.
  // One different choice anywhere would move every later monomer.
  struct Case {
    int migrations;
    std::size_t n;
    std::uint64_t seed;
  };
  std::vector<Case> cases;
  for (const int m : {0, 1, 2})
    for (const std::uint64_t seed : {1u, 7u, 42u, 1234567u})
      for (const std::size_t n : {1u, 2u, 3u, 17u, 300u, 2000u}) cases.push_back({m, n, seed});
  cases.push_back({0, 5000, 3});
  cases.push_back({2, 4000, 9});
  for (const Case& k : cases) {
    SCOPED_TRACE("migrations " + std::to_string(k.migrations) + ", N " + std::to_string(k.n) + ", seed " + std::to_string(k.seed));
    sand::Rng r_fast(k.seed), r_ref(k.seed);
    nlohmann::json i_fast = nlohmann::json::object(), i_ref = nlohmann::json::object();
    const std::vector<sand::Vec3> fast = sa::detail::ballistic_pca(k.n, k.migrations, r_fast, i_fast);
    const std::vector<sand::Vec3> ref = sa::detail::ballistic_pca(k.n, k.migrations, r_ref, i_ref, true);
    ASSERT_EQ(fast.size(), ref.size());
    std::size_t first_diff = fast.size();
    for (std::size_t i = 0; i < fast.size() && first_diff == fast.size(); ++i)
      if (!(fast[i] == ref[i])) first_diff = i;  // exact, not approximate
    EXPECT_EQ(first_diff, fast.size()) << "first monomer placed differently";
    EXPECT_EQ(i_fast, i_ref);                        // trajectories, arrivals by contacts
    EXPECT_EQ(r_fast.uniform(), r_ref.uniform());    // the same random numbers drawn
  }
}

TEST(Generators, CompactHitsTheTargetPhi) {
  sa::GeneratorSpec s = spec_of("compact", 300, 3);
  s.target_phi = 0.25;
  const sa::Aggregate a = sa::generate(s);
  const double phi = sa::measure(a, {.orientations = 64}).phi_sigma;
  EXPECT_DOUBLE_EQ(phi, a.info.at("phi_sigma_exact_64").get<double>());
  EXPECT_NEAR(phi, 0.25, 0.05 * 0.25);
  EXPECT_GT(a.info.at("df").get<double>(), 1.5);
  s.target_phi = 0.9;  // beyond any tunable PCA aggregate of 300 monomers
  EXPECT_THROW((void)sa::generate(s), sand::Error);
}
