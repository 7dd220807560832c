// Tests of the sphere renderer: the PNG is read back with cairo and checked pixel by pixel
// against geometry worked out by hand (disc radius, positions, occlusion, circles, layout).
#include <cairo.h>
#include <gtest/gtest.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <vector>

#include "png_reader.hpp"
#include "sand/core/error.hpp"
#include "sand/core/rng.hpp"
#include "sand/render/render.hpp"
#include "sand/render/text.hpp"

namespace sr = sand::render;
using sand::Vec3;
using sr::test::Image;
using sr::test::read_png;
using sr::test::temp_png;

namespace {

constexpr double kA = 6e-5;  // monomer radius [cm] (0.6 um)

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Options for geometry tests: no text, transparent background so alpha = coverage.
sr::RenderOptions bare(int w, int h) {
  sr::RenderOptions o;
  o.width_px = w;
  o.height_px = h;
  o.scale_bar = false;
  o.transparent = true;
  return o;
}

struct Moments {
  double area = 0, cx = 0, cy = 0;
};

// Coverage area [px^2] and centroid [px] of the drawn pixels in [x0, x1) x [y0, y1).
Moments moments(const Image& img, int x0, int y0, int x1, int y1) {
  Moments m;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const double a = img.alpha(x, y);
      m.area += a;
      m.cx += a * (x + 0.5);
      m.cy += a * (y + 0.5);
    }
  }
  if (m.area > 0) {
    m.cx /= m.area;
    m.cy /= m.area;
  }
  return m;
}

std::vector<Vec3> random_ball(std::size_t n, double r, std::uint64_t seed) {
  sand::Rng rng(seed);
  std::vector<Vec3> p;
  while (p.size() < n) {
    const Vec3 v{rng.uniform(-r, r), rng.uniform(-r, r), rng.uniform(-r, r)};
    if (sand::norm(v) <= r) p.push_back(v);
  }
  return p;
}

// Removes the temporary pictures when the test program ends.
class TempDirCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(std::filesystem::path(temp_png("x")).parent_path(), ec);
    cairo_debug_reset_static_data();  // frees cairo's font caches, so leak checkers stay quiet
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new TempDirCleanup);

}  // namespace

TEST(Render, WritesAValidPngOfTheRequestedSize) {
  const std::string path = temp_png("valid");
  sr::RenderOptions o;
  o.width_px = 320;
  o.height_px = 240;
  o.caption = "\\phi_\\sigma = 0.155";
  sr::render_png({{0, 0, 0}, {2 * kA, 0, 0}, {0, 2 * kA, 0}}, kA, {}, o, path);
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(file_bytes(path).substr(1, 3), "PNG");
  const Image img = read_png(path);
  ASSERT_TRUE(img.ok);
  EXPECT_EQ(img.width, 320);
  EXPECT_EQ(img.height, 240);
}

TEST(Render, SphereIsADiscOfTheProjectedRadius) {
  // Fixed field of view: half of the shorter side (200 px) is 4 a, so a = 50 px.
  for (const double px_per_a : {50.0, 20.0}) {
    sr::RenderOptions o = bare(400, 600);
    o.half_extent = 200.0 / px_per_a * kA;
    const std::string path = temp_png("disc");
    sr::render_png({{3e-4, -2e-4, 7e-4}}, kA, {}, o, path);
    const Image img = read_png(path);
    ASSERT_TRUE(img.ok);
    const Moments m = moments(img, 0, 0, img.width, img.height);
    const double r = std::sqrt(m.area / std::numbers::pi);
    EXPECT_NEAR(r, px_per_a, 1.0) << "disc radius [px]";
    // A lone sphere is its own centre of mass: centred in the picture (no caption, no bar).
    EXPECT_NEAR(m.cx, 200.0, 0.5);
    EXPECT_NEAR(m.cy, 300.0, 0.5);
    EXPECT_EQ(img.at(200, 300).a, 255);                                 // inside: opaque
    EXPECT_EQ(img.at(200, 300 - static_cast<int>(px_per_a) - 2).a, 0);  // just outside: background
    EXPECT_EQ(img.at(0, 0).a, 0);
  }
}

