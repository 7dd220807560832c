/// \file structure.cpp
/// Structure measures of an aggregate of N equal monomers of radius a.
///
/// Orientation-averaged projected area (the seed's section "Compactness parameter"):
/// \f[ \sigma = \langle A_\perp(\hat d) \rangle_{\hat d},\quad R_\sigma = \sqrt{\sigma/\pi},\quad
///     \phi_\sigma = N (a / R_\sigma)^3. \f]
/// A_perp(d) is the area of the union of the discs of radius a centred at the projections of the
/// monomer centres on the plane normal to d, computed exactly from the uncovered boundary arcs
/// (Green's theorem): for disc i at (u_i, v_i) and an uncovered arc [t1, t2],
/// \f[ \tfrac12\left[a^2 (t_2 - t_1) + a u_i (\sin t_2 - \sin t_1) - a v_i (\cos t_2 - \cos t_1)\right]; \f]
/// the arcs covered by a neighbour j at distance d_ij < 2a are [phi_ij - alpha, phi_ij + alpha] with
/// alpha = arccos(d_ij / 2a). Holes come out right because their boundary is traversed clockwise.
/// Discs whose circle lies under other discs all round add nothing; a fine grid of cells wholly
/// inside some disc finds them in O(1) each and they are skipped (the sum is unchanged to the
/// bit: 131 s -> 4 s for `measure` of a 1e5-monomer PCA aggregate, 256 directions, 2 threads).
/// The average runs over quasi-uniform directions: a Fibonacci lattice on the hemisphere
/// (sigma(d) = sigma(-d)), turned by a random rotation drawn from MeasureOptions::seed.
///
/// The "pixel" method counts every pixel of side h that any disc touches (conservative
/// rasterisation): it overestimates A_perp by about (perimeter x h/2 + ...), like a coarse image
/// analysis; see docs/aggregates.md for the resolution that reproduces the seed's phi_sigma.
///
/// R_out = max_i |x_i - x_cm| + a (the sphere about the centre of mass enclosing every monomer);
/// R_g = sqrt(<|x_i - x_cm|^2>) (point masses); coordination = 2 (touching pairs) / N with
/// touching meaning |x_i - x_j| <= 2a (1 + 1e-6).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <vector>

#include <fmt/format.h>

#include "sand/core/cell_grid.hpp"
#include "sand/aggregate/generators.hpp"
#include "sand/aggregate/structure.hpp"
#include "sand/aggregate/union_find.hpp"
#include "sand/core/error.hpp"
#include "sand/core/quaternion.hpp"
#include "sand/core/rng.hpp"

namespace sand::aggregate {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDefaultPixel = 0.5;  // [a]: the seed-like resolution, see docs/aggregates.md

/// Monotone stand-in for the polar angle of a unit vector (c, s) = (cos t, sin t): the "diamond
/// angle" in [0, 4), 0 at (1, 0), counter-clockwise. Sorting and merging arcs needs only the order.
inline double pseudo_angle(double c, double s) {
  if (s >= 0) return c >= 0 ? s / (c + s) : 1.0 - c / (s - c);
  return c < 0 ? 2.0 - s / (-c - s) : 3.0 + c / (c - s);
}

/// Polar angle in [0, 2 pi) of (c, s), consistent with its pseudo angle p at the 0 / 2 pi seam.
inline double polar_angle(double p, double c, double s) {
  const double t = std::atan2(s, c);
  if (p < 2.0) return std::max(t, 0.0);
  return t < 0 ? t + kTwoPi : t;
}

/// A covered arc of one disc: from angle (c0, s0) to (c1, s1), pseudo angles p0 <= p1.
struct Arc {
  double p0, p1, c0, s0, c1, s1;
  bool operator<(const Arc& o) const { return p0 < o.p0; }
};

/// Scratch buffers for one projection (reused across directions by one thread).
struct Projection {
  std::vector<double> u, v;          // projected centres [a], relative to the centre of mass
  std::vector<std::uint32_t> order;  // monomer indices sorted by 2D cell (cell side 2a)
  std::vector<std::uint32_t> start;  // dense grid: first entry of each cell in `order`
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed;  // sparse fallback: (cell key, index), sorted
  std::vector<Arc> arcs;             // covered arcs of one disc
  double umin = 0, vmin = 0;
  std::int64_t nx = 0, ny = 0;
  bool dense = true;

