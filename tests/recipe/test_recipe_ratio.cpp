// The mass-ratio branch of the recipe (issue 26): tables over (mass ratio, energy, phi) read
// between their nodes in log(m_small/m_large), the seed's rule outside them or on request.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "sand/core/error.hpp"
#include "sand/recipe/recipe.hpp"

namespace sr = sand::recipe;

namespace {

const std::string kDir = std::string(SAND_SOURCE_DIR) + "/data/recipe";

/// f(r, E, phi) = a + b log10(r) + c log10(E) + d phi on r in {1/64, 1/8, 1}, E/(N_mu E_br) in
/// {1e-4 .. 1e4}, phi in {0.05, 0.5}: multilinear interpolation reproduces it inside.
sr::Table ratio_table(const std::string& quantity, double a, double b, double c, double d) {
  sr::Table t;
  t.quantity = quantity;
  sr::Axis r;
  r.name = "mass_ratio";
  r.scale = sr::AxisScale::log;
  r.values = {1.0 / 64, 1.0 / 8, 1.0};
  t.outer = {r};
  t.rows = {.name = "E_over_Nmu_Ebr", .scale = sr::AxisScale::log, .values = {1e-4, 1e-2, 1.0, 1e2, 1e4}};
  t.cols = {.name = "phi_ini", .values = {0.05, 0.5}};
  for (double rv : r.values)
    for (double e : t.rows.values)
      for (double p : t.cols.values) t.values.push_back(a + b * std::log10(rv) + c * std::log10(e) + d * p);
  return t;
}

sr::RatioTables ratio_tables() {
  sr::RatioTables rt;
  rt.table[sr::index(sr::Quantity::q)] = ratio_table("q", -0.5, 0.1, -0.05, 0.2);
  rt.table[sr::index(sr::Quantity::M_r)] = ratio_table("M_r", 0.3, -0.05, 0.02, 0.0);
  rt.table[sr::index(sr::Quantity::M_G)] = ratio_table("M_G", 0.6, 0.1, -0.01, 0.1);
  rt.table[sr::index(sr::Quantity::sigma_G)] = ratio_table("sigma_G", 0.1, 0.0, 0.0, 0.05);
  rt.table[sr::index(sr::Quantity::phi_ratio)] = ratio_table("phi_ratio", 1.0, 0.02, 0.01, -0.1);
  rt.table[sr::index(sr::Quantity::transferred_mass)] = ratio_table("transferred_mass", 0.2, -0.1, 0.0, 0.0);
  return rt;
}

sr::Recipe recipe_with_ratio_tables(sr::BranchRule rule = sr::BranchRule::automatic) {
  sr::Recipe r(sand::Material{}, kDir, rule);
  r.set_ratio_tables(ratio_tables());
  return r;
}

/// A collision of m_small = ratio x m_large at the energy E/(N_mu E_br) = x (cgs masses).
sr::Collision at(const sr::Recipe& r, double ratio, double x, double phi) {
  const double m_large = 1000 * r.scales().m0, m_small = ratio * m_large;
  // E/(N_mu E_br) = (1/2 mu v^2) / (N_mu E_br) = m0 v^2 / (2 E_br)
  const double v = std::sqrt(2 * x * r.scales().E_br / r.scales().m0);
  return {m_small, m_large, phi, phi, v};
}

TEST(RecipeMassRatio, BetweenGridRatiosTheTablesAreReadInLogRatio) {
  const sr::Recipe r = recipe_with_ratio_tables();
  ASSERT_TRUE(r.ratio_tables().usable());
  EXPECT_DOUBLE_EQ(r.ratio_tables().ratio_min, 1.0 / 64);
  const double ratio = 1.0 / 20, x = 31.0, phi = 0.3;  // between the nodes 1/64 and 1/8, 10 and 100
  const sr::Outcome o = r.evaluate(at(r, ratio, x, phi));
  ASSERT_EQ(o.branch, sr::Branch::mass_ratio);
  EXPECT_EQ(sr::branch_name(o.branch), "mass-ratio");
  EXPECT_TRUE(o.in_domain);
  const double lr = std::log10(ratio), le = std::log10(o.energies.E_over_Nmu_Ebr);
  EXPECT_NEAR(o.energies.E_over_Nmu_Ebr, x, 1e-9 * x);
  // M_G and q (registry axis E/(N E_br)) are read between the slices 1/64 and 1/8 along constant
  // E/N: at slice r_i the row is x g(r) / g(r_i), g = r / (1 + r)^2; the tables are linear in
  // log10 of the row, so the value is f(r, x) shifted by the weighted log10(g(r) / g(r_i)).
  auto g = [](double q) { return q / ((1 + q) * (1 + q)); };
  const double w = (std::log(ratio) - std::log(1.0 / 64)) / (std::log(1.0 / 8) - std::log(1.0 / 64));
  const double shift = (1 - w) * std::log10(g(ratio) / g(1.0 / 64)) + w * std::log10(g(ratio) / g(1.0 / 8));
  EXPECT_GT(std::abs(shift), 0.01);  // the line matters here
  EXPECT_NEAR(o.M_G, 0.6 + 0.1 * lr - 0.01 * (le + shift) + 0.1 * phi, 1e-12);
  EXPECT_NEAR(o.q, -0.5 + 0.1 * lr - 0.05 * (le + shift) + 0.2 * phi, 1e-12);
  // transferred_mass (axis E/(N_mu E_br)) along the row itself
  EXPECT_NEAR(o.quantities[sr::index(sr::Quantity::transferred_mass)], 0.2 - 0.1 * lr, 1e-12);
  EXPECT_TRUE(std::isnan(o.quantities[sr::index(sr::Quantity::p_bouncing)]));  // no such table
  // the distribution is built as in the global branch and holds the whole mass
  EXPECT_NEAR(o.distribution.mass_below(2 * o.m_total), o.m_total, 1e-9 * o.m_total);
  EXPECT_NEAR(o.distribution.g_mean, o.M_G * o.m_total, 1e-9 * o.m_total);
}

TEST(RecipeMassRatio, AQuantityThatDependsOnItsOwnScalingAloneIsReproducedBetweenTheRatios) {
  // M_G = 0.5 + 0.1 log10(E/(N E_br)) and ejected_mass = 2 + log10(E/(N_mu E_br)), tabulated on
  // E/(N_mu E_br): read along their own lines, both come back exactly at any ratio; read at fixed
  // E/(N_mu E_br) (the plain multilinear look-up), M_G would be off by 0.1 log10 of g's change.
  sr::RatioTables rt = ratio_tables();
  sr::Table mg = *rt.table[sr::index(sr::Quantity::M_G)], ej = mg;
  ej.quantity = "ejected_mass";
  std::size_t n = 0;
  for (double rv : mg.outer[0].values)
    for (double e : mg.rows.values)
      for (std::size_t c = 0; c < mg.cols.values.size(); ++c, ++n) {
        const double e_over_n = e * rv / ((1 + rv) * (1 + rv));
        mg.values[n] = 0.5 + 0.1 * std::log10(e_over_n);
        ej.values[n] = 2.0 + std::log10(e);
      }
  rt.table[sr::index(sr::Quantity::M_G)] = mg;
  rt.table[sr::index(sr::Quantity::ejected_mass)] = ej;
  sr::Recipe r(sand::Material{}, kDir);
  r.set_ratio_tables(rt);
  for (const double ratio : {1.0 / 40, 1.0 / 20, 0.3, 0.7}) {
    const sr::Outcome o = r.evaluate(at(r, ratio, 31.0, 0.3));
    ASSERT_EQ(o.branch, sr::Branch::mass_ratio);
    EXPECT_NEAR(o.M_G, 0.5 + 0.1 * std::log10(o.energies.E_over_N_Ebr), 1e-12) << ratio;
    EXPECT_NEAR(o.quantities[sr::index(sr::Quantity::ejected_mass)], 2.0 + std::log10(o.energies.E_over_Nmu_Ebr), 1e-12)
        << ratio;
  }
}

TEST(RecipeMassRatio, TheSeedsRuleOutsideTheTablesAndOnRequest) {
  const sr::Recipe r = recipe_with_ratio_tables();
  // below the smallest tabulated ratio (1/64): the seed's local branch
  const sr::Outcome small = r.evaluate(at(r, 1e-3, 30.0, 0.3));
  EXPECT_EQ(small.branch, sr::Branch::local);
  // hit-and-stick stays first
  const sr::Outcome slow = r.evaluate(at(r, 0.5, 1e-9, 0.3));
  EXPECT_EQ(slow.branch, sr::Branch::hit_and_stick);
  // --branch seed: the seed's global branch at a ratio the tables cover
  const sr::Recipe seed = recipe_with_ratio_tables(sr::BranchRule::seed);
  const sr::Outcome g = seed.evaluate(at(seed, 0.5, 31.0, 0.3));
  EXPECT_EQ(g.branch, sr::Branch::global);
  EXPECT_EQ(r.evaluate(at(r, 0.5, 31.0, 0.3)).branch, sr::Branch::mass_ratio);
  // the seed's branches fill the registry array with their five quantities
  EXPECT_EQ(g.quantities[sr::index(sr::Quantity::M_G)], g.M_G);
  EXPECT_TRUE(std::isnan(g.quantities[sr::index(sr::Quantity::transferred_mass)]));
  // an energy beyond the table clamps and says so
  EXPECT_FALSE(r.evaluate(at(r, 0.5, 1e6, 0.3)).in_domain);
  EXPECT_THROW((void)sr::parse_branch_rule("global"), sand::Error);
}

TEST(RecipeMassRatio, IncompleteOrMalformedTablesAreNotUsed) {
  sr::RatioTables rt = ratio_tables();
  rt.table[sr::index(sr::Quantity::sigma_G)].reset();
  sr::Recipe r(sand::Material{}, kDir);
  r.set_ratio_tables(rt);
  EXPECT_FALSE(r.ratio_tables().usable());
  EXPECT_EQ(r.evaluate(at(r, 0.5, 31.0, 0.3)).branch, sr::Branch::global);
  sr::RatioTables bad = ratio_tables();
  bad.table[sr::index(sr::Quantity::q)]->outer[0].name = "velocity";
  EXPECT_THROW(r.set_ratio_tables(bad), sand::Error);
  // the shipped folder has no mass-ratio tables yet: the recipe is the seed's
  EXPECT_FALSE(sr::Recipe(sand::Material{}, kDir).ratio_tables().usable() &&
               !std::filesystem::exists(kDir + "/mass-ratio"));
}

TEST(RecipeMassRatio, TablesLoadFromTheMassRatioFolder) {
  const auto dir = std::filesystem::temp_directory_path() / ("sand-ratio-tables-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "mass-ratio");
  for (const auto& e : std::filesystem::directory_iterator(kDir))
    if (e.path().extension() == ".csv") std::filesystem::copy_file(e.path(), dir / e.path().filename());
  const sr::RatioTables rt = ratio_tables();
  for (std::size_t k = 0; k < sr::kQuantityCount; ++k)
    if (rt.table[k]) sr::write_table((dir / "mass-ratio" / (std::string(sr::kQuantities[k].name) + ".csv")).string(), *rt.table[k]);
  const sr::Recipe r(sand::Material{}, dir.string());
  ASSERT_TRUE(r.ratio_tables().usable());
  const sr::Recipe ref = recipe_with_ratio_tables();
  const sr::Outcome a = r.evaluate(at(r, 0.2, 5.0, 0.2)), b = ref.evaluate(at(ref, 0.2, 5.0, 0.2));
  EXPECT_EQ(a.branch, sr::Branch::mass_ratio);
  EXPECT_EQ(a.M_G, b.M_G);
  EXPECT_EQ(a.q, b.q);
  std::filesystem::remove_all(dir);
}

}  // namespace