TEST(Render, SpheresAppearWhereTheyProject) {
  // Two spheres along +x (screen right) and +y (screen up), view along -z, 1 a = 25 px.
  sr::RenderOptions o = bare(400, 400);
  o.half_extent = 8 * kA;
  const double ppa = 200.0 / 8.0;
  // Centre of mass of {(0,0,0), (4a,0,0), (0,4a,0)} is (4a/3, 4a/3, 0).
  const std::string path = temp_png("where");
  sr::render_png({{0, 0, 0}, {4 * kA, 0, 0}, {0, 4 * kA, 0}}, kA, {}, o, path);
  const Image img = read_png(path);
  const double cx = 200 - 4.0 / 3 * ppa, cy = 200 + 4.0 / 3 * ppa;  // image y grows downwards
  EXPECT_EQ(img.at(static_cast<int>(cx), static_cast<int>(cy)).a, 255);
  EXPECT_EQ(img.at(static_cast<int>(cx + 4 * ppa), static_cast<int>(cy)).a, 255);
  EXPECT_EQ(img.at(static_cast<int>(cx), static_cast<int>(cy - 4 * ppa)).a, 255);
  EXPECT_EQ(img.at(static_cast<int>(cx + 4 * ppa), static_cast<int>(cy - 4 * ppa)).a, 0);  // empty corner
  const Moments m = moments(img, 0, 0, 400, 400);
  EXPECT_NEAR(m.area, 3 * std::numbers::pi * ppa * ppa, 3 * 2 * std::numbers::pi * ppa * 0.5);
}

TEST(Render, NearerSphereHidesTheOneBehind) {
  // Red sphere at z = +a (nearer a viewer looking along -z), blue one at z = 0, shifted by a in x.
  sr::RenderOptions o = bare(300, 300);
  o.palette = {{1, 0, 0}, {0, 0, 1}};
  o.rim_line = false;
  o.half_extent = 4 * kA;
  const std::vector<Vec3> c{{0, 0, 0}, {kA, 0, kA}};
  const std::vector<int> labels{1, 0};  // blue, red
  const double ppa = 150.0 / 4.0;
  // Centre of mass at x = a/2: the blue centre is at 150 - ppa/2, the red at 150 + ppa/2; the
  // overlap's midpoint is the picture centre.
  const auto red = [](const sr::test::Pixel& p) { return p.r > p.b + 60; };
  const auto blue = [](const sr::test::Pixel& p) { return p.b > p.r + 60; };
  {
    const std::string path = temp_png("near");
    sr::render_png(c, kA, labels, o, path);
    const Image img = read_png(path);
    EXPECT_TRUE(red(img.at(150, 150))) << "the nearer (red) sphere covers the overlap";
    EXPECT_TRUE(blue(img.at(static_cast<int>(150 - 1.2 * ppa), 150))) << "the blue one shows beside it";
    // Input order does not matter: the same picture.
    const std::string path2 = temp_png("near-swapped");
    sr::render_png({c[1], c[0]}, kA, {labels[1], labels[0]}, o, path2);
    EXPECT_EQ(file_bytes(path), file_bytes(path2));
  }
  {
    // Looking along +z instead, the blue sphere is the nearer one (and x is mirrored).
    o.view_dir = {0, 0, 1};
    const std::string path = temp_png("far");
    sr::render_png(c, kA, labels, o, path);
    const Image img = read_png(path);
    EXPECT_TRUE(blue(img.at(150, 150))) << "now the blue sphere covers the overlap";
  }
}

TEST(Render, BackgroundWhiteOrTransparent) {
  sr::RenderOptions o;
  o.width_px = o.height_px = 100;
  const std::string p1 = temp_png("white"), p2 = temp_png("clear");
  sr::render_png({{0, 0, 0}}, kA, {}, o, p1);
  o.transparent = true;
  sr::render_png({{0, 0, 0}}, kA, {}, o, p2);
  const Image white = read_png(p1), clear = read_png(p2);
  const auto px = white.at(2, 50);
  EXPECT_EQ(px.a, 255);
  EXPECT_EQ(px.r, 255);
  EXPECT_EQ(px.g, 255);
  EXPECT_EQ(px.b, 255);
  EXPECT_EQ(clear.at(2, 50).a, 0);
  EXPECT_EQ(clear.at(50, 50).a, 255);  // the sphere
}

