// The recipe: selection, per-branch outcome, distribution, sampling and kernel.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <string>

#include "sand/core/error.hpp"
#include "sand/core/rng.hpp"
#include "sand/recipe/recipe.hpp"

namespace sr = sand::recipe;

namespace {

const std::string kDir = std::string(SAND_SOURCE_DIR) + "/data/recipe";

const sr::Recipe& seed_recipe() {
  static const sr::Recipe r(sand::Material{}, kDir, sr::BranchRule::seed);  // the seed's rule: data/recipe also holds mass-ratio/
  return r;
}

/// A table whose nodes hold a + b log10(E) + c phi: bilinear interpolation reproduces it exactly
/// everywhere inside, so hand values are expressions.
sr::Table linear_table(const std::string& quantity, const std::string& axis, double a, double b, double c) {
  sr::Table t;
  t.quantity = quantity;
  t.rows = {.name = axis, .scale = sr::AxisScale::log, .values = {1e-8, 1e-4, 1.0, 1e4, 1e8}};
  t.cols = {.name = "phi_ini", .values = {0.01, 0.3, 1.0}};
  for (double e : t.rows.values)
    for (double p : t.cols.values) t.values.push_back(a + b * std::log10(e) + c * p);
  return t;
}

sr::TableSet linear_tables() {
  sr::TableSet s;
  s.global_q = linear_table("q", "E_over_N_Ebr", -0.5, -0.1, 0.2);
  s.global_M_r = linear_table("M_r", "E_over_N_Ebr", 0.5, 0.05, 0.0);
  s.global_M_G = linear_table("M_G", "E_over_N_Ebr", 0.5, -0.01, 0.1);
  s.global_sigma_G = linear_table("sigma_G", "E_over_N_Ebr", 0.1, 0.0, 0.05);
  s.global_phi_ratio = linear_table("phi_ratio", "E_over_N_Eroll", 1.0, 0.02, -0.1);
  s.local_ejected_mass = linear_table("ejected_mass", "E_over_Nmu_Ebr", 3.0, 1.0, 2.0);
  s.local_phi_ratio = linear_table("phi_ratio", "E_over_N_Eroll", 1.0, 0.01, 0.0);
  return s;
}

const sr::Recipe& linear_recipe() {
  static const sr::Recipe r(sand::Material{}, linear_tables());
  return r;
}

double m0() { return seed_recipe().scales().m0; }

std::string error_of(const sr::Collision& c) {
  try {
    (void)seed_recipe().evaluate(c);
  } catch (const sand::Error& e) {
    return e.what();
  }
  return "";
}

std::int64_t total_monomers(const std::vector<sr::Fragment>& f) {
  std::int64_t n = 0;
  for (const auto& x : f) n += x.monomers;
  return n;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// selection (seed Fig. algorithm-globloc)

TEST(RecipeSelection, HitAndStickBelowFiveRollingEnergies) {
  const sr::Recipe& r = seed_recipe();
  const double m = 1000 * m0();
  // E = (m/2) v^2 / 2 = 5 E_roll  <=>  v = sqrt(20 E_roll / m)
  const double v5 = std::sqrt(20.0 * r.scales().E_roll / m);
  EXPECT_EQ(r.evaluate({m, m, 0.155, 0.155, v5 * (1 - 1e-9)}).branch, sr::Branch::hit_and_stick);
  EXPECT_EQ(r.evaluate({m, m, 0.155, 0.155, v5 * (1 + 1e-9)}).branch, sr::Branch::global);
  EXPECT_EQ(r.evaluate({m, m, 0.155, 0.155, 0.0}).branch, sr::Branch::hit_and_stick);
}

TEST(RecipeSelection, GlobalWhenMassRatioAboveOneTenth) {
  const sr::Recipe& r = seed_recipe();
  const double big = 1000 * m0();
  const double v = 300.0;  // well above the hit-and-stick limit for both ratios
  EXPECT_EQ(r.evaluate({0.1001 * big, big, 0.13, 0.13, v}).branch, sr::Branch::global);
  EXPECT_EQ(r.evaluate({big, 0.1001 * big, 0.13, 0.13, v}).branch, sr::Branch::global);  // order does not matter
  EXPECT_EQ(r.evaluate({0.0999 * big, big, 0.13, 0.13, v}).branch, sr::Branch::local);
  EXPECT_EQ(r.evaluate({0.1 * big, big, 0.13, 0.13, v}).branch, sr::Branch::local);  // "> 0.1" is strict
}

TEST(RecipeSelection, GlobalWhenEnergyAboveFiveNBreakingEnergies) {
  const sr::Recipe& r = seed_recipe();
  const double m1 = 10 * m0(), m2 = 1000 * m0();
  const double mu = m1 * m2 / (m1 + m2), N = 1010.0;
  // E = mu v^2 / 2 = 5 N E_br
  const double v = std::sqrt(2.0 * 5.0 * N * r.scales().E_br / mu);
  EXPECT_EQ(r.evaluate({m1, m2, 0.09, 0.09, v * (1 - 1e-9)}).branch, sr::Branch::local);
  EXPECT_EQ(r.evaluate({m1, m2, 0.09, 0.09, v * (1 + 1e-9)}).branch, sr::Branch::global);
}

TEST(RecipeSelection, MassWeightedFillingFactor) {
  const sr::Recipe& r = linear_recipe();
  const sr::Outcome o = r.evaluate({1000 * m0(), 500 * m0(), 0.1, 0.2, 200.0});
  EXPECT_DOUBLE_EQ(o.phi_mean, (0.1 * 1000 + 0.2 * 500) / 1500.0);
  EXPECT_DOUBLE_EQ(o.mass_ratio, 0.5);
}

// ---------------------------------------------------------------------------------------------
// outcomes on hand-computable tables

TEST(RecipeOutcome, GlobalReadsEachTableOnItsOwnAxis) {
  const sr::Recipe& r = linear_recipe();
  const sr::Collision c{800 * m0(), 1200 * m0(), 0.15, 0.25, 250.0};
  const sr::Outcome o = r.evaluate(c);
  ASSERT_EQ(o.branch, sr::Branch::global);
  const double M = c.m1 + c.m2, mu = c.m1 * c.m2 / M, E = 0.5 * mu * c.v * c.v, N = M / m0();
  const double xb = std::log10(E / (N * r.scales().E_br)), xr = std::log10(E / (N * r.scales().E_roll));
  const double phi = (0.15 * 800 + 0.25 * 1200) / 2000.0;
  EXPECT_NEAR(o.energies.E, E, 1e-12 * E);
  EXPECT_NEAR(o.q, -0.5 - 0.1 * xb + 0.2 * phi, 1e-12);
  EXPECT_NEAR(o.M_r, 0.5 + 0.05 * xb, 1e-12);
  EXPECT_NEAR(o.M_G, 0.5 - 0.01 * xb + 0.1 * phi, 1e-12);
  EXPECT_NEAR(o.sigma_G, 0.1 + 0.05 * phi, 1e-12);
  EXPECT_NEAR(o.phi_ratio, 1.0 + 0.02 * xr - 0.1 * phi, 1e-12);
  EXPECT_NEAR(o.phi_large, phi * o.phi_ratio, 1e-12);
  EXPECT_NEAR(o.ejected_mass, M * o.M_r / (1 + o.M_r), 1e-12 * M);
  EXPECT_TRUE(o.in_domain);
  const sr::Distribution& d = o.distribution;
  EXPECT_DOUBLE_EQ(d.pl_lo, m0());
  EXPECT_DOUBLE_EQ(d.pl_hi, M / 4);
  EXPECT_DOUBLE_EQ(d.g_hi, M);
  EXPECT_NEAR(d.g_mean, o.M_G * M, 1e-12 * M);
  EXPECT_NEAR(d.g_sigma, o.sigma_G * M, 1e-12 * M);
  EXPECT_NEAR(d.pl_mass / d.g_mass, o.M_r, 1e-12);
}

TEST(RecipeOutcome, LocalEjectsFromTheTarget) {
  const sr::Recipe& r = linear_recipe();
  const sr::Collision c{5 * m0(), 5000 * m0(), 0.3, 0.12, 300.0};
  const sr::Outcome o = r.evaluate(c);
  ASSERT_EQ(o.branch, sr::Branch::local);
  const double M = c.m1 + c.m2, N = M / m0(), Nmu = 5.0 * 5000.0 / 5005.0;
  const double E = 0.5 * (c.m1 * c.m2 / M) * c.v * c.v;
  const double xm = std::log10(E / (Nmu * r.scales().E_br)), xr = std::log10(E / (N * r.scales().E_roll));
  const double phi = (0.3 * 5 + 0.12 * 5000) / 5005.0;
  EXPECT_NEAR(o.ejected_over_projectile, 3.0 + xm + 2.0 * phi, 1e-12);
  EXPECT_NEAR(o.ejected_mass, o.ejected_over_projectile * c.m1, 1e-12 * c.m1);
  EXPECT_NEAR(o.phi_ratio, 1.0 + 0.01 * xr, 1e-12);
  EXPECT_NEAR(o.phi_large, 0.12 * o.phi_ratio, 1e-12);  // the target's own phi changes
  EXPECT_NEAR(o.q, -0.5 - 0.1 * xm + 0.2 * phi, 1e-12);  // ejecta slope: global q at E/(N_mu E_br)
  EXPECT_NEAR(o.M_G, (M - o.ejected_mass) / M, 1e-12);
  ASSERT_EQ(o.distribution.n_lumps, 1);
  EXPECT_NEAR(o.distribution.lump_mass[0] + o.distribution.pl_mass, M, 1e-12 * M);
  EXPECT_DOUBLE_EQ(o.distribution.pl_hi, std::min(o.ejected_mass, M / 4));
}

// Okuzumi et al. 2009 void-volume rule (used by Okuzumi et al. 2012 for hit-and-stick):
// V_1+2 = V_1 + V_2 + min(0.99 - 1.03 ln(2 / (1 + V_1/V_2)), 6.94) V_2. Values by hand.
TEST(RecipeHitAndStick, VoidVolumeRuleAtSeveralVolumeRatios) {
  // equal: void 0.99 V_2 -> 2.99 V (the old 2^(3/2) rule gave 2.828)
  EXPECT_NEAR(sr::hit_and_stick_volume(1.0, 1.0), 2.99, 1e-12);
  // V_1/V_2 = 10: void = 0.99 + 1.03 ln 5.5 = 2.745890535 V_2 (old rule: 11.537)
  EXPECT_NEAR(sr::hit_and_stick_volume(10.0, 1.0), 13.745890535005579, 1e-12);
  // V_1/V_2 = 100: void = 0.99 + 1.03 ln 50.5 = 5.029632536 V_2 (old rule: 101.50)
  EXPECT_NEAR(sr::hit_and_stick_volume(100.0, 1.0), 106.02963253636976, 1e-10);
  // the BPCA cap 6.94 V_2 sets in at V_1/V_2 ~ 644.3: 644 is just below it, 645 and 1e4 on it
  EXPECT_NEAR(sr::hit_and_stick_volume(644.0, 1.0), 651.939386230323, 1e-9);
  EXPECT_NEAR(sr::hit_and_stick_volume(645.0, 1.0), 652.94, 1e-9);
  EXPECT_NEAR(sr::hit_and_stick_volume(1e4, 1.0), 10007.94, 1e-8);
  // homogeneous of degree 1 and symmetric in its arguments
  EXPECT_NEAR(sr::hit_and_stick_volume(30.0, 3.0), 3.0 * sr::hit_and_stick_volume(10.0, 1.0), 1e-12);
  EXPECT_DOUBLE_EQ(sr::hit_and_stick_volume(1.0, 10.0), sr::hit_and_stick_volume(10.0, 1.0));
}

TEST(RecipeOutcome, HitAndStickMergesWithTheOkuzumiVolumeRule) {
  const sr::Recipe& r = seed_recipe();
  // equal aggregates: V = 2.99 V_1, so phi = 2 N1 / (2.99 N1 / phi1) = 0.4 / 2.99
  const sr::Outcome eq = r.evaluate({1000 * m0(), 1000 * m0(), 0.2, 0.2, 1.0});
  ASSERT_EQ(eq.branch, sr::Branch::hit_and_stick);
  EXPECT_NEAR(eq.phi_large, 0.13377926421404682, 1e-12);
  ASSERT_EQ(eq.distribution.n_lumps, 1);
  EXPECT_DOUBLE_EQ(eq.distribution.lump_mass[0], 2000 * m0());
  EXPECT_EQ(eq.ejected_mass, 0.0);
  // unequal, V_1 = 1000/0.1 = 1e4 (the lighter but larger one is V_1), V_2 = 100/1 = 100:
  // V = 1e4 + 100 + 5.029632536 x 100, phi = 1100 / 10602.963 (old rule: 0.10837)
  const sr::Outcome un = r.evaluate({100 * m0(), 1000 * m0(), 1.0, 0.1, 1.0});
  ASSERT_EQ(un.branch, sr::Branch::hit_and_stick);
  EXPECT_NEAR(un.phi_large, 0.10374458287617695, 1e-12);
  // a monomer onto 1e5 monomers at phi 0.1 adds 7.94 V0 (BPCA cap): phi = 100001 / (1e6 + 7.94)
  const sr::Outcome mono = r.evaluate({m0(), 1e5 * m0(), 1.0, 0.1, 0.0});
  ASSERT_EQ(mono.branch, sr::Branch::hit_and_stick);
  EXPECT_NEAR(mono.phi_large, 0.10000020599836437, 1e-12);
}

TEST(RecipeOutcome, SeedTablesNearTheirNodes) {
  const sr::Recipe& r = seed_recipe();
  const double m = 1000 * m0();
  // equal aggregates at 2 m/s: E/(N E_br) = 0.9154 (node 0.915), E/(N E_roll) = 1.3496 (node 1.35)
  const sr::Outcome o = r.evaluate({m, m, 0.155, 0.155, 200.0});
  ASSERT_EQ(o.branch, sr::Branch::global);
  EXPECT_TRUE(o.in_domain);
  EXPECT_NEAR(o.q, -0.28, 0.002);
  EXPECT_NEAR(o.M_r, 0.267, 0.002);
  EXPECT_NEAR(o.M_G, 0.436, 0.001);
  EXPECT_NEAR(o.sigma_G, 0.107, 0.001);
  EXPECT_NEAR(o.phi_ratio, 1.053, 0.001);
  // monomer onto 1000 at 4 m/s, phi 0.09: E/(N_mu E_br) = 14.646 (node 14.6)
  const sr::Outcome l = r.evaluate({m0(), m, 0.09, 0.09, 400.0});
  ASSERT_EQ(l.branch, sr::Branch::local);
  EXPECT_TRUE(l.in_domain);
  EXPECT_NEAR(l.ejected_over_projectile, 109.3, 0.2);
  EXPECT_NEAR(l.phi_ratio, 1.05293, 0.0005);
  // the seed's lowest global energy (0.05 m/s) is hit-and-stick by the selection rule
  EXPECT_EQ(r.evaluate({m, m, 0.155, 0.155, 5.0}).branch, sr::Branch::hit_and_stick);
}

TEST(RecipeOutcome, OutOfDomainIsFlagged) {
  const sr::Recipe& r = seed_recipe();
  const double m = 1000 * m0();
  EXPECT_FALSE(r.evaluate({m, m, 0.155, 0.155, 5000.0}).in_domain);  // 50 m/s: above 14.6 N E_br
  EXPECT_FALSE(r.evaluate({m, m, 0.5, 0.5, 200.0}).in_domain);      // phi above 0.251
  const sr::Outcome inside = r.evaluate({m, m, 0.251, 0.251, 800.0});  // the table corner (8 m/s, 0.251)
  EXPECT_TRUE(inside.in_domain);
  EXPECT_NEAR(inside.q, -0.93, 0.002);
}

// ---------------------------------------------------------------------------------------------
// the distribution

TEST(RecipeDistribution, MassIsConservedOnAnyGrid) {
  const sr::Recipe& r = seed_recipe();
  for (double v : {150.0, 300.0, 800.0, 3000.0}) {
    for (double ratio : {1.0, 0.3, 0.001}) {
      const sr::Collision c{ratio * 1e4 * m0(), 1e4 * m0(), 0.13, 0.13, v};
      const sr::Outcome o = r.evaluate(c);
      const sr::Distribution& d = o.distribution;
      const double M = c.m1 + c.m2;
      EXPECT_NEAR(d.mass_below(2 * M), M, 1e-12 * M);
      EXPECT_EQ(d.mass_below(0.5 * m0()), 0.0);
      std::vector<double> centres;
      for (int k = 0; k < 60; ++k) centres.push_back(m0() * std::pow(10.0, 0.1 * k));
      const auto edges = sr::log_grid_edges(centres);
      std::vector<double> bins(centres.size());
      sr::bin_masses(d, edges.data(), edges.size(), bins.data());
      const double sum = std::accumulate(bins.begin(), bins.end(), 0.0);
      EXPECT_NEAR(sum, M, 1e-12 * M) << "v " << v << " ratio " << ratio;
      for (double b : bins) EXPECT_GE(b, -1e-15 * M);
    }
  }
}

TEST(RecipeDistribution, ComponentsHaveTheirMassesSlopeAndMean) {
  const sr::Recipe& r = linear_recipe();
  const sr::Collision c{1e6 * m0(), 1e6 * m0(), 0.3, 0.3, 3000.0};
  const sr::Outcome o = r.evaluate(c);
  ASSERT_EQ(o.branch, sr::Branch::global);
  const sr::Distribution& d = o.distribution;
  const double M = 2e6 * m0();
  // power-law mass below M/4 plus the Gaussian tail below M/4
  EXPECT_NEAR(d.pl_mass + d.g_mass, M, 1e-12 * M);
  EXPECT_NEAR(d.pl_mass, M * o.M_r / (1 + o.M_r), 1e-12 * M);
  // F(m) ~ m^q in the small-fragment range, f(m) ~ m^(q-2)
  const double a = 2 * m0(), b = 20 * m0();  // where the Gaussian tail is negligible
  EXPECT_NEAR(std::log(d.dM_dlnm(b) / d.dM_dlnm(a)) / std::log(b / a), o.q, 1e-6);
  EXPECT_NEAR(std::log(d.number_density(b) / d.number_density(a)) / std::log(b / a), o.q - 2, 1e-6);
  // integrating F over ln m gives the total mass; the Gaussian's mass-weighted mean is M_G M
  double total = 0, g_mass = 0, g_moment = 0;
  const int n = 200000;
  const double l0 = std::log(m0()), l1 = std::log(M);
  for (int k = 0; k < n; ++k) {
    const double lm = l0 + (l1 - l0) * (k + 0.5) / n, m = std::exp(lm), w = (l1 - l0) / n;
    total += d.dM_dlnm(m) * w;
  }
  for (int k = 0; k < n; ++k) {  // the Gaussian alone, in dM/dm
    const double m = d.g_lo + (d.g_hi - d.g_lo) * (k + 0.5) / n, w = (d.g_hi - d.g_lo) / n;
    const double z = (m - d.g_mean) / d.g_sigma, dens = std::exp(-0.5 * z * z);
    g_mass += dens * w;
    g_moment += m * dens * w;
  }
  EXPECT_NEAR(total, M, 1e-4 * M);
  EXPECT_NEAR(g_moment / g_mass / M, o.M_G, 1e-3);
}

TEST(RecipeDistribution, SmallFragmentsHavePhiOfMinusOneThirdPower) {
  const sr::Distribution& d = seed_recipe().evaluate({1e3 * m0(), 1e3 * m0(), 0.13, 0.13, 800.0}).distribution;
  EXPECT_DOUBLE_EQ(d.small_fragment_phi(m0()), 1.0);
  EXPECT_NEAR(d.small_fragment_phi(1000 * m0()), 0.1, 1e-12);
  EXPECT_NEAR(d.small_fragment_phi(8 * m0()), 0.5, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// sampling

TEST(RecipeSampling, ConservesMonomersExactlyInEveryBranch) {
  const sr::Recipe& r = seed_recipe();
  const std::vector<sr::Collision> cases{
      {1000 * m0(), 1000 * m0(), 0.155, 0.155, 1.0},     // hit-and-stick
      {m0(), 1000 * m0(), 0.09, 0.09, 400.0},            // local, monomer projectile
      {37 * m0(), 5000 * m0(), 0.13, 0.13, 800.0},       // local
      {1000 * m0(), 1000 * m0(), 0.155, 0.155, 800.0},   // global, strong fragmentation
      {333 * m0(), 1000 * m0(), 0.251, 0.122, 200.0},    // global, unequal
      {1e5 * m0(), 1e5 * m0(), 0.189, 0.189, 400.0},     // global, large
      {10 * m0(), 1000 * m0(), 0.13, 0.13, 5000.0},      // global by energy
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const sr::Outcome o = r.evaluate(cases[k]);
    const std::int64_t N = std::llround(cases[k].m1 / m0()) + std::llround(cases[k].m2 / m0());
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const auto f = r.sample(o, seed);
      ASSERT_FALSE(f.empty());
      EXPECT_EQ(total_monomers(f), N) << "case " << k << " seed " << seed;
      for (const auto& x : f) {
        EXPECT_GE(x.monomers, 1);
        EXPECT_GT(x.phi, 0.0);
        EXPECT_LE(x.phi, 1.0);
        if (x.component == 0) {
          EXPECT_DOUBLE_EQ(x.phi, std::min(1.0, std::cbrt(1.0 / static_cast<double>(x.monomers))));
        }
      }
    }
  }
}

TEST(RecipeSampling, ReproducibleWithASeed) {
  const sr::Recipe& r = seed_recipe();
  const sr::Outcome o = r.evaluate({1e4 * m0(), 1e4 * m0(), 0.155, 0.155, 800.0});
  const auto a = r.sample(o, 42), b = r.sample(o, 42), c = r.sample(o, 43);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].monomers, b[i].monomers);
    EXPECT_EQ(a[i].phi, b[i].phi);
  }
  bool differ = a.size() != c.size();
  for (std::size_t i = 0; !differ && i < a.size(); ++i) differ = a[i].monomers != c[i].monomers;
  EXPECT_TRUE(differ);
}

