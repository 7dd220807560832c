#include "sand/collision/fragments.hpp"

#include <cstddef>
#include <numbers>
#include <vector>

#include "sand/aggregate/structure.hpp"
#include "sand/aggregate/union_find.hpp"
#include "sand/core/cell_grid.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <numeric>

namespace sand::collision {

std::vector<int> connected_components(std::size_t n,
                                      std::span<const std::pair<std::uint32_t, std::uint32_t>> contacts) {
  aggregate::UnionFind sets(n);
  for (const auto& [i, j] : contacts) sets.unite(i, j);
  return sets.labels();
}

std::vector<FragmentMotion> fragment_motion(std::span<const int> labels, std::span<const Vec3> x,
                                            std::span<const Vec3> v, std::span<const Vec3> omega,
                                            double monomer_mass, double monomer_inertia) {
  const int k = labels.empty() ? 0 : *std::max_element(labels.begin(), labels.end()) + 1;
  std::vector<FragmentMotion> f(static_cast<std::size_t>(k));
  for (std::size_t i = 0; i < labels.size(); ++i) {
    auto& g = f[static_cast<std::size_t>(labels[i])];
    g.n += 1;
    g.centre += x[i];
    g.velocity += v[i];
  }
  for (auto& g : f) {
    g.centre /= static_cast<double>(g.n);
    g.velocity /= static_cast<double>(g.n);
  }
  // Angular momentum about the fragment's centre and its inertia tensor (point masses plus the
  // spheres' own inertia), then the internal kinetic energy.
  std::vector<Eigen::Matrix3d> inertia(f.size(), Eigen::Matrix3d::Zero());
  std::vector<Eigen::Vector3d> angular(f.size(), Eigen::Vector3d::Zero());
  std::vector<double> kinetic(f.size(), 0.0);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const auto c = static_cast<std::size_t>(labels[i]);
    const Vec3 r = x[i] - f[c].centre;
    f[c].extent = std::max(f[c].extent, norm(r));
    const Vec3 u = v[i] - f[c].velocity;
    const Vec3 l = monomer_mass * cross(r, u) + monomer_inertia * omega[i];
    angular[c] += Eigen::Vector3d(l.x, l.y, l.z);
    const Eigen::Vector3d re(r.x, r.y, r.z);
    inertia[c] += monomer_mass * (re.squaredNorm() * Eigen::Matrix3d::Identity() - re * re.transpose()) +
                  monomer_inertia * Eigen::Matrix3d::Identity();
    kinetic[c] += 0.5 * monomer_mass * norm2(u) + 0.5 * monomer_inertia * norm2(omega[i]);
  }
  for (std::size_t c = 0; c < f.size(); ++c) {
    // Rigid rotation energy 1/2 L . I^-1 L; a lone monomer's spin is its own rigid rotation.
    const Eigen::Vector3d w = inertia[c].ldlt().solve(angular[c]);
    f[c].spin = {w.x(), w.y(), w.z()};
    const double rigid = 0.5 * angular[c].dot(w);
    f[c].internal_kinetic = std::max(0.0, kinetic[c] - rigid);
  }
  return f;
}

bool all_receding(std::span<const FragmentMotion> fragments, double contact_distance) {
  for (std::size_t a = 0; a < fragments.size(); ++a) {
    for (std::size_t b = a + 1; b < fragments.size(); ++b) {
      const Vec3 dx = fragments[a].centre - fragments[b].centre;
      const Vec3 dv = fragments[a].velocity - fragments[b].velocity;
      const double approach = dot(dx, dv);
      if (approach >= 0.0) continue;
      // Closest approach of the centres on straight lines, at t* = -dx.dv / |dv|^2 > 0.
      const double closest2 = norm2(dx) - approach * approach / norm2(dv);
      const double reach = fragments[a].extent + fragments[b].extent + contact_distance;
      if (closest2 <= reach * reach) return false;
    }
  }
  return true;
}

std::size_t pairs_that_can_meet(std::span<const FragmentMotion> fragments, double contact_distance, double horizon) {
  std::size_t count = 0;
  for (std::size_t a = 0; a < fragments.size(); ++a) {
    for (std::size_t b = a + 1; b < fragments.size(); ++b) {
      const Vec3 dx = fragments[a].centre - fragments[b].centre;
      const Vec3 dv = fragments[a].velocity - fragments[b].velocity;
      const double reach = fragments[a].extent + fragments[b].extent + contact_distance;
      const double d2 = norm2(dx), r2 = reach * reach;
      const double approach = dot(dx, dv);
      if (approach >= 0.0) continue;  // receding (their extents may still overlap)
      if (d2 <= r2) {
        ++count;  // approaching and within reach now
        continue;
      }
      // |dx + dv t| = reach: the first root, if real, is when they come within reach.
      const double v2 = norm2(dv);
      const double disc = approach * approach - v2 * (d2 - r2);
      if (disc < 0.0) continue;  // they pass farther apart
      const double t_enter = (-approach - std::sqrt(disc)) / v2;
      if (t_enter <= horizon) ++count;
    }
  }
  return count;
}

