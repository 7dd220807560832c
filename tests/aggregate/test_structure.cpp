// Structure measures against cases with a known answer: one sphere, two touching spheres, straight
// chains (exact orientation average), a compact cluster against brute-force Monte Carlo, the
// pixel method's Steiner-formula bias, R_out / R_g of simple shapes, and the accuracy of the
// orientation average vs the number of directions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "sand/aggregate/generate.hpp"
#include "sand/aggregate/structure.hpp"
#include "sand/core/error.hpp"
#include "sand/core/rng.hpp"

namespace sa = sand::aggregate;
using sand::Vec3;
constexpr double kPi = std::numbers::pi;

namespace {

sa::Aggregate chain(std::size_t n, double a = 6e-5, Vec3 axis = {1, 0, 0}) {
  sa::Aggregate g;
  g.monomer_radius = a;
  for (std::size_t i = 0; i < n; ++i) g.positions.push_back(static_cast<double>(i) * 2.0 * a * sand::normalized(axis));
  return g;
}

/// Exact orientation average for a straight chain of touching spheres: sigma / (N pi a^2) =
/// 1/N + (1 - 1/N) 8/(3 pi) (the isotropic mean of pi - lens(2a sin(theta)) is 8/3 a^2).
double chain_sigma(std::size_t n, double a) {
  const double N = static_cast<double>(n);
  return N * kPi * a * a * (1.0 / N + (1.0 - 1.0 / N) * 8.0 / (3.0 * kPi));
}

/// Area of the lens where two discs of radius a overlap when their centre distance is
/// s = 2a cos(psi): a^2 (2 psi - sin 2 psi) (psi = half the lens angle).
double lens_of_half_angle(double psi, double a) { return a * a * (2 * psi - std::sin(2 * psi)); }

}  // namespace

TEST(ProjectedArea, OneSphereIsPiASquared) {
  const sa::Aggregate one = chain(1, 3e-5);
  for (const Vec3 d : {Vec3{0, 0, 1}, Vec3{1, 2, 3}, Vec3{-0.3, 0.1, 0.01}})
    EXPECT_NEAR(sa::projected_area_exact(one, d), kPi * 9e-10, 1e-14 * 9e-10);
  const sa::Structure s = sa::measure(one);
  EXPECT_NEAR(s.sigma, kPi * 9e-10, 1e-12 * 9e-10);
  EXPECT_NEAR(s.phi_sigma, 1.0, 1e-12);
  EXPECT_NEAR(s.r_out, 3e-5, 1e-18);
  EXPECT_EQ(s.r_g, 0.0);
  EXPECT_EQ(s.coordination, 0.0);
}

TEST(ProjectedArea, TwoTouchingSpheresPerDirectionAndAveraged) {
  const double a = 6e-5;
  const sa::Aggregate two = chain(2, a, {1, 1, 0});
  const Vec3 axis = sand::normalized(Vec3{1, 1, 0});
  for (const Vec3 d : {Vec3{0, 0, 1}, Vec3{1, 1, 0.2}, Vec3{1, 0, 0}, Vec3{0.3, -0.2, 0.9}, Vec3{1, 1, 1e-3}}) {
    const Vec3 u = sand::normalized(d);
    // projected distance 2a sin(t), t = angle(axis, d): psi = pi/2 - t, computed without cancellation
    const double psi = std::atan2(std::abs(sand::dot(axis, u)), sand::norm(sand::cross(axis, u)));
    const double expect = 2 * kPi * a * a - lens_of_half_angle(psi, a);
    EXPECT_NEAR(sa::projected_area_exact(two, d), expect, 1e-12 * expect);
  }
  const sa::Structure s = sa::measure(two);
  EXPECT_NEAR(s.sigma / chain_sigma(2, a), 1.0, 1e-3);
  EXPECT_NEAR(s.r_out, 2 * a, 1e-15);
  EXPECT_NEAR(s.r_g, a, 1e-15);
  EXPECT_DOUBLE_EQ(s.coordination, 1.0);
}