  void project(const Aggregate& agg, const Vec3& d) {
    Vec3 e1, e2;
    detail::perpendicular_basis(normalized(d), e1, e2);
    const std::size_t n = agg.size();
    const Vec3 c = centre_of_mass(agg);
    const double inv_a = 1.0 / agg.monomer_radius;
    u.resize(n);
    v.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 r = (agg.positions[i] - c) * inv_a;
      u[i] = dot(r, e1);
      v[i] = dot(r, e2);
    }
  }
  static std::uint64_t key(std::int64_t x, std::int64_t y) {
    constexpr std::int64_t off = std::int64_t{1} << 31;
    return (static_cast<std::uint64_t>(x + off) << 32) | static_cast<std::uint64_t>(y + off);
  }
  [[nodiscard]] std::int64_t cx(double x) const { return static_cast<std::int64_t>(std::floor((x - umin) * 0.5)); }
  [[nodiscard]] std::int64_t cy(double y) const { return static_cast<std::int64_t>(std::floor((y - vmin) * 0.5)); }

  void bin() {
    const std::size_t n = u.size();
    umin = *std::min_element(u.begin(), u.end());
    vmin = *std::min_element(v.begin(), v.end());
    const double umax = *std::max_element(u.begin(), u.end()), vmax = *std::max_element(v.begin(), v.end());
    nx = static_cast<std::int64_t>(std::floor((umax - umin) * 0.5)) + 1;
    ny = static_cast<std::int64_t>(std::floor((vmax - vmin) * 0.5)) + 1;
    dense = static_cast<double>(nx) * static_cast<double>(ny) <= 16.0 * static_cast<double>(n) + 4096.0;
    if (dense) {  // counting sort into nx * ny cells
      start.assign(static_cast<std::size_t>(nx * ny) + 1, 0);
      for (std::size_t i = 0; i < n; ++i) ++start[static_cast<std::size_t>(cx(u[i]) + nx * cy(v[i])) + 1];
      for (std::size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
      order.resize(n);
      std::vector<std::uint32_t>& fill = keyed_fill_;
      fill.assign(start.begin(), start.end() - 1);
      for (std::uint32_t i = 0; i < n; ++i) order[fill[static_cast<std::size_t>(cx(u[i]) + nx * cy(v[i]))]++] = i;
    } else {
      keyed.resize(n);
      for (std::uint32_t i = 0; i < n; ++i) keyed[i] = {key(cx(u[i]), cy(v[i])), i};
      std::sort(keyed.begin(), keyed.end());
    }
  }

  /// Calls f(j) for every disc in the 3 x 3 cells around cell (ix, iy).
  template <class F>
  void for_each_near(std::int64_t ix, std::int64_t iy, F&& f) const {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      const std::int64_t y = iy + dy;
      if (dense && (y < 0 || y >= ny)) continue;
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        const std::int64_t x = ix + dx;
        if (dense) {
          if (x < 0 || x >= nx) continue;
          const auto cell = static_cast<std::size_t>(x + nx * y);
          for (std::uint32_t k = start[cell]; k < start[cell + 1]; ++k) f(order[k]);
        } else {
          const std::uint64_t k = key(x, y);
          for (auto it = std::lower_bound(keyed.begin(), keyed.end(), std::pair<std::uint64_t, std::uint32_t>{k, 0});
               it != keyed.end() && it->first == k; ++it)
            f(it->second);
        }
      }
    }
  }

  /// Marks the cells of a fine grid (side `cover_cell` [a]) that lie wholly inside some disc, then
  /// sums the cells not so covered (a summed-area table, so that any rectangle of cells is
  /// checked in O(1)). Returns false (and marks nothing) when the grid would be too large for the
  /// aggregate: a sparse projection has few hidden discs to find.
  bool mark_covered() {
    const std::size_t n = u.size();
    const double umax = *std::max_element(u.begin(), u.end()), vmax = *std::max_element(v.begin(), v.end());
    // the finest side from kCoverCell up to 2 kCoverCell that keeps the grid near 64 cells a disc
    const double budget = 64.0 * static_cast<double>(n) + 65536.0;
    const double span_u = umax - umin + 2.0, span_v = vmax - vmin + 2.0;  // [a]
    cover_cell = std::max(kCoverCell, std::sqrt(span_u * span_v / budget) * 1.05);
    if (cover_cell > 2.0 * kCoverCell) return false;
    inv_cell = 1.0 / cover_cell;
    gu = umin - 1.0 - 2.0 * cover_cell;  // two cells of margin: the stretches below never leave the grid
    gv = vmin - 1.0 - 2.0 * cover_cell;
    gnx = static_cast<std::int64_t>(std::ceil((umax + 1.0 - gu) * inv_cell)) + 3;
    gny = static_cast<std::int64_t>(std::ceil((vmax + 1.0 - gv) * inv_cell)) + 3;
    covered.assign(static_cast<std::size_t>(gnx * gny), 0);
    const double s = cover_cell, is = inv_cell;
    for (std::size_t j = 0; j < n; ++j) {
      const double cu = u[j] - gu, cv = v[j] - gv;  // centre in grid coordinates [a]
      const auto y0 = static_cast<std::int64_t>((cv - 1.0) * is), y1 = static_cast<std::int64_t>((cv + 1.0) * is);
      for (std::int64_t y = y0; y <= y1; ++y) {
        const double ya = static_cast<double>(y) * s - cv, yb = ya + s;
        const double fy = std::max(ya * ya, yb * yb);  // farthest edge of the row, squared
        if (fy >= kInside) continue;
        // cells with -r < x_a and x_b < r: their farthest point is strictly inside
        const double r = std::sqrt(kInside - fy);
        const auto lo = static_cast<std::int64_t>(std::floor((cu - r) * is)) + 1;
        const auto hi = static_cast<std::int64_t>(std::ceil((cu + r) * is)) - 2;
        std::uint8_t* row = covered.data() + y * gnx;
        for (std::int64_t x = lo; x <= hi; ++x) row[x] = 1;  // a few cells: no memset call
      }
    }
    // summed-area table of the cells not covered: open cells in any rectangle in O(1)
    const std::int64_t w = gnx + 1;
    open_sum.resize(static_cast<std::size_t>(w * (gny + 1)));  // every entry is written below
    std::fill_n(open_sum.begin(), w, 0U);
    for (std::int64_t y = 0; y < gny; ++y) {
      const std::uint8_t* row = covered.data() + y * gnx;
      const std::uint32_t* above = open_sum.data() + y * w;
      std::uint32_t* sum = open_sum.data() + (y + 1) * w;
      std::uint32_t run = 0;
      sum[0] = 0;
      for (std::int64_t x = 0; x < gnx; ++x) {
        run += row[x] ? 0U : 1U;
        sum[x + 1] = above[x + 1] + run;
      }
    }
    return true;
  }

  /// True when every fine cell that the circle of disc i touches is wholly inside another disc:
  /// then no arc of i's boundary is uncovered and the disc adds nothing to the Green's-theorem sum.
  /// (A cell wholly inside disc i itself cannot touch i's circle, so the coverer is another disc.)
  /// Per row, the touched cells are those meeting the closed disc less those wholly inside it:
  /// at most two stretches, each checked against the summed-area table. Both are taken on the wide
  /// side (margins 1e-9), so a disc is never skipped wrongly, only sometimes kept needlessly.
  [[nodiscard]] bool boundary_hidden(std::size_t i) const {
    const double s = cover_cell, is = inv_cell;
    const double cu = u[i] - gu, cv = v[i] - gv;
    const auto x0 = static_cast<std::int64_t>((cu - 1.0) * is) - 1, x1 = static_cast<std::int64_t>((cu + 1.0) * is) + 1;
    const auto y0 = static_cast<std::int64_t>((cv - 1.0) * is) - 1, y1 = static_cast<std::int64_t>((cv + 1.0) * is) + 1;
    if (open_cells(x0, x1, y0, y1) == 0) return true;  // deep inside: nothing open anywhere near
    for (std::int64_t y = y0; y <= y1; ++y) {
      const double ya = static_cast<double>(y) * s - cv, yb = ya + s;
      const double ny2 = ya > 0 ? ya * ya : (yb < 0 ? yb * yb : 0.0);  // nearest edge, squared
      if (ny2 > kTouchOut) continue;
      const double fy = std::max(ya * ya, yb * yb);
      const double r1 = std::sqrt(kTouchOut - ny2);  // cells meeting the disc: x_b >= -r1, x_a <= r1
      const auto a_lo = static_cast<std::int64_t>(std::ceil((cu - r1) * is)) - 1;
      const auto a_hi = static_cast<std::int64_t>(std::floor((cu + r1) * is));
      std::int64_t i_lo = a_hi + 1, i_hi = a_hi;  // cells wholly inside: -r2 < x_a, x_b < r2
      if (fy < kTouchIn) {
        const double r2 = std::sqrt(kTouchIn - fy);
        i_lo = static_cast<std::int64_t>(std::floor((cu - r2) * is)) + 1;
        i_hi = static_cast<std::int64_t>(std::ceil((cu + r2) * is)) - 2;
      }
      auto open_in = [&](std::int64_t lo, std::int64_t hi) { return lo <= hi && open_cells(lo, hi, y, y) != 0; };
      if (i_lo > i_hi) {
        if (open_in(a_lo, a_hi)) return false;
      } else if (open_in(a_lo, std::min(a_hi, i_lo - 1)) || open_in(std::max(a_lo, i_hi + 1), a_hi)) {
        return false;
      }
    }
    return true;
  }

  /// Open (not covered) cells in columns x0..x1, rows y0..y1 (inclusive; inside the grid).
  [[nodiscard]] std::uint32_t open_cells(std::int64_t x0, std::int64_t x1, std::int64_t y0, std::int64_t y1) const {
    const std::int64_t w = gnx + 1;
    const std::uint32_t* top = open_sum.data() + y0 * w;
    const std::uint32_t* bottom = open_sum.data() + (y1 + 1) * w;
    return bottom[x1 + 1] - bottom[x0] - top[x1 + 1] + top[x0];
  }

  /// Union area of the unit discs [a^2].
  double union_area(bool cull = true) {
    bin();
    const std::size_t n = u.size();
    const bool culled = cull && mark_covered();
    double area = 0.0;
    for (std::uint32_t i = 0; i < n; ++i) {
      if (culled && boundary_hidden(i)) continue;
      const double ui = u[i], vi = v[i];
      arcs.clear();
      bool hidden = false;
      for_each_near(cx(ui), cy(vi), [&](std::uint32_t j) {
        if (j == i || hidden) return;
        const double du = u[j] - ui, dv = v[j] - vi;
        const double d2 = du * du + dv * dv;
        if (d2 >= 4.0) return;
        if (d2 < 1e-24) {  // coincident discs: the lower index carries the boundary
          if (j < i) hidden = true;
          return;
        }
        // covered arc [phi - alpha, phi + alpha], cos alpha = d/2, written with (cos, sin) pairs
        const double d = std::sqrt(d2);
        const double cp = du / d, sp = dv / d;
        const double ca = 0.5 * d, sa = std::sqrt(std::max(0.0, 1.0 - 0.25 * d2));
        const double c0 = cp * ca + sp * sa, s0 = sp * ca - cp * sa;  // phi - alpha
        const double c1 = cp * ca - sp * sa, s1 = sp * ca + cp * sa;  // phi + alpha
        const double p0 = pseudo_angle(c0, s0), p1 = pseudo_angle(c1, s1);
        if (p1 >= p0) {
          arcs.push_back({p0, p1, c0, s0, c1, s1});
        } else {  // crosses the seam at angle 0
          arcs.push_back({p0, 4.0, c0, s0, 1.0, 0.0});
          arcs.push_back({0.0, p1, 1.0, 0.0, c1, s1});
        }
      });
      if (hidden) continue;
      if (arcs.empty()) {
        area += std::numbers::pi;  // a free disc (the u, v terms integrate to zero over a full circle)
        continue;
      }
      std::sort(arcs.begin(), arcs.end());
      // walk the circle; each uncovered stretch from (p, c, s) to the next arc's start adds its
      // Green's-theorem term 1/2 [dt + u (sin t2 - sin t1) - v (cos t2 - cos t1)]
      double pc = 0.0, cc = 1.0, sc = 0.0;  // covered up to pseudo angle pc, at (cc, sc)
      auto free_arc = [&](double pa, double ca0, double sa0, double pb, double cb, double sb, bool to_end) {
        const double ta = polar_angle(pa, ca0, sa0);
        const double tb = to_end ? kTwoPi : polar_angle(pb, cb, sb);
        area += 0.5 * ((tb - ta) + ui * (sb - sa0) - vi * (cb - ca0));
      };
      for (const Arc& a : arcs) {
        if (a.p0 > pc) free_arc(pc, cc, sc, a.p0, a.c0, a.s0, false);
        if (a.p1 > pc) {
          pc = a.p1;
          cc = a.c1;
          sc = a.s1;
        }
      }
      if (pc < 4.0) free_arc(pc, cc, sc, 4.0, 1.0, 0.0, true);
    }
    return area;
  }

 private:
  // Hidden-disc culling (an exact shortcut, not an approximation): in a projection of a
  // compact aggregate most discs lie under others and their circles are covered all round; the
  // arc computation would find nothing uncovered for them. A fine grid of cells wholly inside
  // some disc finds them in O(1) per disc. The margins keep the test on the safe side of
  // rounding: a cell counts as inside only with 5e-10 a to spare, and a cell near the circle
  // counts as touching it.
  static constexpr double kCoverCell = 0.25;     // [a], the finest cell side (coarser for a sprawling projection)
  double cover_cell = kCoverCell, inv_cell = 1.0 / kCoverCell;  // this projection's cell side [a] and its inverse
  static constexpr double kInside = 1.0 - 1e-9;  // farthest point squared, for "wholly inside"
  static constexpr double kTouchOut = 1.0 + 1e-9, kTouchIn = 1.0 - 1e-9;
  std::vector<std::uint8_t> covered;  // gnx * gny cells, 1 = wholly inside some disc
  std::vector<std::uint32_t> open_sum;  // (gnx + 1) x (gny + 1) summed-area table of the open cells
  double gu = 0, gv = 0;              // grid origin [a]
  std::int64_t gnx = 0, gny = 0;
  std::vector<std::uint32_t> keyed_fill_;
};