TEST(Render, FitKeepsEverySphereInsideTheMargin) {
  // Elongated along x: the fit is set by x, so the drawn extent touches the margins in x.
  sr::RenderOptions o = bare(500, 500);
  o.margin = 0.1;
  const std::vector<Vec3> c{{-10 * kA, 0, 0}, {0, 0, 0}, {10 * kA, kA, 0}, {4 * kA, -2 * kA, 3 * kA}};
  const std::string path = temp_png("fit");
  sr::render_png(c, kA, {}, o, path);
  const Image img = read_png(path);
  int xmin = img.width, xmax = -1, ymin = img.height, ymax = -1;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (img.at(x, y).a > 0) {
        xmin = std::min(xmin, x);
        xmax = std::max(xmax, x);
        ymin = std::min(ymin, y);
        ymax = std::max(ymax, y);
      }
    }
  }
  const int m = 50;  // 10 % of 500 px
  EXPECT_GE(xmin, m - 1);
  EXPECT_LE(xmax, 500 - m);
  EXPECT_GE(ymin, m - 1);
  EXPECT_LE(ymax, 500 - m);
  // Centre of mass x = a, so the left sphere sets the scale: its outer edge, 12 a left of the
  // centre of mass, lies on the left margin, 200 px from the centre.
  EXPECT_NEAR(xmin, m, 1.0);
  const double ppc = sr::pixels_per_cm(c, kA, o);
  EXPECT_NEAR(ppc * 12 * kA, 200.0, 1e-9);
  EXPECT_NEAR(xmax + 1, 250 + ppc * 10 * kA, 1.0);  // the right sphere's edge, 10 a right
  EXPECT_NEAR(sr::fitted_half_extent(c, kA, o), 250.0 / ppc, 1e-15);
}

TEST(Render, OuterAndProjectedRadiusCircles) {
  // Spheres at +-3a on x: R_out = 3a + a = 4a about the centre of mass (the origin).
  sr::RenderOptions o = bare(400, 400);
  o.transparent = false;
  o.half_extent = 6 * kA;  // 1 a = 200/6 px
  o.draw_r_out = true;
  o.draw_r_sigma = true;
  o.r_sigma = 2.5 * kA;
  const double ppa = 200.0 / 6.0;
  const std::string path = temp_png("circles");
  sr::render_png({{-3 * kA, 0, 0}, {3 * kA, 0, 0}}, kA, {}, o, path);
  const Image img = read_png(path);
  // Straight up from the centre (no spheres there) the R_out circle is black, R_sigma grey.
  const int y_out = static_cast<int>(std::floor(200 - 4 * ppa));
  const int y_sig = static_cast<int>(std::floor(200 - 2.5 * ppa));
  const auto dark = [&](int y) {
    int best = 255;
    for (int dy = -1; dy <= 1; ++dy) best = std::min(best, img.at(200, y + dy).g);
    return best;
  };
  EXPECT_LT(dark(y_out), 60) << "black R_out circle";
  EXPECT_GT(dark(y_sig), 90) << "grey, not black, R_sigma circle";
  EXPECT_LT(dark(y_sig), 200) << "R_sigma circle drawn";
  EXPECT_EQ(img.at(200, y_out + 6).g, 255);  // between the circles: background
  EXPECT_EQ(img.at(200, y_out - 6).g, 255);  // outside: background
  EXPECT_EQ(img.at(200, 200).g, 255);        // the centre of mass between the spheres: background
}

