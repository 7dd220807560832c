#include "sand/render/render.hpp"

#include <cairo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "sand/core/error.hpp"
#include "sand/render/text.hpp"

namespace sand::render {

const std::vector<Rgb>& default_palette() {
  // Okabe & Ito (2008) colour-blind-safe set, most saturated first, then two neutrals.
  static const std::vector<Rgb> palette{
      {0.000, 0.447, 0.698},  // blue
      {0.835, 0.369, 0.000},  // vermillion
      {0.000, 0.620, 0.451},  // bluish green
      {0.902, 0.624, 0.000},  // orange
      {0.337, 0.706, 0.914},  // sky blue
      {0.800, 0.475, 0.655},  // reddish purple
      {0.941, 0.894, 0.259},  // yellow
      {0.550, 0.550, 0.550},  // grey
      {0.600, 0.400, 0.200},  // brown
  };
  return palette;
}

namespace {

constexpr int kMinSide = 16;       // [px]
constexpr int kMaxSide = 16384;    // [px]
constexpr int kMaxCanvas = 32767;  // cairo's limit on an image surface side [px]
constexpr double kUmPerCm = 1e4;

using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using ContextPtr = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;
using PatternPtr = std::unique_ptr<cairo_pattern_t, decltype(&cairo_pattern_destroy)>;

std::string vec_str(const Vec3& v) { return fmt::format("({:g}, {:g}, {:g})", v.x, v.y, v.z); }

struct Frame {
  Vec3 right, up, forward;
};

Frame make_frame(const RenderOptions& opt) {
  if (!is_finite(opt.view_dir) || norm2(opt.view_dir) == 0.0) {
    throw Error("render: view_dir must be finite and non-zero, got " + vec_str(opt.view_dir));
  }
  const Vec3 f = normalized(opt.view_dir);
  Vec3 up_hint = opt.up;
  auto usable = [&f](const Vec3& u) { return is_finite(u) && norm2(u) > 0.0 && norm(cross(f, normalized(u))) > 1e-6; };
  if (!usable(up_hint)) up_hint = Vec3{0, 0, 1};
  if (!usable(up_hint)) up_hint = Vec3{1, 0, 0};
  const Vec3 r = normalized(cross(f, up_hint));
  return {r, cross(r, f), f};
}

void check_side(const char* what, int px) {
  if (px < kMinSide || px > kMaxSide) {
    throw Error(fmt::format("render: {} must be in {}..{} px, got {}", what, kMinSide, kMaxSide, px));
  }
}

void check_scene(const std::vector<Vec3>& centres, double radius, const std::vector<int>& labels,
                 const RenderOptions& opt) {
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw Error(fmt::format("render: radius must be finite and > 0 cm, got {:g}", radius));
  }
  for (std::size_t i = 0; i < centres.size(); ++i) {
    if (!is_finite(centres[i])) {
      throw Error(fmt::format("render: centre {} is not finite: {}", i, vec_str(centres[i])));
    }
  }
  if (!labels.empty() && labels.size() != centres.size()) {
    throw Error(
        fmt::format("render: {} labels for {} centres (give none or one per centre)", labels.size(), centres.size()));
  }
  if (opt.draw_r_sigma && !(opt.r_sigma > 0.0 && std::isfinite(opt.r_sigma))) {
    throw Error(fmt::format("render: draw_r_sigma needs r_sigma > 0 cm, got {:g}", opt.r_sigma));
  }
  if (!(opt.r_out >= 0.0) || !std::isfinite(opt.r_out)) {
    throw Error(fmt::format("render: r_out must be >= 0 cm (0 = computed), got {:g}", opt.r_out));
  }
  if (!(opt.half_extent >= 0.0) || !std::isfinite(opt.half_extent)) {
    throw Error(fmt::format("render: half_extent must be >= 0 cm (0 = fit), got {:g}", opt.half_extent));
  }
  if (!(opt.margin >= 0.0 && opt.margin < 0.45)) {
    throw Error(fmt::format("render: margin must be in [0, 0.45), got {:g}", opt.margin));
  }
  if (!(opt.scale_bar_um >= 0.0) || !std::isfinite(opt.scale_bar_um)) {
    throw Error(fmt::format("render: scale_bar_um must be >= 0 (0 = automatic), got {:g}", opt.scale_bar_um));
  }
  if (!(opt.depth_cue >= 0.0 && opt.depth_cue < 1.0)) {
    throw Error(fmt::format("render: depth_cue must be in [0, 1), got {:g}", opt.depth_cue));
  }
  if (!(opt.font_size_px >= 0.0) || !std::isfinite(opt.font_size_px)) {
    throw Error(fmt::format("render: font_size_px must be >= 0 (0 = automatic), got {:g}", opt.font_size_px));
  }
  make_frame(opt);  // validates view_dir
}

/// Which spheres the view is fitted and centred on: all, or with fit_labelled_only those with a
/// label >= 0 (all again if there is none).
std::vector<char> focus_mask(std::size_t n, const std::vector<int>& labels, const RenderOptions& opt) {
  std::vector<char> in(n, 1);
  if (!opt.fit_labelled_only || labels.empty()) return in;
  bool any = false;
  for (std::size_t i = 0; i < n; ++i) {
    in[i] = labels[i] >= 0;
    any = any || in[i];
  }
  if (!any) in.assign(n, 1);
  return in;
}

Vec3 centre_of_mass(const std::vector<Vec3>& centres, const std::vector<char>& in) {
  Vec3 c{};
  std::size_t k = 0;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    if (in[i]) {
      c += centres[i];
      ++k;
    }
  }
  return k == 0 ? c : c / static_cast<double>(k);
}

