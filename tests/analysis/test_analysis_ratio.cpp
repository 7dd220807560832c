// The quantities beyond the seed's (recipe/quantities.hpp) on outcomes with known answers, and
// the mass-ratio tables (mass-ratio/<quantity>.csv, three axes) written from a sweep over ratios.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "sand/analysis/analysis.hpp"
#include "sand/analysis/tables.hpp"
#include "sand/recipe/quantities.hpp"
#include "sand/recipe/table.hpp"

namespace {

using namespace sand::analysis;
using nlohmann::json;
namespace sr = sand::recipe;

Collision outcome(double n1, double n2, std::vector<Fragment> frags, const std::string& cls) {
  Collision c;
  c.n1 = n1;
  c.n2 = n2;
  c.phi_ini = 0.2;
  c.fragments = std::move(frags);
  c.classification = cls;
  return c;
}

TEST(Quantities, RegistryNamesAreUniqueAndFound) {
  for (const auto& q : sr::kQuantities) {
    ASSERT_TRUE(sr::find_quantity(q.name).has_value()) << q.name;
    EXPECT_EQ(*sr::find_quantity(q.name), q.id);
    EXPECT_NE(sr::find_axis(q.axis), nullptr) << q.name << " names an unknown axis " << q.axis;
    EXPECT_FALSE(q.description.empty());
  }
  EXPECT_FALSE(sr::find_quantity("nope").has_value());
  EXPECT_EQ(sr::outcome_class("catastrophic-destruction"), sr::Quantity::p_fragmentation);
  EXPECT_EQ(sr::outcome_class("compaction"), sr::Quantity::p_sticking);
  EXPECT_FALSE(sr::outcome_class("").has_value());
}

TEST(Quantities, TransferGrowthAndClassesOfKnownOutcomes) {
  // 25 onto 100. (a) The projectile's remnant (20 of its own + 10 of the target's), the target's
  // (5 + 80), 10 target monomers: erosion. (b) Everything in one: sticking, no transfer.
  const Collision a = outcome(25, 100, {{30, 0.2, 1, 20}, {85, 0.2, 1, 5}, {1, 1, 10, 0}}, "erosion");
  const Collision b = outcome(25, 100, {{125, 0.2, 1, 25}}, "hit-and-stick");
  const Fit fa = fit_weighted({&a}, {1.0}, FitOptions{});
  EXPECT_DOUBLE_EQ(fa.largest_over_target, 0.85);
  EXPECT_DOUBLE_EQ(fa.growth_efficiency, (85.0 - 100.0) / 25.0);
  EXPECT_DOUBLE_EQ(fa.transferred_mass, 10.0 / 25.0);
  EXPECT_DOUBLE_EQ(fa.p_erosion, 1.0);
  EXPECT_DOUBLE_EQ(fa.p_sticking, 0.0);
  const Fit fab = fit_weighted({&a, &b}, {0.25, 0.75}, FitOptions{});
  EXPECT_DOUBLE_EQ(fab.transferred_mass, 0.25 * 0.4);
  EXPECT_DOUBLE_EQ(fab.growth_efficiency, 0.25 * -0.6 + 0.75 * 1.0);
  EXPECT_DOUBLE_EQ(fab.p_sticking, 0.75);
  EXPECT_DOUBLE_EQ(fab.p_erosion + fab.p_sticking + fab.p_bouncing + fab.p_fragmentation + fab.p_miss, 1.0);
  EXPECT_DOUBLE_EQ(fit_value(fab, sr::Quantity::p_sticking), 0.75);
  EXPECT_DOUBLE_EQ(fit_quantity(fab, "largest_over_target"), 0.25 * 0.85 + 0.75 * 1.25);
  // A record without the origin of its monomers or without a class: NaN, not a guess.
  Collision c = a;
  c.fragments[0].from_projectile = NAN;
  c.classification.clear();
  const Fit fc = fit_weighted({&c}, {1.0}, FitOptions{});
  EXPECT_TRUE(std::isnan(fc.transferred_mass));
  EXPECT_TRUE(std::isnan(fc.p_erosion));
  EXPECT_DOUBLE_EQ(fc.largest_over_target, 0.85);
}

json record(int id, double ratio, double v, double b, const std::string& cls, double phi, int largest_of_100) {
  const int n1 = static_cast<int>(std::lround(100 * ratio)), n2 = 100;
  json f = json::array();
  f.push_back({{"n", largest_of_100}, {"phi_sigma", 0.2}, {"from_projectile", std::min(n1, largest_of_100)}});
  for (int k = 0; k < n1 + n2 - largest_of_100; ++k) f.push_back({{"n", 1}, {"phi_sigma", 1.0}, {"from_projectile", 0}});
  return {{"task",
           {{"id", std::to_string(id)}, {"class", cls}, {"phi", phi}, {"mass_ratio", ratio}, {"velocity", v}, {"b_frac", b},
            {"orientation", 0}, {"m0", 2.4e-12}, {"E_br", 1.31e-8}, {"E_roll", 8.88e-9}}},
          {"N1", n1},
          {"N2", n2},
          {"classification", largest_of_100 >= n1 + n2 ? "hit-and-stick" : "erosion"},
          {"projectile_phi_sigma", 0.2},
          {"target_phi_sigma", 0.2},
          {"fragments", f}};
}

TEST(Analyse, MassRatioTablesHaveThreeAxesAndThePointsValues) {
  std::vector<json> rs;
  int id = 0;
  for (const auto& [cls, phi] : {std::pair{"fluffy", 0.155}, std::pair{"compact", 0.251}})
    for (double ratio : {0.01, 0.1, 1.0})
      for (double v : {100.0, 400.0})
        for (double b : {0.0, 0.5}) rs.push_back(record(id++, ratio, v, b, cls, phi, v < 200 ? 100 : 90 - (b > 0 ? 5 : 0)));
  const Analysis a = analyse(rs, FitOptions{});
  ASSERT_EQ(a.averaged.size(), 12u);
  const auto dir = (std::filesystem::temp_directory_path() / ("sand-ratio3-" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(dir);
  (void)write_tables(a, dir, {{"study", "t"}});
  const sr::Table t = sr::read_table(dir + "/mass-ratio/largest_over_target.csv");
  ASSERT_EQ(t.outer.size(), 1u);
  EXPECT_EQ(t.outer[0].name, "mass_ratio");
  EXPECT_EQ(t.outer[0].values, (std::vector<double>{0.01, 0.1, 1.0}));
  EXPECT_EQ(t.rows.name, "E_over_Nmu_Ebr");
  ASSERT_EQ(t.n_rows(), 2u);
  // E / (N_mu E_br) = m0 v^2 / (2 E_br) at every ratio
  EXPECT_NEAR(t.rows.values[0], 2.4e-12 * 1e4 / (2 * 1.31e-8), 1e-12 * t.rows.values[0]);
  EXPECT_EQ(t.cols.values, (std::vector<double>{0.155, 0.251}));
  EXPECT_EQ(t.meta_value("branch"), "mass-ratio");
  for (const auto& p : a.averaged) {
    const std::size_t s = p.mass_ratio == 0.01 ? 0 : p.mass_ratio == 0.1 ? 1 : 2;
    const std::size_t i = p.velocity < 200 ? 0 : 1, j = p.phi_axis < 0.2 ? 0 : 1;
    EXPECT_DOUBLE_EQ(t.at(s, i, j), p.fit.largest_over_target) << p.class_name << " " << p.mass_ratio << " " << p.velocity;
  }
  // ... and the recipe reads it between the slices
  const double r = std::sqrt(0.1 * 1.0);
  const auto l = t.interpolate_outer(&r, 1, t.rows.values[1], std::log10(t.rows.values[1]), 0.155);
  EXPECT_TRUE(l.in_domain);
  EXPECT_NEAR(l.value, 0.5 * (t.at(1, 1, 0) + t.at(2, 1, 0)), 1e-12);
  EXPECT_TRUE(std::filesystem::exists(dir + "/mass-ratio/p_sticking.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/mass-ratio/M_G.csv"));
  std::filesystem::remove_all(dir);
}

}  // namespace