TEST(RecipeSampling, ComponentMassesFollowTheRecipe) {
  const sr::Recipe& r = seed_recipe();
  const sr::Outcome o = r.evaluate({1e4 * m0(), 1e4 * m0(), 0.155, 0.155, 800.0});
  const std::int64_t N = 20000;
  const double pl_fraction = o.M_r / (1 + o.M_r);
  double small_mass = 0, small_expected = 0;
  const int samples = 20;
  const double cut = 50.0;  // monomers
  const sr::Distribution& d = o.distribution;
  for (int s = 0; s < samples; ++s) {
    const auto f = r.sample(o, 1000 + s);
    std::int64_t pl = 0;
    for (const auto& x : f) {
      if (x.component == 0) pl += x.monomers;
      if (x.component == 0 && x.monomers <= cut) small_mass += static_cast<double>(x.monomers);
    }
    // the integer split of N between the components is exact to one monomer
    EXPECT_LE(std::abs(static_cast<double>(pl) - pl_fraction * N), 1.0);
  }
  // mass in power-law fragments up to 50 monomers: analytic fraction of dM/dln m ~ m^q on [m0, M/4]
  const double q = o.q, hi = d.pl_hi / m0();
  small_expected = pl_fraction * N * std::expm1(q * std::log((cut + 0.5) / 1.0)) / std::expm1(q * std::log(hi));
  EXPECT_NEAR(small_mass / samples / small_expected, 1.0, 0.1);
}

