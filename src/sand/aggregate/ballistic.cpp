/// \file ballistic.cpp
/// Ballistic particle-cluster aggregation (BPCA, "PCA" in the seed) and the migration variants
/// BAM1 / BAM2 (Shen, Draine & Johnson 2008, ApJ 689, 260).
///
/// BPCA: monomers arrive one at a time on straight lines with a uniformly random direction d and
/// a uniformly random offset in the disc of radius R_max + 2a about the centre of mass (R_max =
/// largest centre distance from it); a trajectory that misses is drawn again. The arriving centre
/// x(t) = o + t d first touches monomer i where |x(t) - x_i| = 2a:
/// \f[ t_i = b_i - \sqrt{4a^2 - q_i},\quad b_i = (x_i - o)\cdot d,\quad q_i = |x_i - o|^2 - b_i^2 \le 4a^2, \f]
/// and it sticks at the smallest t_i (one contact per monomer: a tree, <C> = 2 (N-1)/N).
///
/// BAM1: after the first contact (monomer i) the new monomer rolls on i, along the shortest arc,
/// to the nearest position where it also touches a second monomer j without overlapping any
/// other: on the circle of points at 2a from both x_i and x_j, the point nearest to the first
/// contact. BAM2: then it rolls on the pair (i, j), keeping both contacts, by the smallest angle to
/// the nearest point at 2a from a third monomer k (intersection of three spheres of radius 2a).
/// Where no such position exists the monomer stays with the contacts it has (a lone tip monomer
/// offers no second contact). Obstacles along the rolling path are not tested, only the final
/// position (a simplification of SDJ 2008; see docs/aggregates.md).
///
/// Cost: the first hit is found by walking the cells of a second, coarser CellGrid along the
/// trajectory's tube of radius 2a (Cluster::hit), so a trajectory, hit or miss, costs
/// O(its length / cell) instead of O(N); R_max comes from a short list of the outermost
/// monomers (FarthestTracker). Both give exactly what the O(N) loops gave (the same monomer,
/// the same t to the bit, the lowest index on an exact tie; the same R_max): aggregates made
/// from a seed are the same as before. The loops stay, as ballistic_pca(..., brute_force =
/// true), the reference that tests/aggregate/test_generators.cpp compares to.
///
/// The helpers that the fast path added are kept out of line ([[gnu::noinline]]): -march=native
/// lets GCC fuse a*b + c into an FMA, and which products it fuses in roll_to_second/third
/// depends on how they are inlined into ballistic_pca. Out of line, the helpers leave that
/// function as it was compiled before, and BAM2 agrees to the last bit (inlined, 13 of 22
/// BAM2 aggregates compared had a coordinate one ulp off).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "sand/core/cell_grid.hpp"
#include "sand/aggregate/generators.hpp"
#include "sand/core/error.hpp"

namespace sand::aggregate::detail {
namespace {

constexpr std::size_t kMaxTrajectories = 10'000'000;
constexpr double kCell = 2.0;  // the cluster grid's cell edge (units of a): one contact distance
/// The cell edge of the second grid, the one the hit search walks (units of a). Coarser than
/// the contact grid: a trajectory then reads fewer cells (each a hash look-up) for a few more
/// monomers tried; N = 1e5 BPCA took 1.4 s with the contact grid (edge 2), 0.65 s with 6 or 8.
constexpr double kRayCell = 6.0;
/// Slack on every geometric bound of the fast searches below (units of a). Rounding is ~1e-13
/// here; the slack only makes them look at a little more, it never changes what they find.
constexpr double kSlack = 1e-6;

/// Where the path o + t d (d a unit vector) of an arriving centre first comes within 2a of the
/// monomer at p: sets t and returns true, or returns false where the path passes farther. The
/// one formula of both hit searches (see the file comment), so that they give the same bits.
inline bool contact_t(const Vec3& p, const Vec3& o, const Vec3& d, double& t) {
  const Vec3 w = p - o;
  const double b = dot(w, d);
  const double q = norm2(w) - b * b;
  if (q >= 4.0) return false;
  t = b - std::sqrt(4.0 - q);
  return true;
}

/// The first monomer hit: the smallest t, and on an exact tie the lowest index.
inline void take_if_first(std::uint32_t i, double t, double& best_t, std::uint32_t& bi) {
  if (t < best_t || (t == best_t && i < bi)) {
    best_t = t;
    bi = i;
  }
}

struct Cluster {
  std::vector<Vec3> pos;
  CellGrid grid{kCell};
  CellGrid ray_grid{kRayCell};  // the same monomers, for hit()
  Vec3 sum{};
  double clear2 = std::pow(2.0 * (1.0 + kClearance), 2);

