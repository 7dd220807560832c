// Aggregates read from files for a collision are checked (docs/file-format.md): one connected
// piece, near-contacts of few-digit files closed, overlaps and unequal radii refused.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sand/aggregate/contacts.hpp"
#include "sand/aggregate/generate.hpp"
#include "sand/aggregate/structure.hpp"
#include "sand/collision/setup.hpp"
#include "sand/core/error.hpp"

using namespace sand;

namespace {

const double kA = Material::quartz().radius;  // [cm]

// An xyz file of monomers at x_k * 2a along the x axis (cm), each line printed with `digits`
// significant digits.
std::string write_file(const std::string& stem, const std::vector<Vec3>& centres_in_2a, int digits = 17,
                       std::vector<double> radii = {}) {
  const std::string path = ::testing::TempDir() + stem + ".xyz";
  std::ofstream f(path);
  f << centres_in_2a.size() << "\nProperties=species:S:1:pos:R:3:radius:R:1 units=cm\n";
  for (std::size_t i = 0; i < centres_in_2a.size(); ++i) {
    const Vec3 p = centres_in_2a[i] * (2 * kA);
    const double r = radii.empty() ? kA : radii[i];
    f << fmt::format("Si {:.{}g} {:.{}g} {:.{}g} {:.{}g}\n", p.x, digits, p.y, digits, p.z, digits, r, digits);
  }
  return path;
}

aggregate::Aggregate load(const std::string& path) {
  collision::AggregateSource s;
  s.file = path;
  return collision::load_source(s, Material::quartz(), 1, 1);
}

std::string error_of(const std::string& path) {
  try {
    (void)load(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

int components(const aggregate::Aggregate& agg, double tol) {
  int k = 0;
  for (int c : aggregate::touching_components(agg, tol)) k = std::max(k, c + 1);
  return k;
}

}  // namespace

TEST(InputAggregates, TouchingChainLoadsUnchanged) {
  const std::vector<Vec3> chain = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}};
  const auto agg = load(write_file("chain_exact", chain));
  ASSERT_EQ(agg.size(), 4u);
  for (std::size_t i = 0; i < chain.size(); ++i) EXPECT_EQ(agg.positions[i].x, chain[i].x * 2 * kA);
  EXPECT_EQ(components(agg, collision::kBondTolerance), 1);
}

TEST(InputAggregates, NearContactsAreClosedToTouching) {
  // gaps of 3e-6 and 5e-5 of a diameter: beyond the bonding tolerance, within the snap tolerance
  const std::vector<Vec3> chain = {{0, 0, 0}, {1 + 3e-6, 0, 0}, {2 + 3e-6 + 5e-5, 0, 0}, {2 + 3e-6 + 5e-5, 1, 0}};
  const std::string path = write_file("chain_gaps", chain);
  aggregate::Aggregate raw = aggregate::read_xyz(path);
  EXPECT_EQ(components(raw, collision::kBondTolerance), 3);  // the set-up alone would bond only one pair
  const auto agg = load(path);
  EXPECT_EQ(components(agg, collision::kBondTolerance), 1);
  // the closed pairs touch, and nothing moved by more than the gaps
  EXPECT_NEAR(norm(agg.positions[1] - agg.positions[0]), 2 * kA, 2 * kA * 1e-6);
  EXPECT_NEAR(norm(agg.positions[2] - agg.positions[1]), 2 * kA, 2 * kA * 1e-6);
  for (std::size_t i = 0; i < chain.size(); ++i) EXPECT_LT(norm(agg.positions[i] - raw.positions[i]), 1e-4 * 2 * kA);
}

TEST(InputAggregates, SixDigitFileOfAGeneratedAggregateIsOnePiece) {
  aggregate::GeneratorSpec g;
  g.method = "tpca";
  g.n = 60;
  g.seed = 4;
  g.monomer_radius = kA;
  const aggregate::Aggregate made = aggregate::generate(g);
  std::vector<Vec3> centres;
  for (const auto& p : made.positions) centres.push_back(p / (2 * kA));
  const std::string path = write_file("tpca_6digits", centres, 6);
  const aggregate::Aggregate raw = aggregate::read_xyz(path);
  aggregate::Aggregate snapped = raw;
  const auto rep = aggregate::snap_near_contacts(snapped, collision::kSnapTolerance, collision::kBondTolerance);
  EXPECT_EQ(rep.components, 1);
  EXPECT_GT(rep.snapped, 0u);  // 6 digits do open gaps beyond the bonding tolerance
  EXPECT_TRUE(rep.converged);
  EXPECT_LT(rep.largest_gap, 1e-4);
  EXPECT_EQ(components(load(path), collision::kBondTolerance), 1);
  EXPECT_EQ(components(snapped, collision::kBondTolerance), 1);
  // the contacts of the generated aggregate all survive
  EXPECT_EQ(aggregate::measure(snapped).contacts, aggregate::measure(made).contacts);
}

TEST(InputAggregates, SeparatePiecesAreRefusedWithTheirCount) {
  const std::vector<Vec3> two = {{0, 0, 0}, {1, 0, 0}, {5, 0, 0}, {6, 0, 0}, {6, 3, 0}};
  const std::string msg = error_of(write_file("pieces", two));
  EXPECT_NE(msg.find("3 separate pieces"), std::string::npos) << msg;
  EXPECT_NE(msg.find("pieces.xyz"), std::string::npos) << msg;
  // a gap just beyond the snap tolerance is another piece too
  const std::string gap = error_of(write_file("gap_2e-4", {{0, 0, 0}, {1 + 2e-4, 0, 0}}));
  EXPECT_NE(gap.find("2 separate pieces"), std::string::npos) << gap;
}

TEST(InputAggregates, OverlapsAndUnequalRadiiAreRefused) {
  const std::string overlap = error_of(write_file("overlap", {{0, 0, 0}, {0.9, 0, 0}}));
  EXPECT_NE(overlap.find("overlaps monomer 1"), std::string::npos) << overlap;
  const std::string radii = error_of(write_file("radii", {{0, 0, 0}, {1, 0, 0}}, 17, {kA, 1.01 * kA}));
  EXPECT_NE(radii.find("differs from the first"), std::string::npos) << radii;
  const std::string negative = error_of(write_file("negative", {{0, 0, 0}}, 17, {-kA}));
  EXPECT_NE(negative.find("not positive"), std::string::npos) << negative;
  const std::string other = error_of(write_file("other_radius", {{0, 0, 0}, {2, 0, 0}}, 17, {2 * kA, 2 * kA}));
  EXPECT_NE(other.find("differs from the material"), std::string::npos) << other;
}