// ---------------------------------------------------------------------------------------------
// kernel export and input checks

TEST(RecipeKernel, EveryPairHoldsItsMass) {
  const sr::Recipe& r = seed_recipe();
  std::vector<double> centres;
  for (int k = 0; k < 12; ++k) centres.push_back(m0() * std::pow(10.0, 0.5 * k));
  const sr::Kernel K = sr::kernel(r, centres, {0.13}, {300.0});
  ASSERT_EQ(K.mass.size(), 12u * 12u * 12u);
  std::map<int, int> branches;
  for (std::size_t i = 0; i < 12; ++i)
    for (std::size_t j = 0; j < 12; ++j) {
      double sum = 0;
      for (std::size_t k = 0; k < 12; ++k) sum += K.mass[(i * 12 + j) * 12 + k];
      const double M = centres[i] + centres[j];
      EXPECT_NEAR(sum, M, 1e-12 * M);
      branches[K.branch[i * 12 + j]]++;
      if (K.branch[i * 12 + j] == 0) {  // hit-and-stick: everything in the bin holding m_i + m_j
        const auto edges = sr::log_grid_edges(centres);
        std::size_t k = 0;
        while (k + 1 < 12 && edges[k + 1] <= M) ++k;
        EXPECT_DOUBLE_EQ(K.mass[(i * 12 + j) * 12 + k], M);
      }
    }
  EXPECT_GT(branches[0] + branches[1] + branches[2], 0);
  EXPECT_GT(branches[2], 0);
  EXPECT_THROW((void)sr::log_grid_edges({1.0, 1.0}), sand::Error);
  EXPECT_THROW((void)sr::kernel(r, centres, {0.1, 0.2}, {300.0}), sand::Error);
}

