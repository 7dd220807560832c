// The fair comparison (analysis/comparison.hpp): roughness as a noise estimate, z from the
// bootstrap interval and the two roughnesses, trivial cells left out, a bias reported as a bias.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "sand/analysis/comparison.hpp"
#include "sand/recipe/table.hpp"

namespace fs = std::filesystem;
using namespace sand;

namespace {

recipe::Table table(const std::string& quantity, const std::vector<double>& energies, const std::vector<double>& phis,
                    const std::vector<double>& values) {
  recipe::Table t;
  t.quantity = quantity;
  t.rows.name = "E_over_N_Ebr";
  t.rows.scale = recipe::AxisScale::log;
  t.rows.values = energies;
  t.cols.name = "phi_ini";
  t.cols.values = phis;
  t.values = values;
  t.validate("test");
  t.prepare();
  return t;
}

}  // namespace

TEST(FairComparison, RoughnessOfWhiteNoiseIsItsStandardDeviationAndOfALineZero) {
  std::mt19937_64 gen(3);
  std::normal_distribution<double> noise(0.0, 0.2);
  std::vector<double> e, y, line;
  for (int i = 0; i < 4000; ++i) {
    e.push_back(std::pow(10.0, -3.0 + 6.0 * i / 4000.0 + 0.0004 * (i % 3)));  // uneven spacing in log E
    y.push_back(noise(gen));
    line.push_back(1.0 + 0.3 * std::log(e.back()));
  }
  EXPECT_NEAR(analysis::roughness_along_energy(e, y) / 0.2, 1.0, 0.05);
  EXPECT_LT(analysis::roughness_along_energy(e, line), 1e-12);
  EXPECT_TRUE(std::isnan(analysis::roughness_along_energy({1.0, 2.0}, {0.0, 1.0})));
}

TEST(FairComparison, ZFromTheIntervalTrivialCellsLeftOutAndTheBiasReported) {
  const fs::path dir = fs::temp_directory_path() / ("sand-fair-" + std::to_string(::getpid()));
  fs::create_directories(dir / "ours" / "interval");
  fs::create_directories(dir / "seed");
  const std::vector<double> e{0.01, 0.1, 1.0, 3.0, 10.0}, phi{0.12, 0.25};
  // The seed's M_G is linear in log E: no roughness, s_seed = 0.
  std::vector<double> seed_g, ours_g, lo_g, hi_g;
  for (double x : e)
    for (double p : phi) {
      const double v = 0.8 - 0.05 * std::log10(x) - p;
      seed_g.push_back(v);
      ours_g.push_back(v + 0.008);  // a bias of 0.008 ...
      lo_g.push_back(v + 0.003);    // ... with an interval of +- 0.005: z = 1.6 everywhere
      hi_g.push_back(v + 0.013);
    }
  recipe::write_table((dir / "seed" / "global_M_G.csv").string(), table("M_G", e, phi, seed_g));
  recipe::write_table((dir / "ours" / "global_M_G.csv").string(), table("M_G", e, phi, ours_g));
  recipe::write_table((dir / "ours" / "interval" / "global_M_G_lo.csv").string(), table("M_G", e, phi, lo_g));
  recipe::write_table((dir / "ours" / "interval" / "global_M_G_hi.csv").string(), table("M_G", e, phi, hi_g));
  // q: 0 on both sides in the two low rows (trivial), a linear slope above on both.
  std::vector<double> seed_q, ours_q;
  for (double x : e)
    for (double p : phi) {
      (void)p;
      seed_q.push_back(x < 0.9 ? 0.0 : -0.3 * std::log10(x));
      ours_q.push_back(x < 0.9 ? 0.0 : -0.3 * std::log10(x) - 0.5);
    }
  recipe::write_table((dir / "seed" / "global_q.csv").string(), table("q", e, phi, seed_q));
  recipe::write_table((dir / "ours" / "global_q.csv").string(), table("q", e, phi, ours_q));

  nlohmann::json cells;
  const auto s = analysis::fair_comparison((dir / "ours").string(), (dir / "seed").string(), cells);
  auto find = [&](const std::string& t, const std::string& r) {
    for (const auto& x : s)
      if (x.table == t && x.range == r) return x;
    ADD_FAILURE() << "no summary " << t << " " << r;
    return analysis::FairSummary{};
  };
  const auto g = find("global_M_G", "all");
  EXPECT_EQ(g.cells, 10u);
  EXPECT_NEAR(g.bias, 0.008, 1e-12);
  EXPECT_NEAR(g.chi2_per_cell, 1.6 * 1.6, 1e-6);
  EXPECT_DOUBLE_EQ(g.share_within_2, 1.0);
  EXPECT_NEAR(g.s_seed, 0.0, 1e-12);
  EXPECT_EQ(find("global_M_G", "low").cells, 4u);  // E = 0.01, 0.1 (below 0.9 N E_br) x 2 columns
  EXPECT_EQ(find("global_M_G", "high").cells, 6u);
  const auto q = find("global_q", "all");
  EXPECT_EQ(q.trivial, 4u);
  EXPECT_EQ(q.cells, 6u);
  EXPECT_NEAR(q.bias, -0.5, 1e-12);
  // No interval and no roughness on either side: the difference cannot be noise.
  EXPECT_DOUBLE_EQ(q.share_within_2, 0.0);
  EXPECT_NE(analysis::fair_comparison_markdown(s).find("**missed**"), std::string::npos);
  fs::remove_all(dir);
}