double outer_radius(const std::vector<Vec3>& centres, const std::vector<char>& in, double radius, const Vec3& com) {
  double r2 = 0;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    if (in[i]) r2 = std::max(r2, norm2(centres[i] - com));
  }
  return std::sqrt(r2) + radius;
}

/// Everything about a scene's placement on its canvas of w x h pixels.
struct Layout {
  double w = 0, h = 0;          // canvas [px]
  double font = 0;              // font size [px]
  double margin = 0;            // [px]
  double top_band = 0;          // reserved for the caption [px]
  double bottom_band = 0;       // reserved for the scale bar [px]
  double cx = 0, cy = 0;        // where the projected centre of mass goes [px]
  double ext_x = 0, ext_y = 0;  // content half extents about the centre of mass [cm]
  double r_out = 0;             // [cm]
  Vec3 com;                     // centre of mass of the focus set [cm]
};

Layout make_layout(const std::vector<Vec3>& centres, const std::vector<int>& labels, double radius,
                   const RenderOptions& opt, const Frame& fr) {
  Layout L;
  const std::vector<char> in = focus_mask(centres.size(), labels, opt);
  const Vec3 com = centre_of_mass(centres, in);
  L.com = com;
  L.w = opt.width_px;
  L.h = opt.height_px;
  const double side = std::min(L.w, L.h);
  L.font = opt.font_size_px > 0 ? opt.font_size_px : 0.04 * side;
  L.margin = opt.margin * side;
  L.top_band = opt.caption.empty() ? 0.0 : 1.7 * L.font;
  L.bottom_band = opt.scale_bar ? 1.9 * L.font : 0.0;
  L.cx = 0.5 * L.w;
  L.cy = L.top_band + 0.5 * (L.h - L.top_band - L.bottom_band);
  double ex = radius, ey = radius;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    if (!in[i]) continue;
    const Vec3 d = centres[i] - com;
    ex = std::max(ex, std::abs(dot(d, fr.right)) + radius);
    ey = std::max(ey, std::abs(dot(d, fr.up)) + radius);
  }
  L.r_out = opt.r_out > 0 ? opt.r_out : outer_radius(centres, in, radius, com);
  double circle = 0;
  if (opt.draw_r_out) circle = std::max(circle, L.r_out);
  if (opt.draw_r_sigma) circle = std::max(circle, opt.r_sigma);
  L.ext_x = std::max(ex, circle);
  L.ext_y = std::max(ey, circle);
  return L;
}

double fit_pixels_per_cm(const Layout& L) {
  const double avail_x = std::max(1.0, 0.5 * L.w - L.margin);
  const double avail_y = std::max(1.0, 0.5 * (L.h - L.top_band - L.bottom_band) - L.margin);
  return std::min(avail_x / L.ext_x, avail_y / L.ext_y);
}

double scale_of(const Layout& L, const RenderOptions& opt) {
  return opt.half_extent > 0 ? 0.5 * std::min(L.w, L.h) / opt.half_extent : fit_pixels_per_cm(L);
}

Rgb mix(const Rgb& a, const Rgb& b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}
Rgb darker(const Rgb& a, double f) { return {a.r * f, a.g * f, a.b * f}; }