TEST(RecipeKernel, BinsBelowAMonomerCollideAsMonomersOnRequest) {
  // DustPy's grid starts at 1e-12 g, below a quartz monomer (2.4e-12 g)
  const sr::Recipe& r = seed_recipe();
  std::vector<double> centres;
  for (int k = 0; k < 8; ++k) centres.push_back(1e-12 * std::pow(10.0, 0.5 * k));
  try {
    (void)sr::kernel(r, centres, {0.13}, {300.0});
    ADD_FAILURE() << "a grid below one monomer must be refused by default";
  } catch (const sand::Error& e) {
    EXPECT_NE(std::string(e.what()).find("--below-monomer monomer"), std::string::npos) << e.what();
  }
  const sr::Kernel K = sr::kernel(r, centres, {0.13}, {300.0}, sr::BelowMonomer::monomer);
  EXPECT_EQ(K.below_monomer_bins, 1u);  // 1e-12 g; 3.2e-12 g is above m0
  // every pair keeps its own mass; the raised pairs are flagged outside the domain
  for (std::size_t i = 0; i < 8; ++i)
    for (std::size_t j = 0; j < 8; ++j) {
      double sum = 0;
      for (std::size_t k = 0; k < 8; ++k) sum += K.mass[(i * 8 + j) * 8 + k];
      EXPECT_NEAR(sum, centres[i] + centres[j], 1e-12 * (centres[i] + centres[j]));
      if (i == 0 || j == 0) {
        EXPECT_EQ(K.in_domain[i * 8 + j], 0);
      }
    }
  // the pairs above a monomer are the plain kernel's
  const std::vector<double> upper(centres.begin() + 1, centres.end());
  const sr::Kernel U = sr::kernel(r, upper, {0.13}, {300.0});
  for (std::size_t i = 1; i < 8; ++i)
    for (std::size_t j = 1; j < 8; ++j) EXPECT_EQ(K.branch[i * 8 + j], U.branch[(i - 1) * 7 + (j - 1)]);
}