/// Pixel count of the projection [a^2]: pixels of side h (grid offset `off` in [0,1)^2 of a pixel)
/// touched by any disc.
double pixel_area(Projection& p, double h, double off_u, double off_v, std::vector<std::uint32_t>& stamp, std::uint32_t& gen) {
  const std::size_t n = p.u.size();
  double umin = INFINITY, vmin = INFINITY, umax = -INFINITY, vmax = -INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    umin = std::min(umin, p.u[i]); umax = std::max(umax, p.u[i]);
    vmin = std::min(vmin, p.v[i]); vmax = std::max(vmax, p.v[i]);
  }
  const double u0 = umin - 1.0 - (1.0 + off_u) * h, v0 = vmin - 1.0 - (1.0 + off_v) * h;
  const auto nx = static_cast<std::size_t>(std::ceil((umax + 1.0 - u0) / h)) + 2;
  const auto ny = static_cast<std::size_t>(std::ceil((vmax + 1.0 - v0) / h)) + 2;
  if (static_cast<double>(nx) * static_cast<double>(ny) > 4e8)
    throw Error(fmt::format("measure: pixel method needs {} x {} pixels at pixel size {} a; use a larger --pixel-size", nx, ny, h));
  if (stamp.size() < nx * ny) {
    stamp.assign(nx * ny, 0);
    gen = 0;
  }
  if (++gen == 0) {
    std::fill(stamp.begin(), stamp.end(), 0);
    gen = 1;
  }
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double cu = p.u[i] - u0, cv = p.v[i] - v0;  // centre in grid coordinates [a]
    const auto ix0 = static_cast<std::size_t>(std::floor((cu - 1.0) / h)), ix1 = static_cast<std::size_t>(std::floor((cu + 1.0) / h));
    const auto iy0 = static_cast<std::size_t>(std::floor((cv - 1.0) / h)), iy1 = static_cast<std::size_t>(std::floor((cv + 1.0) / h));
    for (std::size_t iy = iy0; iy <= iy1; ++iy) {
      const double y0 = static_cast<double>(iy) * h;
      const double dy = cv < y0 ? y0 - cv : (cv > y0 + h ? cv - y0 - h : 0.0);
      const double rem = 1.0 - dy * dy;
      if (rem <= 0) continue;
      std::uint32_t* row = stamp.data() + iy * nx;
      for (std::size_t ix = ix0; ix <= ix1; ++ix) {
        const double x0 = static_cast<double>(ix) * h;
        const double dx = cu < x0 ? x0 - cu : (cu > x0 + h ? cu - x0 - h : 0.0);
        if (dx * dx < rem && row[ix] != gen) {
          row[ix] = gen;
          ++count;
        }
      }
    }
  }
  return static_cast<double>(count) * h * h;
}