// A study that ran only some of the paper's energies still gets the paper's noise from all of its
// rows (a scan of the fit set runs three of six local rows).
TEST(FairComparison, PaperRoughnessUsesAllItsRowsWhenWeRanFewer) {
  const fs::path dir = fs::temp_directory_path() / ("sand-fair-rows-" + std::to_string(::getpid()));
  fs::create_directories(dir / "ours");
  fs::create_directories(dir / "seed");
  const std::vector<double> e{0.01, 0.1, 1.0, 3.0, 10.0, 30.0}, phi{0.12};
  std::vector<double> seed_g;
  for (std::size_t i = 0; i < e.size(); ++i) seed_g.push_back(0.5 + (i % 2 ? 0.02 : -0.02));  // rough: +- 0.02
  recipe::write_table((dir / "seed" / "global_M_G.csv").string(), table("M_G", e, phi, seed_g));
  // Ours at every other row only, on the paper's values plus 0.01.
  const std::vector<double> e_ours{0.01, 1.0, 10.0};
  recipe::write_table((dir / "ours" / "global_M_G.csv").string(), table("M_G", e_ours, phi, {0.49, 0.49, 0.49}));
  nlohmann::json cells;
  const auto s = analysis::fair_comparison((dir / "ours").string(), (dir / "seed").string(), cells);
  bool found = false;
  for (const auto& x : s)
    if (x.range == "all") {
      found = true;
      EXPECT_EQ(x.cells, 3u);
      EXPECT_GT(x.s_seed, 0.02);  // 0.04 residuals scaled: ~0.033
      EXPECT_TRUE(std::isfinite(x.chi2_per_cell));
      EXPECT_DOUBLE_EQ(x.share_within_2, 1.0);
    }
  EXPECT_TRUE(found);
  fs::remove_all(dir);
}

TEST(FairComparison, LogTablesUseTheirFloor) {
  EXPECT_DOUBLE_EQ(analysis::comparison_transform("global_M_r", 0.0), -3.0);
  EXPECT_DOUBLE_EQ(analysis::comparison_transform("global_M_r", 0.1), -1.0);
  EXPECT_TRUE(analysis::comparison_trivial("global_M_r", 5e-4, 0.0));
  EXPECT_FALSE(analysis::comparison_trivial("global_M_r", 5e-3, 0.0));
  EXPECT_DOUBLE_EQ(analysis::comparison_transform("global_M_G", 0.3), 0.3);
  EXPECT_TRUE(analysis::comparison_trivial("global_q", 0.0, 0.0));
  EXPECT_FALSE(analysis::comparison_trivial("global_q", 0.0, -0.2));
}