TEST(ProjectedArea, StraightChainsMatchTheExactAverage) {
  const double a = 6e-5;
  for (const std::size_t n : {3u, 10u, 100u}) {
    const sa::Structure s = sa::measure(chain(n, a, {0.2, 0.5, -1}), {.orientations = 256});
    EXPECT_NEAR(s.sigma / chain_sigma(n, a), 1.0, 5e-3) << "N = " << n;  // the 0.5% target at 256 directions
  }
  // R_g and R_out of a chain of 3: sqrt(8/3) a and 3 a
  const sa::Structure s3 = sa::measure(chain(3, a), {.orientations = 8});
  EXPECT_NEAR(s3.r_g, std::sqrt(8.0 / 3.0) * a, 1e-15);
  EXPECT_NEAR(s3.r_out, 3 * a, 1e-15);
}

TEST(ProjectedArea, CompactClusterAgreesWithBruteForceMonteCarlo) {
  // A compact cluster (BAM2, N = 150) seen along a few directions; hit-or-miss points in the
  // bounding square, each tested against every disc.
  sa::GeneratorSpec spec;
  spec.method = "bam2";
  spec.n = 150;
  spec.seed = 9;
  spec.monomer_radius = 1.0;
  const sa::Aggregate g = sa::generate(spec);
  sand::Rng rng(99);
  for (int k = 0; k < 3; ++k) {
    const Vec3 d = rng.unit_vector();
    const double exact = sa::projected_area_exact(g, d);
    Vec3 e1, e2;
    const Vec3 t = std::abs(d.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    e1 = sand::normalized(sand::cross(d, t));
    e2 = sand::cross(d, e1);
    std::vector<double> u, v;
    double lo_u = INFINITY, hi_u = -INFINITY, lo_v = INFINITY, hi_v = -INFINITY;
    for (const auto& p : g.positions) {
      u.push_back(sand::dot(p, e1));
      v.push_back(sand::dot(p, e2));
      lo_u = std::min(lo_u, u.back() - 1); hi_u = std::max(hi_u, u.back() + 1);
      lo_v = std::min(lo_v, v.back() - 1); hi_v = std::max(hi_v, v.back() + 1);
    }
    const int m = 200000;
    int hits = 0;
    for (int i = 0; i < m; ++i) {
      const double x = rng.uniform(lo_u, hi_u), y = rng.uniform(lo_v, hi_v);
      for (std::size_t j = 0; j < u.size(); ++j)
        if ((x - u[j]) * (x - u[j]) + (y - v[j]) * (y - v[j]) < 1.0) { ++hits; break; }
    }
    const double box = (hi_u - lo_u) * (hi_v - lo_v);
    const double p = static_cast<double>(hits) / m;
    const double mc = p * box, err = box * std::sqrt(p * (1 - p) / m);
    EXPECT_NEAR(exact, mc, 4 * err) << "direction " << k;
  }
}

TEST(ProjectedArea, PixelMethodFollowsTheSteinerFormulaAndConverges) {
  // A pixel of side h is counted iff its centre lies in the disc grown by the pixel square, whose
  // area is pi a^2 + 4 a h + h^2: the mean over random grid offsets.
  const double a = 1.0;
  for (const double h : {0.05, 0.2, 0.5}) {
    const sa::Structure s = sa::measure(chain(1, a), {.orientations = 2000, .area_method = "pixel", .pixel_size = h});
    EXPECT_NEAR(s.sigma / (kPi + 4 * h + h * h), 1.0, 0.01) << "h = " << h;
  }
  // On an aggregate it overestimates the exact value and converges to it as h -> 0.
  const sa::Aggregate g = sa::generate({.method = "tpca", .n = 200, .df = 2.0, .kf = 1.6, .monomer_radius = 1.0, .seed = 4});
  const double exact = sa::measure(g, {.orientations = 32}).sigma;
  double prev = INFINITY;
  for (const double h : {0.4, 0.1, 0.025}) {
    const double pix = sa::measure(g, {.orientations = 32, .area_method = "pixel", .pixel_size = h}).sigma;
    EXPECT_GT(pix, exact);
    EXPECT_LT(pix, prev);
    prev = pix;
  }
  EXPECT_NEAR(prev / exact, 1.0, 0.04);
  EXPECT_THROW((void)sa::measure(g, {.area_method = "lasers"}), sand::Error);
}

TEST(OrientationAverage, AccuracyVersusDirections) {
  // sigma from K quasi-uniform directions against K = 4096, for a fluffy and a compact aggregate:
  // the 0.5 % target is met from K = 64 on; 256 (the default) is well inside it.
  for (const double df : {1.5, 2.5}) {
    const sa::Aggregate g = sa::generate({.method = "tpca", .n = 150, .df = df, .kf = 1.6, .seed = 8});
    const double ref = sa::measure(g, {.orientations = 4096}).sigma;
    for (const std::size_t k : {64u, 256u}) {
      for (const std::uint64_t seed : {1u, 2u, 3u}) {
        const double s = sa::measure(g, {.orientations = k, .seed = seed}).sigma;
        EXPECT_NEAR(s / ref, 1.0, 5e-3) << "D_f = " << df << " K = " << k << " seed " << seed;
      }
    }
  }
}

TEST(Structure, ComponentsAndDeterminism) {
  sa::Aggregate g = chain(3);
  g.positions.push_back({1.0, 1.0, 1.0});  // far away
  const auto c = sa::touching_components(g);
  EXPECT_EQ(c, (std::vector<int>{0, 0, 0, 1}));
  const sa::Aggregate t = sa::generate({.method = "pca", .n = 300, .seed = 2});
  const sa::Structure s1 = sa::measure(t, {.seed = 5}), s2 = sa::measure(t, {.seed = 5});
  EXPECT_EQ(s1.sigma, s2.sigma);
  EXPECT_THROW((void)sa::measure(sa::Aggregate{}), sand::Error);
}

TEST(Structure, BallisticPcaFollowsMinatoFit) {
  // Minato et al. 2006 eq. A.2 for BPCA (N > 16): G = sigma/(N pi a^2) = 4.27 N^-0.315 exp(-1.74 N^-0.243);
  // mean of 4 seeds within 6 % (their fit is good to a few %).
  const std::size_t n = 500;
  double g = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const sa::Aggregate t = sa::generate({.method = "pca", .n = n, .seed = seed});
    g += sa::measure(t, {.orientations = 64}).sigma / (static_cast<double>(n) * kPi * t.monomer_radius * t.monomer_radius) / 4;
  }
  const double N = static_cast<double>(n);
  const double minato = 4.27 * std::pow(N, -0.315) * std::exp(-1.74 * std::pow(N, -0.243));
  EXPECT_NEAR(g / minato, 1.0, 0.06);
}