/// Calls f(i, j) once for every pair with |x_i - x_j| <= 2a (1 + tol), j < i: the one walk behind
/// the contact count, the components and measure's pass that does both.
template <class F>
void for_each_touching_pair(const Aggregate& agg, double tol, F&& f) {
  const double a = agg.monomer_radius;
  CellGrid grid(2.0 * a * (1.0 + tol));
  grid.reserve(agg.size());  // no rehashing while it fills
  const double lim2 = std::pow(2.0 * a * (1.0 + tol), 2);
  for (std::uint32_t i = 0; i < agg.size(); ++i) {
    grid.for_each_near(agg.positions[i], [&](std::uint32_t j) {
      if (norm2(agg.positions[i] - agg.positions[j]) <= lim2) f(i, j);
    });
    grid.insert(i, agg.positions[i]);
  }
}

void require_monomers(const Aggregate& agg, const char* what) {
  if (agg.positions.empty()) throw Error(fmt::format("{}: the aggregate has zero monomers", what));
  if (!(agg.monomer_radius > 0)) throw Error(fmt::format("{}: monomer radius {} is not positive", what, agg.monomer_radius));
}

}  // namespace

std::vector<Vec3> orientation_directions(std::size_t count, std::uint64_t seed) {
  std::vector<Vec3> out;
  out.reserve(count);
  Rng rng(Rng::mix(seed, 0x5157));
  const Quaternion q = rng.rotation();
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (std::size_t k = 0; k < count; ++k) {
    const double z = (static_cast<double>(k) + 0.5) / static_cast<double>(count);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double ph = golden_angle * static_cast<double>(k);
    out.push_back(rotate(q, Vec3{r * std::cos(ph), r * std::sin(ph), z}));
  }
  return out;
}

