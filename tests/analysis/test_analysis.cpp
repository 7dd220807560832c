// Impact-parameter weights and the seed's fits on synthetic distributions with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>

#include "sand/analysis/analysis.hpp"
#include "sand/analysis/comparison.hpp"
#include "sand/analysis/tables.hpp"
#include "sand/core/error.hpp"
#include "sand/core/rng.hpp"
#include "sand/recipe/table.hpp"

namespace {

using namespace sand::analysis;
using nlohmann::json;

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

TEST(BWeights, MidpointRingsOfTheSeedGrid) {
  const std::vector<double> b = {0.0, 0.25, 0.5, 0.75, 0.875, 0.95};
  const auto w = b_weights(b, BWeights::midpoint);
  // ring edges 0, 0.125, 0.375, 0.625, 0.8125, 0.9125, 1
  const double e[] = {0.0, 0.125, 0.375, 0.625, 0.8125, 0.9125, 1.0};
  ASSERT_EQ(w.size(), 6u);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(w[k], e[k + 1] * e[k + 1] - e[k] * e[k], 1e-15) << k;
  EXPECT_NEAR(sum(w), 1.0, 1e-15);
  // grazing impacts get the largest weights, the central one the smallest (seed text)
  EXPECT_LT(w[0], w[1]);
  EXPECT_GT(w[3], w[0]);
}

TEST(BWeights, TrapezoidIsExactForLinearQ) {
  const std::vector<double> b = {0.0, 0.5, 1.0};
  const auto w = b_weights(b, BWeights::trapezoid);
  EXPECT_NEAR(sum(w), 1.0, 1e-15);
  // <b>_b = int_0^1 b 2b db = 2/3
  double avg = 0;
  for (std::size_t k = 0; k < b.size(); ++k) avg += w[k] * b[k];
  EXPECT_NEAR(avg, 2.0 / 3.0, 1e-14);
  // Seed grid: weights sum to 1 for both schemes
  EXPECT_NEAR(sum(b_weights({0.0, 0.25, 0.5, 0.75, 0.875, 0.95}, BWeights::trapezoid)), 1.0, 1e-14);
}

TEST(BWeights, MidpointConvergesToTheIntegral) {
  std::vector<double> b;
  for (int k = 0; k < 200; ++k) b.push_back((k + 0.5) / 200.0);
  const auto w = b_weights(b);
  double avg = 0;
  for (std::size_t k = 0; k < b.size(); ++k) avg += w[k] * b[k] * b[k];
  EXPECT_NEAR(avg, 0.5, 1e-4);  // int_0^1 b^2 2b db = 1/2
  EXPECT_THROW((void)b_weights({0.5, 0.2}), sand::Error);
  EXPECT_THROW((void)b_weights({}), sand::Error);
}

Collision synthetic(double n_total) {
  Collision c;
  c.n1 = c.n2 = n_total / 2;
  c.phi_ini = 0.25;
  return c;
}

TEST(Fit, RecoversAKnownPowerLawAndGaussianMoments) {
  const double N = 10000, q = -0.7;
  Collision c = synthetic(N);
  // Small fragments at the bin centres 10^(k/5) up to a quarter of the total mass, with
  // F ~ m^q: count c_k = A m_k^(q-1); A chosen so that they hold 10% of the mass.
  std::vector<double> xs;
  for (int k = 0;; ++k) {
    const double x = std::pow(10.0, k / 5.0);
    if (x > N / 4) break;
    xs.push_back(x);
  }
  double norm = 0;
  for (double x : xs) norm += std::pow(x, q);
  const double A = 0.1 * N / norm;
  for (double x : xs) c.fragments.push_back({x, std::pow(x, -1.0 / 3.0), A * std::pow(x, q - 1)});
  // Large fragments: 0.6 N (phi 0.2) and 0.3 N (phi 0.3).
  c.fragments.push_back({0.6 * N, 0.2, 1});
  c.fragments.push_back({0.3 * N, 0.3, 1});
  FitOptions o;
  const Fit f = fit_weighted({&c}, {1.0}, o);
  EXPECT_TRUE(f.q_fitted);
  EXPECT_EQ(f.q_bins, static_cast<int>(xs.size()));
  EXPECT_NEAR(f.q, q, 1e-9);
  EXPECT_NEAR(f.M_r, 0.1 / 0.9, 1e-12);
  EXPECT_NEAR(f.M_G, (0.6 * 0.6 + 0.3 * 0.3) / 0.9, 1e-12);
  EXPECT_NEAR(f.sigma_G, std::sqrt((0.6 * 0.1 * 0.1 + 0.3 * 0.2 * 0.2) / 0.9), 1e-12);
  EXPECT_NEAR(f.phi_ratio, (0.6 * 0.2 + 0.3 * 0.3) / 0.9 / 0.25, 1e-12);
  EXPECT_NEAR(f.largest_fraction, 0.6, 1e-12);
  // F integrates to the total mass fraction: sum F dln m = 1
  double total = 0;
  for (double F : f.F) total += F * std::log(10.0) / 5.0;
  EXPECT_NEAR(total, 1.0, 1e-12);
}

// Fragments of whole monomer counts m in [1, N/4] drawn from F(m) = f(m) m^2 ~ m^q, i.e. with
// probability ~ m^(q-2) per integer, plus one large fragment holding the rest of the mass.
Collision integer_power_law(double q, std::size_t n_total, std::size_t draws, std::uint64_t seed) {
  Collision c = synthetic(static_cast<double>(n_total));
  const std::size_t m_max = n_total / 4;
  std::vector<double> cdf(m_max + 1, 0.0);
  for (std::size_t m = 1; m <= m_max; ++m) cdf[m] = cdf[m - 1] + std::pow(static_cast<double>(m), q - 2.0);
  std::vector<double> counts(m_max + 1, 0.0);
  sand::Rng rng(seed);
  for (std::size_t k = 0; k < draws; ++k) {
    const double u = rng.uniform() * cdf[m_max];
    const auto it = std::upper_bound(cdf.begin(), cdf.end(), u);
    counts[static_cast<std::size_t>(it - cdf.begin())] += 1.0;
  }
  double small_mass = 0;
  for (std::size_t m = 1; m <= m_max; ++m) {
    if (counts[m] == 0) continue;
    c.fragments.push_back({static_cast<double>(m), 0.5, counts[m]});
    small_mass += static_cast<double>(m) * counts[m];
  }
  // Weighted counts stand for many collisions; the large fragment keeps the mass split.
  c.fragments.push_back({static_cast<double>(n_total) * 0.6, 0.2, small_mass / (0.4 * static_cast<double>(n_total))});
  return c;
}

TEST(Fit, SlopeOfWholeMonomerFragmentsIsUnbiased) {
  // The binned fit divided each 1/5-decade bin by its nominal width, though the small bins
  // hold one integer or none: q came out 0.1-0.3 too low (-0.42 for -0.3 at N = 2000).
  for (const double q : {-0.3, -0.8, -1.5}) {
    for (const std::size_t n : {200u, 2000u}) {
      const Collision c = integer_power_law(q, n, 20000, 17 + n);
      FitOptions likelihood;
      likelihood.slope_fit = SlopeFit::likelihood;
      const Fit ml = fit_weighted({&c}, {1.0}, likelihood);
      ASSERT_TRUE(ml.q_fitted);
      EXPECT_NEAR(ml.q, q, 0.05) << "likelihood, q = " << q << ", N = " << n;
      // The binned least squares, with the integer-aware widths, is close where every bin is
      // well filled; for steep slopes its sparse high-mass bins (logs of a few counts, empty
      // ones skipped) pull it up. It is the default all the same, as the seed's convention
      // (docs/reproduction.md, "q"): the seed fits the binned distribution, with this bias.
      FitOptions bins;
      bins.slope_fit = SlopeFit::bins;
      const Fit b = fit_weighted({&c}, {1.0}, bins);
      if (q > -0.5) {
        EXPECT_NEAR(b.q, q, 0.1) << "bins, q = " << q << ", N = " << n;
      }
    }
  }
}

TEST(Fit, SlopeLikelihoodOnExactCounts) {
  // Expected counts (no noise) of m^(q-2) on [1, 500]: the estimator returns q itself.
  for (const double q : {-2.0, -0.5, 0.3}) {
    std::vector<double> counts(501, 0.0);
    for (std::size_t m = 1; m <= 500; ++m) counts[m] = 1e3 * std::pow(static_cast<double>(m), q - 2.0);
    EXPECT_NEAR(slope_likelihood(counts), q, 1e-6);
  }
  EXPECT_TRUE(std::isnan(slope_likelihood({0.0, 5.0, 0.0, 0.0})));  // one distinct mass
}

TEST(Fit, QIsZeroWhereTheSmallComponentIsTooWeakAsTheSeed) {
  // Weak erosion: 2 monomers off 200 (M_r = 2/198 = 0.0101 < 0.013, where the seed prints 0).
  Collision weak = synthetic(200);
  weak.fragments = {{1, 1, 2}, {198, 0.2, 1}};
  const Fit w = fit_weighted({&weak}, {1.0}, FitOptions{});
  EXPECT_FALSE(w.q_fitted);
  EXPECT_EQ(w.q, 0.0);
  EXPECT_NEAR(w.M_r, 2.0 / 198.0, 1e-14);
  // Stronger erosion in two bins (monomers and a dimer, M_r = 5/195): the seed fits a slope
  // (mass 3 in the monomer bin, 2 in the dimer's: F falls with m, q < 0). The older gate (three
  // occupied bins, q_min_M_r = 0) called it 0.
  Collision c = synthetic(200);
  c.fragments = {{1, 1, 3}, {2, 0.8, 1}, {195, 0.2, 1}};
  const Fit f = fit_weighted({&c}, {1.0}, FitOptions{});
  EXPECT_TRUE(f.q_fitted);
  EXPECT_LT(f.q, 0.0);
  EXPECT_EQ(f.q_bins, 2);
  EXPECT_NEAR(f.M_r, 5.0 / 195.0, 1e-14);
  EXPECT_NEAR(f.M_G, 195.0 / 200.0, 1e-14);
  EXPECT_NEAR(f.sigma_G, 0.0, 1e-14);
  // local branch: (total - largest) / projectile mass (100 monomers)
  EXPECT_NEAR(f.ejected_mass, 5.0 / 100.0, 1e-14);
  FitOptions old;
  old.q_min_M_r = 0;
  const Fit g = fit_weighted({&c}, {1.0}, old);
  EXPECT_FALSE(g.q_fitted);
  EXPECT_EQ(g.q, 0.0);
}

// A head-on collision that shatters into monomers, dimers and trimers (issue 22: 271 / 55 / 5
// of 400 at 14.6 N E_br) gets a fitted, falling slope, not the q = 0 of "too few bins". One
// trimer, the largest fragment, stands in for the Gaussian component.
TEST(Fit, ShatteredIntoTheSmallestPiecesGetsASteepSlope) {
  Collision c = synthetic(400);
  c.fragments = {{1, 1, 271}, {2, 0.8, 55}, {3, 0.7, 1}, {3, 0.7, 4}};
  const Fit f = fit_weighted({&c}, {1.0}, FitOptions{});
  EXPECT_TRUE(f.q_fitted);
  EXPECT_LT(f.q, -0.5);
  // The counts per monomer count fall faster than the binned F: the likelihood is steeper.
  FitOptions likelihood;
  likelihood.slope_fit = SlopeFit::likelihood;
  const Fit l = fit_weighted({&c}, {1.0}, likelihood);
  EXPECT_TRUE(l.q_fitted);
  EXPECT_LT(l.q, f.q);
}

TEST(Fit, ShatteredCollisionsKeepTheLargestAsGaussian) {
  Collision c = synthetic(100);
  c.fragments = {{20, 0.3, 1}, {10, 0.3, 8}};  // nothing above a quarter
  const Fit f = fit_weighted({&c}, {1.0}, FitOptions{});
  EXPECT_NEAR(f.M_G, 0.2, 1e-14);
  EXPECT_NEAR(f.M_r, 0.8 / 0.2, 1e-12);
}

json record(const std::string& id, double b, int orient, std::vector<std::pair<int, double>> frags, double v = 100.0,
            const std::string& cls = "a", double phi = 0.155) {
  json f = json::array();
  for (auto [n, p] : frags) f.push_back({{"n", n}, {"phi_sigma", p}, {"mass", n * 1e-12}});
  return {{"task",
           {{"id", id}, {"class", cls}, {"phi", phi}, {"mass_ratio", 1.0}, {"velocity", v}, {"b_frac", b},
            {"orientation", orient}, {"m0", 2.4e-12}, {"E_br", 1.31e-8}, {"E_roll", 8.88e-9}, {"N1", 50}, {"N2", 50}}},
          {"N1", 50},
          {"N2", 50},
          {"projectile_phi_sigma", 0.2},
          {"target_phi_sigma", 0.2},
          {"fragments", f}};
}

TEST(Analyse, AveragesOrientationsThenImpactParameters) {
  // b = 0: sticks (largest 1); b = 0.5: one orientation sticks, one separates (0.5);
  // b = 0.9: separates (0.5). Weights: rings [0, .25], [.25, .7], [.7, 1].
  std::vector<json> rs = {record("1", 0.0, 0, {{100, 0.2}}), record("2", 0.0, 1, {{100, 0.2}}),
                          record("3", 0.5, 0, {{100, 0.2}}), record("4", 0.5, 1, {{50, 0.2}, {50, 0.2}}),
                          record("5", 0.9, 0, {{50, 0.2}, {50, 0.2}}), record("6", 0.9, 1, {{50, 0.2}, {50, 0.2}}),
                          record("6", 0.9, 1, {{50, 0.2}, {50, 0.2}})};  // a duplicate line is ignored
  const Analysis a = analyse(rs, FitOptions{});
  EXPECT_EQ(a.records, 6u);
  EXPECT_EQ(a.duplicates, 1u);
  ASSERT_EQ(a.averaged.size(), 1u);
  ASSERT_EQ(a.per_b.size(), 3u);
  const double w0 = 0.25 * 0.25, w1 = 0.7 * 0.7 - 0.25 * 0.25, w2 = 1 - 0.7 * 0.7;
  const Fit& f = a.averaged[0].fit;
  EXPECT_NEAR(f.largest_fraction, w0 * 1.0 + w1 * 0.75 + w2 * 0.5, 1e-14);
  // Gaussian moments of the averaged distribution: mass at mu = 1 (weight w0 + w1/2) and 0.5.
  const double p1 = w0 + w1 / 2, p2 = w1 / 2 + w2;
  const double mg = p1 * 1.0 + p2 * 0.5;
  EXPECT_NEAR(f.M_G, mg, 1e-14);
  EXPECT_NEAR(f.sigma_G, std::sqrt(p1 * (1 - mg) * (1 - mg) + p2 * (0.5 - mg) * (0.5 - mg)), 1e-14);
  EXPECT_NEAR(f.phi_ratio, 1.0, 1e-14);
  EXPECT_NEAR(a.per_b[1].fit.largest_fraction, 0.75, 1e-14);
  // energy scaling: equal masses, E/(N E_br) = m0 v^2 / (8 E_br)
  EXPECT_NEAR(f.e_over_n_ebr, 2.4e-12 * 100.0 * 100.0 / (8 * 1.31e-8), 1e-12 * f.e_over_n_ebr);
  EXPECT_NEAR(f.e_over_nmu_ebr, 2.4e-12 * 100.0 * 100.0 / (2 * 1.31e-8), 1e-12 * f.e_over_nmu_ebr);
}

TEST(Analyse, MissesCountAsUnchangedOrAreExcluded) {
  json miss = record("m", 0.9, 0, {{50, 0.2}, {50, 0.2}});
  miss["classification"] = "miss";
  const std::vector<json> rs = {record("a", 0.0, 0, {{100, 0.2}}), miss, record("h", 0.9, 1, {{60, 0.2}, {40, 0.2}})};
  const double w0 = 0.45 * 0.45, w1 = 1 - w0;  // rings [0, 0.45], [0.45, 1]
  FitOptions o;
  const Analysis inc = analyse(rs, o);
  ASSERT_EQ(inc.averaged.size(), 1u);
  EXPECT_EQ(inc.averaged[0].misses, 1u);
  EXPECT_NEAR(inc.averaged[0].fit.largest_fraction, w0 * 1.0 + w1 * (0.5 * 0.5 + 0.5 * 0.6), 1e-14);
  o.misses = FitOptions::Misses::exclude;
  const Analysis exc = analyse(rs, o);
  EXPECT_NEAR(exc.averaged[0].fit.largest_fraction, (w0 * 1.0 + w1 / 2 * 0.6) / (w0 + w1 / 2), 1e-14);
  EXPECT_EQ(exc.per_b[1].fit.collisions, 1u);
}

// What is averaged together must be alike: one contact model, one material, one program
// version, no fake-runner records among engine ones; unsettled collisions are counted.
TEST(Analyse, RefusesToMixModelsMaterialsVersionsAndFakeRecords) {
  auto tagged = [](const std::string& id, const std::string& model, const std::string& git) {
    json r = record(id, 0.0, 0, {{100, 0.2}});
    r["task"]["model"] = model;
    r["program"] = {{"program", "sand"}, {"version", "0.1.0"}, {"git", git}};
    r["material"] = {{"name", "quartz"}, {"radius", 6e-5}};
    return r;
  };
  auto message = [](const std::vector<json>& rs, const FitOptions& o) {
    try {
      (void)analyse(rs, o);
    } catch (const sand::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::vector<json> two_models = {tagged("1", "jkr", "abc"), tagged("2", "break-scaled", "abc")};
  EXPECT_NE(message(two_models, FitOptions{}).find("2 contact models (break-scaled, jkr); choose one with --model"),
            std::string::npos)
      << message(two_models, FitOptions{});
  FitOptions pick;
  pick.model = "jkr";
  EXPECT_EQ(analyse(two_models, pick).records, 1u);
  pick.model = "first-contact";
  EXPECT_NE(message(two_models, pick).find("no record of that model"), std::string::npos);

  const std::vector<json> two_versions = {tagged("1", "jkr", "abc"), tagged("2", "jkr", "def")};
  EXPECT_NE(message(two_versions, FitOptions{}).find("2 program versions"), std::string::npos);
  FitOptions mixed;
  mixed.allow_mixed_versions = true;
  EXPECT_EQ(analyse(two_versions, mixed).records, 2u);

  std::vector<json> two_materials = {tagged("1", "jkr", "abc"), tagged("2", "jkr", "abc")};
  two_materials[1]["material"]["name"] = "ice";
  EXPECT_NE(message(two_materials, FitOptions{}).find("2 materials"), std::string::npos);

  std::vector<json> with_fake = {tagged("1", "jkr", "abc"), tagged("2", "jkr", "abc")};
  with_fake[1]["fake"] = true;
  EXPECT_NE(message(with_fake, FitOptions{}).find("fake"), std::string::npos);

  std::vector<json> unsettled = {tagged("1", "jkr", "abc"), tagged("2", "jkr", "abc")};
  unsettled[1]["task"]["orientation"] = 1;
  unsettled[1]["settled"] = false;
  const Analysis a = analyse(unsettled, FitOptions{});
  ASSERT_EQ(a.averaged.size(), 1u);
  EXPECT_EQ(a.averaged[0].unsettled, 1u);
  EXPECT_EQ(a.per_b[0].unsettled, 1u);
}

TEST(Analyse, WritesRecipeTablesThatLoadBackAndCompareCellByCell) {
  std::vector<json> rs;
  int id = 0;
  for (double v : {100.0, 400.0})
    for (auto [cls, phi] : {std::pair{"fluffy", 0.155}, std::pair{"compact", 0.251}})
      for (double b : {0.0, 0.5})
        rs.push_back(record(std::to_string(id++), b, 0, {{60, 0.2}, {30, 0.2}, {5, 0.5}, {3, 0.6}, {1, 1.0}, {1, 1.0}}, v, cls, phi));
  const Analysis a = analyse(rs, FitOptions{});
  const auto dir = (std::filesystem::temp_directory_path() / ("sand-study-tables-" + std::to_string(::getpid()))).string();
  const std::string ref = dir + "-ref";
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(ref);
  const auto files = write_tables(a, dir, {{"study", "t"}});
  EXPECT_FALSE(files.empty());
  EXPECT_TRUE(std::filesystem::exists(dir + "/ratio_1/b_0.5/q.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/class_fluffy"));  // one mass ratio only

  // Loads back: every b-averaged point's M_G in its own cell (row by energy, column by phi).
  const auto t = sand::recipe::read_table(dir + "/global_M_G.csv");
  ASSERT_EQ(t.n_rows(), 2u);
  ASSERT_EQ(t.n_cols(), 2u);
  EXPECT_DOUBLE_EQ(t.cols.values[0], 0.155);
  EXPECT_DOUBLE_EQ(t.cols.values[1], 0.251);
  std::size_t checked = 0;
  for (const auto& p : a.averaged) {
    const auto near = [](const std::vector<double>& axis, double x) {
      return static_cast<std::size_t>(std::min_element(axis.begin(), axis.end(), [x](double u, double w) {
                                        return std::abs(std::log(u / x)) < std::abs(std::log(w / x));
                                      }) - axis.begin());
    };
    const std::size_t i = near(t.rows.values, p.fit.e_over_n_ebr), j = near(t.cols.values, p.phi_axis);
    EXPECT_NEAR(t.rows.values[i], p.fit.e_over_n_ebr, 1e-6 * p.fit.e_over_n_ebr);
    EXPECT_NEAR(t.at(i, j), p.fit.M_G, 1e-15) << p.class_name << " v " << p.velocity;
    ++checked;
  }
  EXPECT_EQ(checked, 4u);

  // Compares against another set: a reference with one cell moved by +0.1 gives that cell's
  // difference -0.1 and 0 everywhere else (against itself every difference is 0 by construction).
  std::filesystem::copy(dir, ref, std::filesystem::copy_options::recursive);
  auto moved = t;
  moved.values[1 * moved.n_cols() + 0] += 0.1;  // second energy, phi 0.155
  sand::recipe::write_table(ref + "/global_M_G.csv", moved);
  json cells;
  (void)compare_tables(dir, ref, cells);
  std::size_t mg = 0, nonzero = 0;
  for (const auto& c : cells) {
    ASSERT_FALSE(c["sand"].is_null()) << c.dump();
    if (c["difference"].is_null()) continue;  // log tables with a 0 cell
    const double d = c["difference"].get<double>();
    if (c["table"] != "global_M_G") {
      EXPECT_EQ(d, 0.0) << c.dump();
      continue;
    }
    ++mg;
    if (c["energy"].get<double>() == moved.rows.values[1] && c["phi_ini"].get<double>() == 0.155) {
      ++nonzero;
      EXPECT_NEAR(d, -0.1, 1e-12);
      EXPECT_NEAR(c["seed"].get<double>() - c["sand"].get<double>(), 0.1, 1e-12);
    } else {
      EXPECT_EQ(d, 0.0) << c.dump();
    }
  }
  EXPECT_EQ(mg, 4u);
  EXPECT_EQ(nonzero, 1u);
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(ref);
}

TEST(Analyse, TablesOverTheMassRatio) {
  std::vector<json> rs;
  int id = 0;
  for (double v : {100.0, 400.0})
    for (double ratio : {1.0, 0.01}) {
      json r = record(std::to_string(id++), 0.0, 0, {{90, 0.2}, {10, 0.5}}, v);
      r["task"]["mass_ratio"] = ratio;
      rs.push_back(r);
    }
  const Analysis a = analyse(rs, FitOptions{});
  ASSERT_EQ(a.averaged.size(), 4u);
  const auto dir = (std::filesystem::temp_directory_path() / ("sand-study-ratio-" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(dir);
  (void)write_tables(a, dir, {{"study", "t"}});
  const auto t = sand::recipe::read_table(dir + "/class_a/M_G_vs_mass_ratio.csv");
  ASSERT_EQ(t.n_cols(), 2u);
  EXPECT_DOUBLE_EQ(t.cols.values[0], 0.01);
  EXPECT_DOUBLE_EQ(t.rows.values[1], 400.0);
  EXPECT_NEAR(t.at(0, 1), 0.9, 1e-15);
  EXPECT_TRUE(std::filesystem::exists(dir + "/local_ejected_mass.csv"));
  std::filesystem::remove_all(dir);
}

}  // namespace

// Bootstrap intervals (analysis.hpp, FitOptions::bootstrap): on a stratified mean the interval
// must have the width of the textbook standard error, sqrt(sum_b w_b^2 s_b^2 / n_b).
namespace {

std::vector<json> stratified_records(int orientations, std::uint64_t seed) {
  sand::Rng rng(seed);
  std::vector<json> rs;
  int id = 0;
  for (double b : {0.0, 0.5, 0.9})
    for (int k = 0; k < orientations; ++k) {
      // The largest fragment holds L of 100 monomers, L uniform in 55 .. 95 (spread grows with b).
      const int spread = b == 0.0 ? 10 : b == 0.5 ? 20 : 40;
      const int L = 95 - static_cast<int>(rng.below(static_cast<std::uint64_t>(spread) + 1));
      rs.push_back(record(std::to_string(id++), b, k, {{L, 0.2}, {100 - L, 0.2}}));
    }
  return rs;
}

}  // namespace

TEST(Bootstrap, IntervalOfAStratifiedMeanHasItsStandardError) {
  const int n = 8;
  const auto rs = stratified_records(n, 11);
  FitOptions o;
  o.bootstrap = 20000;
  const Analysis a = analyse(rs, o);
  ASSERT_EQ(a.averaged.size(), 1u);
  const Point& p = a.averaged[0];
  EXPECT_TRUE(p.interval_complete);
  // The standard error of the b-weighted mean of the largest fraction, from the per-b points.
  const std::vector<double> w = b_weights({0.0, 0.5, 0.9});
  double var = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    std::vector<double> x;
    for (const auto& r : rs)
      if (r["task"]["b_frac"].get<double>() == std::vector<double>{0.0, 0.5, 0.9}[k])
        x.push_back(r["fragments"][0]["n"].get<double>() / 100.0);
    const double mean = sum(x) / n;
    double s2 = 0;
    for (double xi : x) s2 += (xi - mean) * (xi - mean);
    s2 /= n - 1;
    var += w[k] * w[k] * s2 / n;
  }
  const double se = std::sqrt(var);
  const auto& iv = p.interval.at("largest_fraction");
  // A 68 % interval of a near-normal spread is +- 1 standard error; drawing n (not n - 1) per
  // stratum would make it sqrt(7/8) = 0.935 as wide.
  EXPECT_NEAR(0.5 * (iv.hi - iv.lo) / se, 1.0, 0.03) << "lo " << iv.lo << " hi " << iv.hi << " se " << se;
  EXPECT_LT(iv.lo, p.fit.largest_fraction);
  EXPECT_GT(iv.hi, p.fit.largest_fraction);
  // Every registered quantity that the records define carries an interval (these synthetic records
  // have no classification and no from_projectile: the outcome probabilities and the transfer are NaN).
  std::size_t with_interval = 0;
  for (const auto& q : sand::recipe::kQuantities) {
    if (!std::isfinite(fit_value(p.fit, q.id))) continue;
    EXPECT_EQ(p.interval.count(std::string(q.name)), 1u) << q.name;
    ++with_interval;
  }
  EXPECT_EQ(with_interval, sand::recipe::kQuantityCount - 6);  // all but transferred_mass and the five p_*
}

// With several realisations the aggregates of one realisation are the same at every b: a
// realisation that keeps more mass keeps it at every b. The interval must then be the standard
// error of the realisation means (R = 6 of them), not the much narrower one of independent strata.
TEST(Bootstrap, RealisationsAreDrawnAsClusters) {
  std::vector<json> rs;
  int id = 0;
  const int R = 6, O = 2;
  std::vector<double> means;
  for (int r = 0; r < R; ++r) {
    const int L = 50 + 8 * r;  // the realisation's largest fragment, the same at every b
    means.push_back(L / 100.0);
    for (double b : {0.0, 0.5, 0.9})
      for (int k = 0; k < O; ++k) {
        json rec = record(std::to_string(id++), b, k, {{L, 0.2}, {100 - L, 0.2}});
        rec["task"]["realisation"] = r;
        rs.push_back(rec);
      }
  }
  FitOptions o;
  o.bootstrap = 20000;
  const Analysis a = analyse(rs, o);
  ASSERT_EQ(a.averaged.size(), 1u);
  const Point& p = a.averaged[0];
  EXPECT_TRUE(p.interval_complete);
  const double mean = sum(means) / R;
  double s2 = 0;
  for (double m : means) s2 += (m - mean) * (m - mean);
  const double se = std::sqrt(s2 / (R - 1) / R);
  EXPECT_NEAR(p.fit.largest_fraction, mean, 1e-12);
  const auto& iv = p.interval.at("largest_fraction");
  // 5 of 6 drawn: a near-normal, slightly discrete spread; per-stratum draws would give ~0.4 se.
  EXPECT_NEAR(0.5 * (iv.hi - iv.lo) / se, 1.0, 0.1) << "lo " << iv.lo << " hi " << iv.hi << " se " << se;
}

TEST(Bootstrap, OneOrientationGivesNoSpreadAndIsMarkedIncomplete) {
  FitOptions o;
  o.bootstrap = 200;
  const Analysis a = analyse(stratified_records(1, 3), o);
  ASSERT_EQ(a.averaged.size(), 1u);
  const Point& p = a.averaged[0];
  EXPECT_FALSE(p.interval_complete);
  const auto& iv = p.interval.at("M_G");
  EXPECT_DOUBLE_EQ(iv.lo, p.fit.M_G);
  EXPECT_DOUBLE_EQ(iv.hi, p.fit.M_G);
  const json j = point_json(p);
  EXPECT_EQ(j["interval_complete"], false);
  EXPECT_EQ(j["bootstrap_replicates"], 200);
}

TEST(Bootstrap, TheSameSeedGivesTheSameIntervals) {
  const auto rs = stratified_records(4, 5);
  FitOptions o;
  o.bootstrap = 300;
  const auto a1 = analyse(rs, o), a2 = analyse(rs, o);
  o.bootstrap_seed = 7;
  const auto a3 = analyse(rs, o);
  const auto i1 = a1.averaged[0].interval.at("M_G"), i2 = a2.averaged[0].interval.at("M_G"),
             i3 = a3.averaged[0].interval.at("M_G");
  EXPECT_EQ(i1.lo, i2.lo);
  EXPECT_EQ(i1.hi, i2.hi);
  EXPECT_TRUE(i1.lo != i3.lo || i1.hi != i3.hi);
}

// The interval tables are written beside the estimates and the comparison counts the seed's
// cells that fall inside them.
TEST(Bootstrap, ComparisonCountsTheSeedCellsInsideOurIntervals) {
  std::vector<json> rs;
  int id = 0;
  sand::Rng rng(1);
  for (double v : {100.0, 400.0})
    for (auto [cls, phi] : {std::pair{"fluffy", 0.155}, std::pair{"compact", 0.251}})
      for (double b : {0.0, 0.5})
        for (int k = 0; k < 4; ++k) {
          const int L = 60 + static_cast<int>(rng.below(30));
          rs.push_back(record(std::to_string(id++), b, k, {{L, 0.2}, {100 - L - 2, 0.3}, {1, 1.0}, {1, 1.0}}, v, cls, phi));
        }
  FitOptions o;
  o.bootstrap = 400;
  const Analysis a = analyse(rs, o);
  const auto base = std::filesystem::temp_directory_path() / ("sand-study-interval-" + std::to_string(::getpid()));
  std::filesystem::remove_all(base);
  const std::string dir = (base / "ours").string(), ref = (base / "ref").string();
  (void)write_tables(a, dir, {{"study", "t"}, {"interval_level", 0.68}});
  const auto lo = sand::recipe::read_table(dir + "/interval/global_M_G_lo.csv");
  const auto hi = sand::recipe::read_table(dir + "/interval/global_M_G_hi.csv");
  EXPECT_NE(lo.meta_value("interval").find("400 replicates"), std::string::npos) << lo.meta_value("interval");
  // The reference: our own estimates, one cell moved far outside its interval.
  std::filesystem::create_directories(ref);
  auto t = sand::recipe::read_table(dir + "/global_M_G.csv");
  for (std::size_t i = 0; i < t.n_rows(); ++i)
    for (std::size_t j = 0; j < t.n_cols(); ++j) {
      EXPECT_LE(lo.at(i, j), t.at(i, j));
      EXPECT_GE(hi.at(i, j), t.at(i, j));
    }
  t.values[0] = hi.at(0, 0) + 0.2;
  sand::recipe::write_table(ref + "/global_M_G.csv", t);
  json cells;
  const std::string report = compare_tables(dir, ref, cells);
  EXPECT_NE(report.find("inside our interval in 3 of 4 cells"), std::string::npos) << report;
  int outside = 0;
  for (const auto& c : cells) outside += c.value("seed_inside", true) ? 0 : 1;
  EXPECT_EQ(outside, 1);
  std::filesystem::remove_all(base);
}

// The local branch (mass ratio < 0.1): phi_ratio is the target's own change (a monomer's phi of
// 1 does not count); misses are kept by default and dropped with exclude-local.
TEST(Analyse, TheLocalBranchMeasuresTheTargetsPhiAndCanDropMisses) {
  auto local = [](const std::string& id, int orient, std::vector<std::pair<int, double>> frags, bool miss) {
    json r = record(id, 0.0, orient, std::move(frags));
    r["task"]["mass_ratio"] = 0.001;
    r["N1"] = 1;
    r["N2"] = 1000;
    r["projectile_phi_sigma"] = 1.0;
    r["target_phi_sigma"] = 0.1;
    if (miss) r["classification"] = "miss";
    return r;
  };
  // Orientation 0 sticks (the target's phi unchanged), orientation 1 missed.
  const std::vector<json> rs = {local("s", 0, {{1001, 0.1}}, false), local("m", 1, {{1000, 0.1}, {1, 1.0}}, true)};
  const Analysis inc = analyse(rs, FitOptions{});
  ASSERT_EQ(inc.averaged.size(), 1u);
  EXPECT_EQ(inc.averaged[0].misses, 1u);
  EXPECT_EQ(inc.averaged[0].fit.collisions, 2u);
  EXPECT_NEAR(inc.averaged[0].fit.ejected_mass, 0.5, 1e-14);  // the passing monomer counts as ejected
  EXPECT_NEAR(inc.averaged[0].fit.phi_ratio, 1.0, 1e-14);     // not 0.1 / ((1000*0.1 + 1)/1001)
  FitOptions drop;
  drop.misses = FitOptions::Misses::exclude_local;
  const Analysis exc = analyse(rs, drop);
  EXPECT_EQ(exc.averaged[0].fit.collisions, 1u);
  EXPECT_NEAR(exc.averaged[0].fit.ejected_mass, 0.0, 1e-14);
  // exclude-local leaves the global branch's misses in.
  json g1 = record("g1", 0.0, 0, {{100, 0.2}}), g2 = record("g2", 0.0, 1, {{50, 0.2}, {50, 0.2}});
  g2["classification"] = "miss";
  EXPECT_EQ(analyse({g1, g2}, drop).averaged[0].fit.collisions, 2u);
}

// phi_ratio is averaged over the collisions that touched; misses still count for the masses.
TEST(Analyse, PhiRatioLeavesMissesOutUnlessAsked) {
  json hit = record("h", 0.0, 0, {{100, 0.16}}), miss = record("m", 0.9, 0, {{50, 0.2}, {50, 0.2}});
  miss["classification"] = "miss";
  FitOptions o;
  const Analysis a = analyse({hit, miss}, o);
  ASSERT_EQ(a.averaged.size(), 1u);
  EXPECT_NEAR(a.averaged[0].fit.phi_ratio, 0.8, 1e-14);  // 0.16 / 0.2, the hit alone
  EXPECT_EQ(a.averaged[0].fit.collisions, 2u);           // the miss is in the masses
  o.phi_of_hits_only = false;
  const double w0 = 0.45 * 0.45, w1 = 1 - w0;            // rings [0, 0.45], [0.45, 1]
  EXPECT_NEAR(analyse({hit, miss}, o).averaged[0].fit.phi_ratio, (w0 * 0.8 + w1 * 1.0) / (w0 + w1), 1e-14);
  // In the local branch the pass-through stays in (TheLocalBranch... checks phi = 1 with it).
}

// A compacted record lists equal small fragments once with "count" (scripts/compact_results.py):
// the analysis must read it as that many fragments, and refuse a count that is not a whole >= 1.
TEST(Analyse, FragmentCountsOfCompactedRecordsAreSeparateFragments) {
  json listed = record("a", 0.0, 0, {{94, 0.2}, {2, 0.6}, {1, 1.0}, {1, 1.0}, {1, 1.0}, {1, 1.0}});
  json counted = record("a", 0.0, 0, {{94, 0.2}, {2, 0.6}, {1, 1.0}});
  counted["fragments"][2]["count"] = 4;
  const Fit f1 = analyse({listed}, FitOptions{}).averaged.at(0).fit;
  const Fit f2 = analyse({counted}, FitOptions{}).averaged.at(0).fit;
  EXPECT_NEAR(f2.M_r, f1.M_r, 1e-14);
  EXPECT_NEAR(f2.q, f1.q, 1e-12);
  EXPECT_NEAR(f2.largest_fraction, f1.largest_fraction, 1e-14);
  for (std::size_t k = 0; k < f1.F.size(); ++k) EXPECT_NEAR(f2.F[k], f1.F[k], 1e-14) << k;
  counted["fragments"][2]["count"] = 0.5;
  EXPECT_THROW((void)analyse({counted}, FitOptions{}), sand::Error);
}