TEST(Structure, PhiSigmaOrdersAsPublished) {
  // phi_sigma grows with D_f at fixed N and k_f; BPCA phi_sigma falls with N (Minato 2006:
  // 0.234 at N = 100, 0.153 at N = 1000); BAM2 is more compact than BAM1, which is more compact
  // than BPCA (more contacts per arrival). Means of 2 seeds, 64 directions.
  auto phi = [](sand::aggregate::GeneratorSpec s) {
    double m = 0;
    for (std::uint64_t seed : {1u, 2u}) {
      s.seed = seed;
      m += sa::measure(sa::generate(s), {.orientations = 64}).phi_sigma / 2;
    }
    return m;
  };
  const double p15 = phi({.method = "tpca", .n = 300, .df = 1.5}), p20 = phi({.method = "tpca", .n = 300, .df = 2.0}),
               p25 = phi({.method = "tpca", .n = 300, .df = 2.5});
  EXPECT_LT(p15, p20);
  EXPECT_LT(p20, p25);
  const double b100 = phi({.method = "pca", .n = 100}), b1000 = phi({.method = "pca", .n = 1000});
  EXPECT_GT(b100, b1000);
  EXPECT_NEAR(b100, 100.0 * std::pow(100.0, -1.5) * std::pow(4.27 * std::pow(100.0, -0.315) * std::exp(-1.74 * std::pow(100.0, -0.243)), -1.5), 0.03);
  const double m1 = phi({.method = "bam1", .n = 300}), m2 = phi({.method = "bam2", .n = 300}), b300 = phi({.method = "pca", .n = 300});
  EXPECT_LT(b300, m1);
  EXPECT_LT(m1, m2);
  // the pixel convention (default h = 0.5 a) sits below the exact value
  const sa::Aggregate g = sa::generate({.method = "pca", .n = 300, .seed = 1});
  const sa::Structure px = sa::measure(g, {.orientations = 64, .area_method = "pixel"});
  EXPECT_DOUBLE_EQ(px.pixel_size, 0.5 * g.monomer_radius);
  EXPECT_EQ(px.area_method, "pixel");
  EXPECT_LT(px.phi_sigma, sa::measure(g, {.orientations = 64}).phi_sigma);
}