  void add(const Vec3& p) {
    grid.insert(static_cast<std::uint32_t>(pos.size()), p);
    ray_grid.insert(static_cast<std::uint32_t>(pos.size()), p);
    pos.push_back(p);
    sum += p;
  }
  /// True when no monomer other than the listed ones is closer to x than 2a (1 + kClearance).
  [[nodiscard]] bool clear(const Vec3& x, std::uint32_t a, std::uint32_t b = UINT32_MAX, std::uint32_t c = UINT32_MAX) const {
    bool ok = true;
    grid.for_each_near(x, [&](std::uint32_t j) {
      if (j != a && j != b && j != c && norm2(x - pos[j]) < clear2) ok = false;
    });
    return ok;
  }

  /// The first monomer hit by the path o + t d (d a unit vector), every monomer tried in index
  /// order: O(N). The reference that hit() must reproduce (the loop of the original code).
  [[gnu::noinline]] void hit_brute(const Vec3& o, const Vec3& d, double& best_t, std::uint32_t& bi) const {
    for (std::uint32_t i = 0; i < pos.size(); ++i) {
      double t;
      if (contact_t(pos[i], o, d, t) && t < best_t) {
        best_t = t;
        bi = i;
      }
    }
  }

  /// The same first hit from the grid, for a path from outside the ball (c, rmax + 2) that
  /// holds every monomer centre: only the cells of the path's tube of radius 2a are read, in
  /// slabs one cell thick across the axis A along which d runs fastest, in the order the path
  /// crosses them, up to the first slab that cannot hold a t below the best one found. Cost
  /// O(path length / cell) for a miss, whatever N.
  ///
  /// A monomer p in the tube has its foot r(b) = o + b d, b = (p - o).d, within 2a of p, so
  /// |r(b)_A - p_A| <= 2a sqrt(1 - d_A^2) (a vector normal to d has at most that share along A),
  /// t = b - sqrt(4a^2 - q) >= b - 2a, and |r(b) - c| < rmax + 2a. In the plane x_A = s the tube
  /// is an ellipse about the path's point L(s), of half-width 2a sqrt(d_A^2 + d_E^2) / |d_A|
  /// along each other axis E.
  [[gnu::noinline]] void hit(const Vec3& o, const Vec3& d, const Vec3& c, double rmax, double& best_t, std::uint32_t& bi) const {
    const double ad[3] = {std::abs(d.x), std::abs(d.y), std::abs(d.z)};
    const int A = ad[0] >= ad[1] && ad[0] >= ad[2] ? 0 : (ad[1] >= ad[2] ? 1 : 2);
    const int E = (A + 1) % 3, F = (A + 2) % 3;
    const double dA = d[A], dE = d[E], dF = d[F];
    const double oA = o[A], oE = o[E], oF = o[F];
    // the part of the path within rmax + 2a of c
    const Vec3 oc = o - c;
    const double tc = -dot(oc, d);
    const double R = rmax + 2.0 + kSlack;
    const double h2 = norm2(oc) - tc * tc;
    if (!(h2 < R * R)) return;
    const double hw = std::sqrt(R * R - h2);
    const double sA = 2.0 * std::sqrt(std::max(0.0, 1.0 - dA * dA)) + kSlack;  // |r(b)_A - p_A| bound
    const double s0 = oA + (tc - hw) * dA, s1 = oA + (tc + hw) * dA;
    const double lo = std::max(std::min(s0, s1) - sA, c[A] - rmax - kSlack);
    const double hi = std::min(std::max(s0, s1) + sA, c[A] + rmax + kSlack);
    if (!(lo <= hi)) return;
    const std::int64_t k_lo = ray_grid.cell_index(lo), k_hi = ray_grid.cell_index(hi);
    const std::int64_t step = dA > 0 ? 1 : -1;
    const double gE = dE / dA, gF = dF / dA;  // the path's slope along E, F per unit along A
    const double wE = 2.0 * std::sqrt(dA * dA + dE * dE) / ad[A] + kSlack;
    const double wF = 2.0 * std::sqrt(dA * dA + dF * dF) / ad[A] + kSlack;
    std::int64_t ijk[3];
    const auto visit = [&](std::uint32_t i) {
      double t;
      if (contact_t(pos[i], o, d, t)) take_if_first(i, t, best_t, bi);
    };
    for (std::int64_t k = step > 0 ? k_lo : k_hi; step > 0 ? k <= k_hi : k >= k_lo; k += step) {
      const double a0 = kRayCell * static_cast<double>(k), a1 = a0 + kRayCell;  // the slab's faces
      // every monomer here and in the slabs after it has t >= (near face -+ sA - oA) / dA - 2a
      const double b_min = ((step > 0 ? a0 - sA : a1 + sA) - oA) / dA;
      if (b_min - 2.0 - kSlack > best_t) break;
      const double e0 = oE + (a0 - oA) * gE, e1 = oE + (a1 - oA) * gE;
      const double f0 = oF + (a0 - oA) * gF, f1 = oF + (a1 - oA) * gF;
      const std::int64_t je_lo = ray_grid.cell_index(std::min(e0, e1) - wE), je_hi = ray_grid.cell_index(std::max(e0, e1) + wE);
      const std::int64_t jf_lo = ray_grid.cell_index(std::min(f0, f1) - wF), jf_hi = ray_grid.cell_index(std::max(f0, f1) + wF);
      ijk[A] = k;
      for (std::int64_t je = je_lo; je <= je_hi; ++je) {
        ijk[E] = je;
        for (std::int64_t jf = jf_lo; jf <= jf_hi; ++jf) {
          ijk[F] = jf;
          ray_grid.for_each_in_cell(ijk[0], ijk[1], ijk[2], visit);
        }
      }
    }
  }
};

/// R_max^2 = max_i |p_i - c|^2 over every monomer, to the bit, for a centre of mass c that moves
/// a little with each addition, from a short list of candidates instead of all N. At a rebuild
/// (reference centre c0 = c) every r_i = |p_i - c0| is computed, R0 = max r_i, and a monomer
/// is a candidate while r_i >= R0 - 2B (later arrivals too, R0 raised by them). While
/// |c - c0| <= B, a non-candidate has |p_i - c| < R0 - B and the farthest from c0 has
/// |p_j - c| >= R0 - B, so the exact maximum over the candidates is the maximum over all.
struct FarthestTracker {
  static constexpr double kB = 1.0;  // drift of c allowed between rebuilds (units of a)
  Vec3 c0{};
  double r0 = -1;  // max |p_i - c0|; < 0: no rebuild yet
  struct Cand {
    std::uint32_t i;
    double r;  // |p_i - c0|
  };
  std::vector<Cand> cand;
  std::size_t pruned_at = 0;  // cand.size() after the last rebuild or pruning