double projected_area_exact(const Aggregate& agg, const Vec3& direction) {
  require_monomers(agg, "projected_area_exact");
  Projection p;
  p.project(agg, direction);
  return p.union_area() * agg.monomer_radius * agg.monomer_radius;
}

double detail::projected_area_exact_unculled(const Aggregate& agg, const Vec3& direction) {
  require_monomers(agg, "projected_area_exact");
  Projection p;
  p.project(agg, direction);
  return p.union_area(false) * agg.monomer_radius * agg.monomer_radius;
}

double projected_area_pixel(const Aggregate& agg, const Vec3& direction, double h) {
  require_monomers(agg, "projected_area_pixel");
  if (!(h > 0)) throw Error(fmt::format("projected_area_pixel: pixel size must be positive, got {}", h));
  Projection p;
  p.project(agg, direction);
  std::vector<std::uint32_t> stamp;
  std::uint32_t gen = 0;
  const double a = agg.monomer_radius;
  return pixel_area(p, h / a, 0.0, 0.0, stamp, gen) * a * a;
}

std::size_t count_contacts(const Aggregate& agg, double tol) {
  std::size_t pairs = 0;
  for_each_touching_pair(agg, tol, [&](std::uint32_t, std::uint32_t) { ++pairs; });
  return pairs;
}