/// A radial gradient on the unit disc: highlight towards the upper left (light from there),
/// the body colour, then darker towards the rim. Mapped to each sphere by the pattern matrix.
PatternPtr sphere_pattern(const Rgb& c) {
  PatternPtr p(cairo_pattern_create_radial(-0.38, -0.42, 0.0, 0.0, 0.0, 1.0), &cairo_pattern_destroy);
  const Rgb white{1, 1, 1};
  const Rgb s0 = mix(c, white, 0.85), s1 = mix(c, white, 0.35), s3 = darker(c, 0.50);
  cairo_pattern_add_color_stop_rgb(p.get(), 0.00, s0.r, s0.g, s0.b);
  cairo_pattern_add_color_stop_rgb(p.get(), 0.22, s1.r, s1.g, s1.b);
  cairo_pattern_add_color_stop_rgb(p.get(), 0.62, c.r, c.g, c.b);
  cairo_pattern_add_color_stop_rgb(p.get(), 1.00, s3.r, s3.g, s3.b);
  return p;
}

void select_font(cairo_t* cr, double size) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

/// Draws (or, with draw = false, only measures) marked-up text with its baseline at (x, y).
/// Returns the advance width [px].
double markup_text(cairo_t* cr, const std::string& s, double x, double y, double size, bool draw) {
  double advance = 0;
  for (const TextRun& run : parse_markup(s)) {
    const double sz = run.level == 0 ? size : 0.68 * size;
    const double dy = run.level < 0 ? 0.22 * size : (run.level > 0 ? -0.42 * size : 0.0);
    select_font(cr, sz);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, run.text.c_str(), &ext);
    if (draw) {
      cairo_move_to(cr, x + advance, y + dy);
      cairo_show_text(cr, run.text.c_str());
    }
    advance += ext.x_advance;
  }
  return advance;
}

/// The largest 1-2-5 x 10^k value not above x (x > 0).
double nice_length(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  const double m = x / p;
  return (m >= 5 ? 5.0 : (m >= 2 ? 2.0 : 1.0)) * p;
}