TEST(Render, ViewDirectionRotatesThePicture) {
  // A chain along z seen along -z is one disc; seen along x it is a row of discs.
  std::vector<Vec3> chain;
  for (int i = 0; i < 5; ++i) chain.push_back({0, 0, 2 * i * kA});
  sr::RenderOptions o = bare(400, 400);
  o.half_extent = 6 * kA;
  const double ppa = 200.0 / 6.0;
  const std::string p1 = temp_png("end-on"), p2 = temp_png("side-on");
  sr::render_png(chain, kA, {}, o, p1);
  o.view_dir = {1, 0, 0};
  o.up = {1, 0, 0};  // parallel to the view: the library falls back to +z as up
  sr::render_png(chain, kA, {}, o, p2);
  const double disc = std::numbers::pi * ppa * ppa;
  const Moments end_on = moments(read_png(p1), 0, 0, 400, 400);
  const Moments side_on = moments(read_png(p2), 0, 0, 400, 400);
  EXPECT_NEAR(end_on.area, disc, 2 * std::numbers::pi * ppa);
  EXPECT_NEAR(side_on.area, 5 * disc, 5 * 2 * std::numbers::pi * ppa);
  // With up = +z the chain runs vertically, centred.
  EXPECT_NEAR(side_on.cx, 200.0, 0.5);
  EXPECT_NEAR(side_on.cy, 200.0, 0.5);
}

TEST(Render, SameInputSameBytes) {
  const auto c = random_ball(200, 20 * kA, 7);
  std::vector<int> labels(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) labels[i] = static_cast<int>(i % 4);
  sr::RenderOptions o;
  o.width_px = o.height_px = 300;
  o.caption = "test";
  o.draw_r_out = true;
  const std::string p1 = temp_png("det"), p2 = temp_png("det");
  sr::render_png(c, kA, labels, o, p1);
  sr::render_png(c, kA, labels, o, p2);
  EXPECT_EQ(file_bytes(p1), file_bytes(p2));
}

// The renderer's cost, not the machine's load: this thread's CPU time, which a busy machine
// does not stretch as it stretches the wall time (a wall-time bound failed under load).
static double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

TEST(Render, ThousandSpheresTakeWellUnderASecondOfCpu) {
  const auto c = random_ball(1000, 14 * kA, 3);
  sr::RenderOptions o;
  o.draw_r_out = true;
  o.caption = "N = 1000";
  const std::string path = temp_png("speed");
  const double c0 = thread_cpu_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  sr::render_png(c, kA, {}, o, path);
  const double cpu = thread_cpu_seconds() - c0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("cpu_seconds_1000_spheres_800px", std::to_string(cpu));
  RecordProperty("wall_seconds_1000_spheres_800px", std::to_string(wall));
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "timing not checked in a sanitizer build (" << cpu << " s)";
#else
  EXPECT_GT(cpu, 0.0);
  EXPECT_LT(cpu, 1.0) << "wall " << wall << " s";
#endif
}

TEST(Render, Panels) {
  // A lone sphere and a wide pair; 2 columns -> 2 rows, the fourth cell empty.
  sr::Scene one{{{0, 0, 0}}, kA, {}, bare(100, 100)};
  sr::Scene pair{{{-9 * kA, 0, 0}, {9 * kA, 0, 0}}, kA, {0, 1}, bare(100, 100)};
  sr::PanelLayout lay;
  lay.columns = 2;
  lay.panel_width_px = 200;
  lay.panel_height_px = 160;
  lay.gap_px = 10;
  lay.frame = false;
  lay.transparent = true;
  const std::string path = temp_png("panels");
  sr::render_panels({one, pair, one}, lay, path);
  const Image img = read_png(path);
  ASSERT_TRUE(img.ok);
  EXPECT_EQ(img.width, 2 * 200 + 3 * 10);
  EXPECT_EQ(img.height, 2 * 160 + 3 * 10);
  // Panel origins: (10, 10), (220, 10), (10, 180), (220, 180).
  EXPECT_EQ(img.at(10 + 100, 10 + 80).a, 255);              // the lone sphere, centred in its panel
  EXPECT_EQ(img.at(220 + 100, 10 + 80).a, 0);               // between the pair
  EXPECT_EQ(img.at(10 + 100, 180 + 80).a, 255);             // third panel
  EXPECT_EQ(moments(img, 220, 180, 420, 340).area, 0.0);    // fourth cell empty
  EXPECT_EQ(moments(img, 0, 0, 10, img.height).area, 0.0);  // the gap
  // Own scale: the lone sphere fills its panel's free height; common scale: it is drawn at the
  // pair's scale (the same disc size as the pair's spheres).
  sr::RenderOptions panel_opt = bare(200, 160);
  const double own = sr::pixels_per_cm(one.centres, kA, panel_opt) * kA;
  const double shared = sr::pixels_per_cm(pair.centres, kA, panel_opt) * kA;
  EXPECT_NEAR(std::sqrt(moments(img, 10, 10, 210, 170).area / std::numbers::pi), own, 1.0);
  lay.common_scale = true;
  const std::string path2 = temp_png("panels-common");
  sr::render_panels({one, pair, one}, lay, path2);
  const Image img2 = read_png(path2);
  EXPECT_NEAR(std::sqrt(moments(img2, 10, 10, 210, 170).area / std::numbers::pi), shared, 1.0);
  EXPECT_NEAR(std::sqrt(moments(img2, 220, 10, 420, 170).area / (2 * std::numbers::pi)), shared, 1.0);
}