TEST(ProjectedArea, HiddenDiscCullingChangesNoBit) {
  // The culled sum skips discs whose circle lies under other discs all round; the arcs it skips
  // would each add exactly nothing, so the area must equal the full computation to the bit, for
  // dense aggregates (most discs hidden), fluffy ones (few) and a stack of coincident discs.
  struct Case { const char* method; std::size_t n; double df; };
  for (const Case c : {Case{"compact", 1500, 0}, Case{"pca", 3000, 0}, Case{"bam2", 1000, 0}, Case{"tpca", 2000, 2.5},
                       Case{"tpca", 1000, 1.5}}) {
    sa::GeneratorSpec spec;
    spec.method = c.method;
    spec.n = c.n;
    spec.seed = 4;
    if (c.df > 0) spec.df = c.df;
    const sa::Aggregate g = sa::generate(spec);
    for (const Vec3& d : sa::orientation_directions(12, 3)) {
      const double culled = sa::projected_area_exact(g, d), full = sa::detail::projected_area_exact_unculled(g, d);
      EXPECT_EQ(culled, full) << c.method << " n " << c.n;
      EXPECT_GT(culled, 0.0);
    }
  }
  sa::Aggregate stack;  // a column seen end on: every disc on top of the first
  stack.monomer_radius = 1.0;
  for (int k = 0; k < 40; ++k) stack.positions.push_back({0.3 * k, 0.0, 2.0 * k});
  for (const Vec3& d : {Vec3{0, 0, 1}, Vec3{0.15, 0, 1}, Vec3{1, 1, 1}})
    EXPECT_EQ(sa::projected_area_exact(stack, d), sa::detail::projected_area_exact_unculled(stack, d));
}

TEST(ProjectedArea, CrowdedRowsOfDiscsMatchTheScallopedStadium) {
  // n unit discs at spacing delta on a line: the union is two half discs and, for each of the
  // n - 1 gaps, the lens-free strip under the nearer circle, 4 F(delta / 2) with
  // F(h) = (h sqrt(1 - h^2) + asin h) / 2 (the area under sqrt(1 - t^2) from 0 to h). Every disc
  // sees all the others within 2a: 29 arcs (the binned sort) and 119 (the crowded fallback);
  // arcs of right-hand neighbours cross the seam at angle 0.
  auto F = [](double h) { return 0.5 * (h * std::sqrt(1.0 - h * h) + std::asin(h)); };
  for (const int n : {30, 120}) {
    const double delta = 1.5 / n;
    sa::Aggregate row;
    row.monomer_radius = 1.0;
    for (int k = 0; k < n; ++k) row.positions.push_back({k * delta, 0.0, 0.0});
    const double expect = kPi + (n - 1) * 4.0 * F(0.5 * delta);
    EXPECT_NEAR(sa::projected_area_exact(row, {0, 0, 1}), expect, 1e-12 * expect) << n;
    // seen along a tilted axis the line shortens by the cosine of the tilt, in the same form
    const double tilt = 0.6, shrunk = delta * std::cos(tilt);
    EXPECT_NEAR(sa::projected_area_exact(row, {std::sin(tilt), 0, std::cos(tilt)}), kPi + (n - 1) * 4.0 * F(0.5 * shrunk),
                1e-12 * expect)
        << n;
  }
  sa::Aggregate stack;  // coincident discs seen end on: one disc
  stack.monomer_radius = 1.0;
  for (int k = 0; k < 40; ++k) stack.positions.push_back({0.3 * k, 0.0, 2.0 * k});
  EXPECT_NEAR(sa::projected_area_exact(stack, {0.15, 0, 1}), kPi, 1e-9);
}