std::size_t receding_pairs_in_reach(std::span<const int> labels, std::span<const Vec3> x,
                                    std::span<const FragmentMotion> motion, std::span<const int> which,
                                    double contact_distance, double window) {
  std::size_t count = 0;
  std::vector<std::uint32_t> members_a, members_b;
  CellGrid grid;
  for (std::size_t p = 0; p < which.size(); ++p) {
    for (std::size_t q = p + 1; q < which.size(); ++q) {
      const FragmentMotion& a = motion[static_cast<std::size_t>(which[p])];
      const FragmentMotion& b = motion[static_cast<std::size_t>(which[q])];
      const Vec3 dx = a.centre - b.centre;
      const Vec3 dv = a.velocity - b.velocity;
      const double reach = a.extent + b.extent + contact_distance;
      if (dot(dx, dv) < 0.0 || norm2(dx) > reach * reach) continue;  // approaching (the other test) or apart
      const double closing = norm(dv) + norm(a.spin) * a.extent + norm(b.spin) * b.extent;  // [cm/s]
      const double within = contact_distance + closing * window;
      if (within >= reach + a.extent + b.extent) {  // every monomer pair is that close
        ++count;
        continue;
      }
      // Is any monomer of b within `within` of a monomer of a? A grid of a's monomers, cells of
      // that edge; b's monomers look in the 27 cells around them.
      members_a.clear();
      members_b.clear();
      for (std::size_t i = 0; i < labels.size(); ++i) {
        if (labels[i] == which[p]) members_a.push_back(static_cast<std::uint32_t>(i));
        if (labels[i] == which[q]) members_b.push_back(static_cast<std::uint32_t>(i));
      }
      grid.reset(within);
      grid.reserve(members_a.size());
      for (const std::uint32_t i : members_a) grid.insert(i, x[i]);
      const double w2 = within * within;
      bool near = false;
      for (std::size_t k = 0; k < members_b.size() && !near; ++k) {
        const Vec3 xb = x[members_b[k]];
        grid.for_each_near(xb, [&](std::uint32_t i) { near = near || norm2(x[i] - xb) < w2; });
      }
      count += near;
    }
  }
  return count;
}

double body_frame_phi(std::span<const Vec3> x, double monomer_radius, std::size_t directions, int threads) {
  const std::size_t n = x.size();
  if (n == 0) return 0.0;
  Vec3 c;
  for (const auto& p : x) c += p;
  c /= static_cast<double>(n);
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (const auto& p : x) {
    const Eigen::Vector3d r(p.x - c.x, p.y - c.y, p.z - c.z);
    s += r * r.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(s);
  Eigen::Matrix3d axes = es.eigenvectors();  // columns: principal axes
  // Each axis's sign from the fragment itself (positive third moment along it), so that a
  // turned copy gets the same body-frame coordinates, not a mirror image.
  for (int k = 0; k < 3; ++k) {
    double m3 = 0.0;
    for (const auto& p : x) {
      const double t = axes(0, k) * (p.x - c.x) + axes(1, k) * (p.y - c.y) + axes(2, k) * (p.z - c.z);
      m3 += t * t * t;
    }
    if (m3 < 0.0) axes.col(k) *= -1.0;
  }
  aggregate::Aggregate body;
  body.monomer_radius = monomer_radius;
  body.positions.reserve(n);
  for (const auto& p : x) {
    const Eigen::Vector3d r = axes.transpose() * Eigen::Vector3d(p.x - c.x, p.y - c.y, p.z - c.z);
    body.positions.push_back({r(0), r(1), r(2)});
  }
  const std::vector<Vec3> use = aggregate::orientation_directions(directions, 1);
  // The directions in parallel, summed in order afterwards: the same sum on any thread count.
  std::vector<double> areas(use.size());
  const auto count = static_cast<std::ptrdiff_t>(use.size());
#pragma omp parallel for num_threads(std::max(1, threads)) schedule(dynamic, 1) if (threads > 1)
  for (std::ptrdiff_t k = 0; k < count; ++k)
    areas[static_cast<std::size_t>(k)] = aggregate::projected_area_exact(body, use[static_cast<std::size_t>(k)]);
  double sigma = 0.0;
  for (const double a : areas) sigma += a;
  sigma /= static_cast<double>(use.size());
  const double r_sigma = std::sqrt(sigma / std::numbers::pi);
  const double q = monomer_radius / r_sigma;
  return static_cast<double>(n) * q * q * q;
}

std::array<double, 3> gyration_eigenvalues(std::span<const Vec3> x) {
  Vec3 c;
  for (const auto& p : x) c += p;
  c /= static_cast<double>(x.size());
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  for (const auto& p : x) {
    const Eigen::Vector3d r(p.x - c.x, p.y - c.y, p.z - c.z);
    s += r * r.transpose();
  }
  s /= static_cast<double>(x.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(s);
  const auto e = es.eigenvalues();  // ascending
  return {e(2), e(1), e(0)};
}

}  // namespace sand::collision
