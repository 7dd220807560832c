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
#include <cmath>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "sand/core/cell_grid.hpp"
#include "sand/aggregate/generators.hpp"
#include "sand/core/error.hpp"

namespace sand::aggregate::detail {
namespace {

constexpr std::size_t kMaxTrajectories = 10'000'000;

struct Cluster {
  std::vector<Vec3> pos;
  CellGrid grid{2.0};
  Vec3 sum{};
  double clear2 = std::pow(2.0 * (1.0 + kClearance), 2);

  void add(const Vec3& p) {
    grid.insert(static_cast<std::uint32_t>(pos.size()), p);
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

std::vector<Vec3> ballistic_pca(std::size_t n, int migrations, Rng& rng, nlohmann::json& info) {
  Cluster cl;
  cl.pos.reserve(n);
  cl.add({0, 0, 0});
  std::size_t made[4] = {1, 0, 0, 0};  // monomers that arrived with 0 (the first), 1, 2, 3 contacts
  std::size_t trajectories = 0;
  for (std::size_t N = 2; N <= n; ++N) {
    const Vec3 c = cl.sum / static_cast<double>(N - 1);
    double rmax2 = 0;
    for (const auto& p : cl.pos) rmax2 = std::max(rmax2, norm2(p - c));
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
      for (std::uint32_t i = 0; i < cl.pos.size(); ++i) {
        const Vec3 w = cl.pos[i] - o;
        const double b = dot(w, d);
        const double q = norm2(w) - b * b;
        if (q >= 4.0) continue;
        const double t = b - std::sqrt(4.0 - q);
        if (t < best_t) {
          best_t = t;
          bi = i;
        }
      }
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