TEST(Render, BadInputThrowsSandError) {
  sr::RenderOptions o;
  const std::vector<Vec3> c{{0, 0, 0}};
  const std::string ok = temp_png("bad");
  EXPECT_THROW(sr::render_png(c, kA, {}, o, "/nonexistent-dir-of-sand/x.png"), sand::Error);
  EXPECT_THROW(sr::render_png(c, 0.0, {}, o, ok), sand::Error);
  EXPECT_THROW(sr::render_png(c, -kA, {}, o, ok), sand::Error);
  EXPECT_THROW(sr::render_png({{0, NAN, 0}}, kA, {}, o, ok), sand::Error);
  EXPECT_THROW(sr::render_png(c, kA, {0, 1}, o, ok), sand::Error);
  sr::RenderOptions bad = o;
  bad.width_px = 0;
  EXPECT_THROW(sr::render_png(c, kA, {}, bad, ok), sand::Error);
  bad = o;
  bad.view_dir = {0, 0, 0};
  EXPECT_THROW(sr::render_png(c, kA, {}, bad, ok), sand::Error);
  bad = o;
  bad.draw_r_sigma = true;  // r_sigma left at 0
  EXPECT_THROW(sr::render_png(c, kA, {}, bad, ok), sand::Error);
  EXPECT_THROW(sr::render_panels({}, {}, ok), sand::Error);
  try {
    sr::render_png(c, kA, {}, o, "/nonexistent-dir-of-sand/x.png");
  } catch (const sand::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir-of-sand/x.png"), std::string::npos);
  }
}

TEST(RenderText, MarkupRuns) {
  const auto runs = sr::parse_markup("\\phi_\\sigma = 0.155");
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].text, "φ");
  EXPECT_EQ(runs[0].level, 0);
  EXPECT_EQ(runs[1].text, "σ");
  EXPECT_EQ(runs[1].level, -1);
  EXPECT_EQ(runs[2].text, " = 0.155");
  const auto r2 = sr::parse_markup("R_{out} x^2 \\unknown");
  ASSERT_EQ(r2.size(), 5u);
  EXPECT_EQ(r2[1].text, "out");
  EXPECT_EQ(r2[1].level, -1);
  EXPECT_EQ(r2[2].text, " x");
  EXPECT_EQ(r2[3].level, 1);
  EXPECT_EQ(r2[3].text, "2");
  EXPECT_EQ(sr::parse_markup("x^2 \\unknown").back().text, " \\unknown");
  EXPECT_EQ(sr::parse_markup("t = 3 \\mus").back().text, "t = 3 μs");
  EXPECT_EQ(sr::parse_markup("\\Sigma\\sigma").back().text, "Σσ");
}