/// Draws one scene into [0, w] x [0, h] of the current user space.
void draw_scene(cairo_t* cr, const std::vector<Vec3>& centres, double radius, const std::vector<int>& labels,
                const RenderOptions& opt) {
  const Frame fr = make_frame(opt);
  const Layout L = make_layout(centres, labels, radius, opt, fr);
  const Vec3 com = L.com;
  const double ppc = scale_of(L, opt);  // [px/cm]

  cairo_save(cr);
  cairo_rectangle(cr, 0, 0, L.w, L.h);
  cairo_clip(cr);
  if (!opt.transparent) {
    cairo_set_source_rgb(cr, opt.background.r, opt.background.g, opt.background.b);
    cairo_paint(cr);
  }

  // Painter's algorithm: far (large depth along the view direction) to near; ties by index.
  const std::size_t n = centres.size();
  std::vector<double> depth(n);
  for (std::size_t i = 0; i < n; ++i) depth[i] = dot(centres[i] - com, fr.forward);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&depth](std::size_t a, std::size_t b) { return depth[a] != depth[b] ? depth[a] > depth[b] : a < b; });

  const std::vector<Rgb>& palette = opt.palette.empty() ? default_palette() : opt.palette;
  std::vector<Rgb> colours(palette);
  colours.push_back(opt.base_colour);  // the last entry: unlabelled spheres
  std::vector<PatternPtr> patterns;
  patterns.reserve(colours.size());
  for (const Rgb& c : colours) patterns.push_back(sphere_pattern(c));
  const std::size_t base = colours.size() - 1;

  double dmin = 0, dmax = 0;
  if (n > 0) {
    dmin = depth[order.back()];
    dmax = depth[order.front()];
  }
  const double cue_scale = dmax > dmin ? opt.depth_cue / (dmax - dmin) : 0.0;
  const Rgb fog = opt.transparent ? Rgb{1, 1, 1} : opt.background;

  const double rp = radius * ppc;                         // disc radius [px]
  const double rim_w = std::clamp(0.05 * rp, 0.35, 1.2);  // rim line width [px]
  const bool rim = opt.rim_line && rp >= 1.5;
  const double two_pi = 2.0 * std::numbers::pi;
  cairo_matrix_t m;
  for (const std::size_t i : order) {
    const Vec3 d = centres[i] - com;
    const double px = L.cx + ppc * dot(d, fr.right);
    const double py = L.cy - ppc * dot(d, fr.up);
    if (px + rp < 0 || px - rp > L.w || py + rp < 0 || py - rp > L.h) continue;
    const std::size_t k = labels.empty() || labels[i] < 0 ? base : static_cast<std::size_t>(labels[i]) % palette.size();
    cairo_pattern_t* pat = patterns[k].get();
    cairo_matrix_init(&m, 1.0 / rp, 0, 0, 1.0 / rp, -px / rp, -py / rp);
    cairo_pattern_set_matrix(pat, &m);
    cairo_set_source(cr, pat);
    cairo_new_path(cr);
    cairo_arc(cr, px, py, rp, 0, two_pi);
    cairo_fill(cr);
    if (rim) {
      const Rgb e = darker(colours[k], 0.30);
      cairo_set_source_rgba(cr, e.r, e.g, e.b, 0.55);
      cairo_set_line_width(cr, rim_w);
      cairo_new_path(cr);
      cairo_arc(cr, px, py, rp - 0.5 * rim_w, 0, two_pi);
      cairo_stroke(cr);
    }
    const double fade = cue_scale * (depth[i] - dmin);  // 0 nearest .. depth_cue farthest
    if (fade > 0.0) {
      cairo_set_source_rgba(cr, fog.r, fog.g, fog.b, fade);
      cairo_new_path(cr);
      cairo_arc(cr, px, py, rp, 0, two_pi);
      cairo_fill(cr);
    }
  }

  const double line_w = std::max(1.0, 0.0025 * std::min(L.w, L.h));
  cairo_set_line_width(cr, line_w);
  if (opt.draw_r_sigma) {
    cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
    cairo_new_path(cr);
    cairo_arc(cr, L.cx, L.cy, opt.r_sigma * ppc, 0, two_pi);
    cairo_stroke(cr);
  }
  if (opt.draw_r_out) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_new_path(cr);
    cairo_arc(cr, L.cx, L.cy, L.r_out * ppc, 0, two_pi);
    cairo_stroke(cr);
  }

  cairo_set_source_rgb(cr, 0, 0, 0);
  if (!opt.caption.empty()) {
    markup_text(cr, opt.caption, L.margin + 0.2 * L.font, L.margin + L.font, L.font, true);
  }
  if (opt.scale_bar) {
    const double target_um = 0.2 * L.w / ppc * kUmPerCm;
    const double len_um = opt.scale_bar_um > 0 ? opt.scale_bar_um : nice_length(target_um);
    const double len_px = len_um / kUmPerCm * ppc;
    const double thick = std::max(2.0, 0.2 * L.font);
    const double x1 = L.w - L.margin - 0.2 * L.font, x0 = x1 - len_px;
    const double y1 = L.h - L.margin, y0 = y1 - thick;
    cairo_rectangle(cr, x0, y0, len_px, thick);
    cairo_fill(cr);
    const std::string label = fmt::format("{:g} μm", len_um);
    const double fs = 0.8 * L.font;
    const double tw = markup_text(cr, label, 0, 0, fs, false);
    markup_text(cr, label, 0.5 * (x0 + x1) - 0.5 * tw, y0 - 0.35 * fs, fs, true);
  }
  cairo_restore(cr);
}

void write_png(cairo_surface_t* surface, const std::string& path) {
  cairo_surface_flush(surface);
  const cairo_status_t st = cairo_surface_write_to_png(surface, path.c_str());
  if (st != CAIRO_STATUS_SUCCESS) {
    throw Error(fmt::format("render: cannot write PNG '{}': {}", path, cairo_status_to_string(st)));
  }
}

// An opaque picture is written as an RGB PNG (about a quarter smaller than RGBA).
SurfacePtr make_surface(int w, int h, bool transparent) {
  SurfacePtr s(cairo_image_surface_create(transparent ? CAIRO_FORMAT_ARGB32 : CAIRO_FORMAT_RGB24, w, h),
               &cairo_surface_destroy);
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS) {
    throw Error(fmt::format("render: cannot create a {} x {} px picture: {}", w, h,
                            cairo_status_to_string(cairo_surface_status(s.get()))));
  }
  return s;
}

}  // namespace

namespace {

/// The checked scene's layout, as the picture would lay it out.
Layout checked_layout(const std::vector<Vec3>& centres, double radius, const RenderOptions& opt,
                      const std::vector<int>& labels) {
  check_side("width_px", opt.width_px);
  check_side("height_px", opt.height_px);
  check_scene(centres, radius, labels, opt);
  return make_layout(centres, labels, radius, opt, make_frame(opt));
}

}  // namespace

double fitted_half_extent(const std::vector<Vec3>& centres, double radius, const RenderOptions& opt,
                          const std::vector<int>& labels) {
  const Layout L = checked_layout(centres, radius, opt, labels);
  return 0.5 * std::min(L.w, L.h) / fit_pixels_per_cm(L);
}