TEST(RecipeInput, BadValuesNameTheArgument) {
  const double m = 1000 * m0();
  EXPECT_NE(error_of({-1.0, m, 0.1, 0.1, 100}).find("m1"), std::string::npos);
  EXPECT_NE(error_of({m, NAN, 0.1, 0.1, 100}).find("m2"), std::string::npos);
  EXPECT_NE(error_of({0.5 * m0(), m, 0.1, 0.1, 100}).find("below one monomer mass"), std::string::npos);
  EXPECT_NE(error_of({m, m, 0.0, 0.1, 100}).find("phi1"), std::string::npos);
  EXPECT_NE(error_of({m, m, 0.1, 1.5, 100}).find("phi2"), std::string::npos);
  EXPECT_NE(error_of({m, m, 0.1, 0.1, NAN}).find("v must be"), std::string::npos);
  EXPECT_NE(error_of({m, m, 0.1, 0.1, -3}).find("v must be"), std::string::npos);
  EXPECT_EQ(error_of({m, m, 1.0, 1.0, 100}), "");
}

TEST(RecipeInput, UserTablesMustUseKnownAxes) {
  sr::TableSet s = linear_tables();
  s.global_q.rows.name = "E_over_something";
  EXPECT_THROW(sr::Recipe(sand::Material{}, s), sand::Error);
  EXPECT_THROW((void)sr::load_tables("/nonexistent"), sand::Error);
}

TEST(RecipeSampling, FirstLargeFragmentFollowsTheGaussian) {
  const sr::Recipe& r = seed_recipe();
  const double m = 1000 * m0();
  const sr::Outcome o = r.evaluate({m, m, 0.155, 0.155, 800.0});  // M_G 0.428, sigma_G 0.062
  const double M = 2000.0;
  const double n_big = M - std::round(M * o.M_r / (1 + o.M_r));
  // mean of the Gaussian truncated to [1, n_big] (in monomers): mu - sigma (pdf(b) - pdf(a)) / (cdf(b) - cdf(a))
  const double mu = o.M_G * M, s = o.sigma_G * M;
  const auto pdf = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * std::numbers::pi); };
  const auto cdf = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  const double za = (1 - mu) / s, zb = (n_big - mu) / s;
  const double expected = mu - s * (pdf(zb) - pdf(za)) / (cdf(zb) - cdf(za));
  const int n = 2000;
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    for (const auto& f : r.sample(o, 5000 + k))
      if (f.component == 1) {
        sum += static_cast<double>(f.monomers);
        break;
      }
  }
  EXPECT_NEAR(sum / n, expected, 4 * s / std::sqrt(n));
}
