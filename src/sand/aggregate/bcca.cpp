/// \file bcca.cpp
/// Ballistic cluster-cluster aggregation, hierarchical (Meakin 1984; Mukai et al. 1992): start
/// from N monomers; at each level pair the clusters of equal size at random and let each pair
/// collide ballistically: cluster B, turned by a uniformly random rotation, approaches cluster A
/// along a random direction d with a uniformly random offset in the disc of radius
/// R_max,A + R_max,B + 2a; it stops at the first monomer contact (|x_i - x_j| = 2a), found from the
/// same ray-sphere formula as BPCA applied to every pair. The pair is joined by exactly one
/// contact, so the result is a tree (<C> = 2 (N-1)/N).
///
/// N a power of two gives the pure hierarchy 1+1, 2+2, 4+4, ... Otherwise the clusters of a level
/// are sorted by size and paired neighbour to neighbour; an odd one out waits for the next level, so
/// at most one merge per level joins clusters of unequal size (documented in docs/aggregates.md).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "sand/core/cell_grid.hpp"
#include "sand/aggregate/generators.hpp"
#include "sand/core/error.hpp"
#include "sand/core/quaternion.hpp"

namespace sand::aggregate::detail {
namespace {

constexpr std::size_t kMaxTrajectories = 1'000'000;

void centre(std::vector<Vec3>& p) {
  Vec3 c{};
  for (const auto& x : p) c += x;
  c /= static_cast<double>(p.size());
  for (auto& x : p) x -= c;
}

double rmax_of(const std::vector<Vec3>& p) {
  double r2 = 0;
  for (const auto& x : p) r2 = std::max(r2, norm2(x));
  return std::sqrt(r2);
}

/// B collides with A (both centred on their centres of mass); returns the merged cluster.
std::vector<Vec3> collide(const std::vector<Vec3>& A, std::vector<Vec3> B, Rng& rng, std::size_t& trajectories) {
  const Quaternion q = rng.rotation();
  for (auto& x : B) x = rotate(q, x);
  const double ra = rmax_of(A), rb = rmax_of(B);
  CellGrid grid(2.0);
  for (std::uint32_t i = 0; i < A.size(); ++i) grid.insert(i, A[i]);
  const double clear2 = std::pow(2.0 * (1.0 + kClearance), 2);
  for (;;) {
    if (++trajectories > kMaxTrajectories)
      throw Error(fmt::format("bcca: gave up after {} trajectories joining clusters of {} and {} monomers", kMaxTrajectories,
                              A.size(), B.size()));
    const Vec3 d = rng.unit_vector();
    Vec3 e1, e2;
    perpendicular_basis(d, e1, e2);
    const double r = (ra + rb + 2.0) * std::sqrt(rng.uniform());
    const double ph = 2.0 * std::numbers::pi * rng.uniform();
    const Vec3 o = r * (std::cos(ph) * e1 + std::sin(ph) * e2) - (ra + rb + 4.0) * d;  // start of B's centre
    double best_t = INFINITY;
    std::uint32_t bi = 0, bj = 0;
    for (std::uint32_t j = 0; j < B.size(); ++j) {
      const Vec3 s = B[j] + o;
      for (std::uint32_t i = 0; i < A.size(); ++i) {
        const Vec3 w = A[i] - s;
        const double b = dot(w, d);
        if (b + 2.0 < 0.0) continue;  // behind
        const double qq = norm2(w) - b * b;
        if (qq >= 4.0) continue;
        const double t = b - std::sqrt(4.0 - qq);
        if (t < best_t) {
          best_t = t;
          bi = i;
          bj = j;
        }
      }
    }
    if (!std::isfinite(best_t)) continue;
    // Shift B so that the touching pair is at exactly 2a.
    const Vec3 sj = B[bj] + o + best_t * d;
    const Vec3 target = A[bi] + 2.0 * normalized(sj - A[bi]);
    const Vec3 shift = o + best_t * d + (target - sj);
    bool ok = true;
    for (std::uint32_t j = 0; j < B.size() && ok; ++j) {
      const Vec3 x = B[j] + shift;
      grid.for_each_near(x, [&](std::uint32_t i) {
        if (!(i == bi && j == bj) && norm2(x - A[i]) < clear2) ok = false;
      });
    }
    if (!ok) continue;  // a second pair within the tolerance: draw again (keeps one contact per merge)
    std::vector<Vec3> merged = A;
    merged.reserve(A.size() + B.size());
    for (const auto& x : B) merged.push_back(x + shift);
    centre(merged);
    return merged;
  }
}

}  // namespace

std::vector<Vec3> bcca(std::size_t n, Rng& rng, nlohmann::json& info) {
  std::vector<std::vector<Vec3>> level(n, std::vector<Vec3>{Vec3{0, 0, 0}});
  std::size_t trajectories = 0, unequal = 0;
  while (level.size() > 1) {
    std::stable_sort(level.begin(), level.end(), [](const auto& a, const auto& b) { return a.size() < b.size(); });
    // random pairing among the clusters of each size class: shuffle within runs of equal size
    for (std::size_t s = 0; s < level.size();) {
      std::size_t e = s;
      while (e < level.size() && level[e].size() == level[s].size()) ++e;
      for (std::size_t k = e - s; k > 1; --k) std::swap(level[s + k - 1], level[s + rng.below(k)]);
      s = e;
    }
    std::vector<std::vector<Vec3>> next;
    next.reserve(level.size() / 2 + 1);
    std::size_t k = 0;
    for (; k + 1 < level.size(); k += 2) {
      if (level[k].size() != level[k + 1].size()) ++unequal;
      next.push_back(collide(level[k], std::move(level[k + 1]), rng, trajectories));
    }
    if (k < level.size()) next.push_back(std::move(level[k]));
    level = std::move(next);
  }
  info["trajectories"] = trajectories;
  info["unequal_merges"] = unequal;
  return std::move(level[0]);
}

}  // namespace sand::aggregate::detail