double pixels_per_cm(const std::vector<Vec3>& centres, double radius, const RenderOptions& opt,
                     const std::vector<int>& labels) {
  return scale_of(checked_layout(centres, radius, opt, labels), opt);
}

void render_png(const std::vector<Vec3>& centres, double radius, const std::vector<int>& labels,
                const RenderOptions& opt, const std::string& path) {
  check_side("width_px", opt.width_px);
  check_side("height_px", opt.height_px);
  check_scene(centres, radius, labels, opt);
  SurfacePtr surface = make_surface(opt.width_px, opt.height_px, opt.transparent);
  ContextPtr cr(cairo_create(surface.get()), &cairo_destroy);
  cairo_set_antialias(cr.get(), CAIRO_ANTIALIAS_BEST);
  draw_scene(cr.get(), centres, radius, labels, opt);
  write_png(surface.get(), path);
}

void render_panels(const std::vector<Scene>& scenes, const PanelLayout& layout, const std::string& path) {
  if (scenes.empty()) throw Error("render: render_panels needs at least one scene, got none");
  check_side("panel_width_px", layout.panel_width_px);
  check_side("panel_height_px", layout.panel_height_px);
  if (layout.columns < 0) throw Error(fmt::format("render: columns must be >= 0, got {}", layout.columns));
  if (layout.gap_px < 0 || layout.gap_px > 1000) {
    throw Error(fmt::format("render: gap_px must be in 0..1000, got {}", layout.gap_px));
  }
  const int n = static_cast<int>(scenes.size());
  const int cols = layout.columns > 0 ? std::min(layout.columns, n) : n;
  const int rows = (n + cols - 1) / cols;
  const int pw = layout.panel_width_px, ph = layout.panel_height_px, gap = layout.gap_px;
  const double title_font = 0.06 * std::min(pw, ph);
  const int title_band = layout.title.empty() ? 0 : static_cast<int>(std::ceil(1.8 * title_font));
  const long total_w = static_cast<long>(cols) * pw + static_cast<long>(cols + 1) * gap;
  const long total_h = title_band + static_cast<long>(rows) * ph + static_cast<long>(rows + 1) * gap;
  if (total_w > kMaxCanvas || total_h > kMaxCanvas) {
    throw Error(fmt::format("render: {} panels make a {} x {} px picture, above the {} px limit", n, total_w, total_h,
                            kMaxCanvas));
  }

  std::vector<RenderOptions> opts;
  opts.reserve(scenes.size());
  for (const Scene& s : scenes) {
    RenderOptions o = s.options;
    o.width_px = pw;
    o.height_px = ph;
    check_scene(s.centres, s.radius, s.labels, o);
    opts.push_back(o);
  }
  if (layout.common_scale) {
    double ext = 0;
    for (std::size_t i = 0; i < scenes.size(); ++i) {
      RenderOptions o = opts[i];
      ext = std::max(ext, o.half_extent > 0
                              ? o.half_extent
                              : fitted_half_extent(scenes[i].centres, scenes[i].radius, o, scenes[i].labels));
    }
    for (RenderOptions& o : opts) o.half_extent = ext;
  }

  SurfacePtr surface = make_surface(static_cast<int>(total_w), static_cast<int>(total_h), layout.transparent);
  ContextPtr ctx(cairo_create(surface.get()), &cairo_destroy);
  cairo_t* cr = ctx.get();
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_BEST);
  if (!layout.transparent) {
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
  }
  if (!layout.title.empty()) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    const double tw = markup_text(cr, layout.title, 0, 0, title_font, false);
    markup_text(cr, layout.title, 0.5 * (static_cast<double>(total_w) - tw), gap + 1.25 * title_font, title_font, true);
  }
  for (int i = 0; i < n; ++i) {
    const double x0 = gap + (i % cols) * (pw + gap);
    const double y0 = title_band + gap + (i / cols) * (ph + gap);
    cairo_save(cr);
    cairo_translate(cr, x0, y0);
    draw_scene(cr, scenes[i].centres, scenes[i].radius, scenes[i].labels, opts[i]);
    if (layout.frame) {
      cairo_set_source_rgb(cr, 0.7, 0.7, 0.7);
      cairo_set_line_width(cr, 1.0);
      cairo_rectangle(cr, 0.5, 0.5, pw - 1.0, ph - 1.0);
      cairo_stroke(cr);
    }
    cairo_restore(cr);
  }
  write_png(surface.get(), path);
}

}  // namespace sand::render