TEST(Render, ScaleBarHasTheStatedLength) {
  // 1 a = 0.6 um = 20 px, so a 5 um bar is 5/0.6 * 20 px long; it sits on the bottom margin.
  sr::RenderOptions o;
  o.width_px = o.height_px = 400;
  o.half_extent = 10 * kA;
  o.scale_bar_um = 5;
  o.margin = 0.05;  // 20 px
  const std::string path = temp_png("bar");
  sr::render_png({{0, 0, 0}}, kA, {}, o, path);
  const Image img = read_png(path);
  const int y = 400 - 20 - 1;  // the bar's lowest row
  int black = 0, last = -1;
  for (int x = 0; x < 400; ++x) {
    if (img.at(x, y).g < 128) {
      ++black;
      last = x;
    }
  }
  EXPECT_NEAR(black, 5.0 / 0.6 * 20.0, 1.0);
  EXPECT_GT(last, 400 - 20 - 0.2 * 0.04 * 400 - 2);  // right-aligned at the margin
}

TEST(Render, DepthCueFadesFarSpheres) {
  // Two equal spheres side by side, the right one 6a farther from a viewer looking along -z.
  sr::RenderOptions o = bare(300, 200);
  o.transparent = false;
  o.half_extent = 5 * kA;
  const std::vector<Vec3> c{{-2 * kA, 0, 0}, {2 * kA, 0, -6 * kA}};
  const double ppa = 100.0 / 5.0;
  const auto lum = [](const sr::test::Pixel& p) { return p.r + p.g + p.b; };
  const std::string p1 = temp_png("cue"), p2 = temp_png("nocue");
  sr::render_png(c, kA, {}, o, p1);
  o.depth_cue = 0;
  sr::render_png(c, kA, {}, o, p2);
  const Image cue = read_png(p1), flat = read_png(p2);
  const int yc = 100, xl = static_cast<int>(150 - 2 * ppa), xr = static_cast<int>(150 + 2 * ppa);
  EXPECT_EQ(lum(flat.at(xl, yc)), lum(flat.at(xr, yc))) << "no cue: equal spheres look equal";
  EXPECT_EQ(lum(cue.at(xl, yc)), lum(flat.at(xl, yc))) << "the nearest sphere is not faded";
  // The farthest is blended 30 % towards white.
  const auto f = flat.at(xr, yc), g = cue.at(xr, yc);
  EXPECT_NEAR(g.r, f.r + 0.3 * (255 - f.r), 2.0);
  EXPECT_NEAR(g.b, f.b + 0.3 * (255 - f.b), 2.0);
}

TEST(Render, FitOnTheLabelledSpheresOnly) {
  // Two labelled spheres at x = 0 and 2a (touching), one unlabelled sphere far away at x = 60a.
  const std::vector<Vec3> c{{0, 0, 0}, {2 * kA, 0, 0}, {60 * kA, 0, 0}};
  const std::vector<int> labels{0, 0, -1};
  sr::RenderOptions o = bare(400, 400);
  o.margin = 0.1;  // 40 px: the free half width is 160 px
  o.fit_labelled_only = true;
  // The focus set is the pair, centred at x = a, extending 2a either side: 2a = 160 px.
  const double ppc = sr::pixels_per_cm(c, kA, o, labels);
  EXPECT_NEAR(ppc * 2 * kA, 160.0, 1e-9);
  const std::string path = temp_png("focus");
  sr::render_png(c, kA, labels, o, path);
  const Moments m = moments(read_png(path), 0, 0, 400, 400);
  const double rp = 80.0;  // a in px
  EXPECT_NEAR(m.area, 2 * std::numbers::pi * rp * rp, 2 * 2 * std::numbers::pi * rp * 0.5);
  EXPECT_NEAR(m.cx, 200.0, 0.5);  // the pair's centre in the middle; the far sphere is outside
  // Without the option (or without any label >= 0) all three spheres are fitted.
  o.fit_labelled_only = false;
  const double all = sr::pixels_per_cm(c, kA, o, labels);
  EXPECT_NEAR(all * (61 * kA - 62.0 / 3 * kA), 160.0, 1e-9);  // the far sphere's edge sets it
  o.fit_labelled_only = true;
  EXPECT_DOUBLE_EQ(sr::pixels_per_cm(c, kA, o, {-1, -1, -1}), all);
}