  [[nodiscard]] double threshold() const { return r0 - 2.0 * kB - kSlack; }

  [[gnu::noinline]] double rmax2(const std::vector<Vec3>& pos, const Vec3& c) {
    if (r0 < 0 || !(norm(c - c0) <= kB - kSlack)) rebuild(pos, c);
    double m = 0;
    for (const Cand& k : cand) m = std::max(m, norm2(pos[k.i] - c));
    return m;
  }
  /// Call after pos.push_back(): files the new last monomer.
  [[gnu::noinline]] void added(const std::vector<Vec3>& pos) {
    const auto i = static_cast<std::uint32_t>(pos.size() - 1);
    const double r = norm(pos[i] - c0);
    r0 = std::max(r0, r);
    if (r >= threshold()) cand.push_back({i, r});
    if (cand.size() > 2 * pruned_at + 32) {  // drop those a raised R0 has left behind
      const double th = threshold();
      std::erase_if(cand, [th](const Cand& k) { return k.r < th; });
      pruned_at = cand.size();
    }
  }
  [[gnu::noinline]] void rebuild(const std::vector<Vec3>& pos, const Vec3& c) {
    c0 = c;
    r0 = 0;
    for (const Vec3& p : pos) r0 = std::max(r0, norm(p - c0));
    const double th = threshold();
    cand.clear();
    for (std::uint32_t i = 0; i < pos.size(); ++i) {
      const double r = norm(pos[i] - c0);
      if (r >= th) cand.push_back({i, r});
    }
    pruned_at = cand.size();
  }
};

/// BAM1 step: the best position touching i and a second monomer; returns false if none.
bool roll_to_second(const Cluster& cl, const Vec3& x, std::uint32_t i, Vec3& y_out, std::uint32_t& j_out) {
  const Vec3 pi = cl.pos[i];
  double best_cos = -2.0;
  cl.grid.for_each_near(pi, [&](std::uint32_t j) {
    if (j == i) return;
    const Vec3 w = cl.pos[j] - pi;
    const double d = norm(w);
    if (!(d < 4.0 * (1.0 - 1e-12)) || d < 1e-9) return;
    const Vec3 u = w / d;
    const Vec3 m = pi + 0.5 * w;
    const double rho = std::sqrt(4.0 - 0.25 * d * d);
    Vec3 p = x - m;
    p -= dot(p, u) * u;
    const double pn = norm(p);
    if (pn < 1e-12) {
      Vec3 e2;
      perpendicular_basis(u, p, e2);
    } else {
      p /= pn;
    }
    const Vec3 y = m + rho * p;
    const double c = dot(x - pi, y - pi) * 0.25;
    if (c <= best_cos || !cl.clear(y, i, j)) return;
    best_cos = c;
    y_out = y;
    j_out = j;
  }, 2);
  return best_cos > -2.0;
}

/// BAM2 step: from y touching i and j, the nearest position on their common circle that also
/// touches a third monomer; returns false if none.
bool roll_to_third(const Cluster& cl, const Vec3& y, std::uint32_t i, std::uint32_t j, Vec3& z_out) {
  const Vec3 p1 = cl.pos[i], p2 = cl.pos[j];
  const double d = norm(p2 - p1);
  const Vec3 ex = (p2 - p1) / d;
  const Vec3 m = 0.5 * (p1 + p2);
  const double rho2 = 4.0 - 0.25 * d * d;
  const double xx = 0.5 * d;
  double best_cos = -2.0;
  cl.grid.for_each_near(m, [&](std::uint32_t k) {
    if (k == i || k == j) return;
    const Vec3 w = cl.pos[k] - p1;
    if (norm2(w) >= 16.0 || norm2(cl.pos[k] - p2) >= 16.0) return;
    const double ii = dot(ex, w);
    Vec3 v = w - ii * ex;
    const double jn = norm(v);
    if (jn < 1e-9) return;  // collinear: the three spheres meet on a circle or nowhere
    const Vec3 ey = v / jn;
    const Vec3 ez = cross(ex, ey);
    const double yy = (ii * ii + jn * jn - 2.0 * ii * xx) / (2.0 * jn);
    const double zz2 = 4.0 - xx * xx - yy * yy;
    if (!(zz2 > 0.0)) return;
    const double zz = std::sqrt(zz2);
    for (const double s : {zz, -zz}) {
      const Vec3 z = p1 + xx * ex + yy * ey + s * ez;
      const double c = dot(y - m, z - m) / rho2;
      if (c <= best_cos || !cl.clear(z, i, j, k)) continue;
      best_cos = c;
      z_out = z;
    }
  }, 2);
  return best_cos > -2.0;
}

}  // namespace

std::vector<Vec3> ballistic_pca(std::size_t n, int migrations, Rng& rng, nlohmann::json& info, bool brute_force) {
  Cluster cl;
  cl.pos.reserve(n);
  cl.add({0, 0, 0});
  FarthestTracker far;
  far.added(cl.pos);
  std::size_t made[4] = {1, 0, 0, 0};  // monomers that arrived with 0 (the first), 1, 2, 3 contacts
  std::size_t trajectories = 0;
  for (std::size_t N = 2; N <= n; ++N) {
    const Vec3 c = cl.sum / static_cast<double>(N - 1);
    double rmax2 = 0;
    if (brute_force)
      for (const auto& p : cl.pos) rmax2 = std::max(rmax2, norm2(p - c));
    else
      rmax2 = far.rmax2(cl.pos, c);
    const double rmax = std::sqrt(rmax2);
    bool placed = false;
    while (!placed) {
      if (++trajectories > kMaxTrajectories)
        throw Error(fmt::format("ballistic aggregation: gave up after {} trajectories at monomer {}", kMaxTrajectories, N));
      const Vec3 d = rng.unit_vector();
      Vec3 e1, e2;
      perpendicular_basis(d, e1, e2);
      const double r = (rmax + 2.0) * std::sqrt(rng.uniform());
      const double ph = 2.0 * std::numbers::pi * rng.uniform();
      const Vec3 o = c + r * (std::cos(ph) * e1 + std::sin(ph) * e2) - (rmax + 4.0) * d;
      double best_t = INFINITY;
      std::uint32_t bi = UINT32_MAX;
      if (brute_force)
        cl.hit_brute(o, d, best_t, bi);
      else
        cl.hit(o, d, c, rmax, best_t, bi);
      if (bi == UINT32_MAX) continue;  // missed: draw again
      Vec3 x = cl.pos[bi] + 2.0 * normalized(o + best_t * d - cl.pos[bi]);
      if (!cl.clear(x, bi)) continue;  // grazes a second monomer within the tolerance: draw again
      int contacts = 1;
      if (migrations >= 1) {
        Vec3 y;
        std::uint32_t bj = 0;
        if (roll_to_second(cl, x, bi, y, bj)) {
          x = y;
          contacts = 2;
          Vec3 z;
          if (migrations >= 2 && roll_to_third(cl, x, bi, bj, z)) {
            x = z;
            contacts = 3;
          }
        }
      }
      cl.add(x);
      far.added(cl.pos);
      ++made[contacts];
      placed = true;
    }
  }
  info["trajectories"] = trajectories;
  if (migrations > 0)
    info["arrivals_by_contacts"] = std::vector<std::size_t>{made[1], made[2], made[3]};  // 1, 2, 3 contacts
  return std::move(cl.pos);
}

}  // namespace sand::aggregate::detail