double radius_of_gyration(const Aggregate& agg) {
  if (agg.positions.empty()) return 0.0;
  const Vec3 c = centre_of_mass(agg);
  double s = 0;
  for (const auto& p : agg.positions) s += norm2(p - c);
  return std::sqrt(s / static_cast<double>(agg.size()));
}

std::vector<int> touching_components(const Aggregate& agg, double tol) {
  UnionFind sets(agg.size());
  for_each_touching_pair(agg, tol, [&](std::uint32_t i, std::uint32_t j) { sets.unite(i, j); });
  return sets.labels();
}

Structure measure(const Aggregate& agg, const MeasureOptions& opt) {
  require_monomers(agg, "measure");
  if (opt.orientations < 1) throw Error("measure: --orientations must be at least 1");
  const bool pixel = opt.area_method == "pixel";
  if (!pixel && opt.area_method != "exact")
    throw Error(fmt::format("measure: --area must be exact or pixel, got '{}'", opt.area_method));
  if (pixel && !(opt.pixel_size >= 0)) throw Error(fmt::format("measure: pixel size must be positive, got {}", opt.pixel_size));
  const double a = agg.monomer_radius;
  const double h = pixel ? (opt.pixel_size > 0 ? opt.pixel_size : kDefaultPixel) : 0.0;  // [a]
  const auto dirs = orientation_directions(opt.orientations, opt.seed);
  std::vector<double> areas(dirs.size());
  std::vector<double> offsets(2 * dirs.size());
  {
    Rng rng(Rng::mix(opt.seed, 0x9137));
    for (auto& o : offsets) o = rng.uniform();
  }
  const auto count = static_cast<std::ptrdiff_t>(dirs.size());
#pragma omp parallel
  {
    Projection p;
    std::vector<std::uint32_t> stamp;
    std::uint32_t gen = 0;
#pragma omp for schedule(dynamic, 4)
    for (std::ptrdiff_t k = 0; k < count; ++k) {
      p.project(agg, dirs[static_cast<std::size_t>(k)]);
      areas[static_cast<std::size_t>(k)] =
          pixel ? pixel_area(p, h, offsets[2 * static_cast<std::size_t>(k)], offsets[2 * static_cast<std::size_t>(k) + 1], stamp, gen)
                : p.union_area();
    }
  }
  double mean = 0, m2 = 0;
  for (const double s : areas) mean += s;
  mean /= static_cast<double>(areas.size());
  for (const double s : areas) m2 += (s - mean) * (s - mean);

  Structure st;
  st.n = agg.size();
  st.sigma = mean * a * a;
  st.sigma_spread = std::sqrt(m2 / static_cast<double>(areas.size())) * a * a;
  st.r_sigma = std::sqrt(st.sigma / std::numbers::pi);
  st.phi_sigma = static_cast<double>(st.n) * std::pow(a / st.r_sigma, 3);
  const Vec3 c = centre_of_mass(agg);
  double rmax2 = 0;
  for (const auto& x : agg.positions) rmax2 = std::max(rmax2, norm2(x - c));
  st.r_out = std::sqrt(rmax2) + a;
  st.r_g = radius_of_gyration(agg);
  {  // touching pairs and connected components in one pass over one grid
    UnionFind sets(agg.size());
    std::size_t pairs = 0;
    for_each_touching_pair(agg, 1e-6, [&](std::uint32_t i, std::uint32_t j) {
      ++pairs;
      sets.unite(i, j);
    });
    st.contacts = pairs;
    int pieces = 0;
    for (const int l : sets.labels()) pieces = std::max(pieces, l + 1);
    st.components = static_cast<std::size_t>(pieces);
  }
  st.coordination = 2.0 * static_cast<double>(st.contacts) / static_cast<double>(st.n);
  st.area_method = pixel ? "pixel" : "exact";
  st.orientations = dirs.size();
  st.pixel_size = h * a;
  return st;
}

}  // namespace sand::aggregate
