#include "sand/aggregate/contacts.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

#include "sand/core/cell_grid.hpp"
#include "sand/aggregate/union_find.hpp"

namespace sand::aggregate {

SnapReport snap_near_contacts(Aggregate& agg, double snap_tol, double bond_tol) {
  SnapReport rep;
  const std::size_t n = agg.size();
  if (n < 2) return rep;
  const double two_a = 2.0 * agg.monomer_radius;
  const double reach = two_a * (1.0 + snap_tol);

  // Every pair within reach, and the pieces they make.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  UnionFind sets(n);
  CellGrid grid(reach);
  for (std::uint32_t i = 0; i < n; ++i) {
    grid.for_each_near(agg.positions[i], [&](std::uint32_t j) {
      const double d = norm(agg.positions[i] - agg.positions[j]);
      if (d > reach) return;
      pairs.emplace_back(j, i);
      sets.unite(i, j);
      const double gap = (d - two_a) / two_a;
      if (gap > bond_tol) {
        ++rep.snapped;
        rep.largest_gap = std::max(rep.largest_gap, gap);
      }
    });
    grid.insert(i, agg.positions[i]);
  }
  rep.components = static_cast<int>(sets.count());
  if (rep.components > 1 || rep.snapped == 0) return rep;

  // Close the gaps: Gauss-Seidel sweeps over the near pairs, each pulled to d = 2a exactly.
  const double done = two_a * (1.0 + 0.5 * bond_tol);
  rep.converged = false;
  for (int sweep = 0; sweep < 200 && !rep.converged; ++sweep) {
    rep.converged = true;
    for (const auto& [i, j] : pairs) {
      Vec3& p = agg.positions[i];
      Vec3& q = agg.positions[j];
      const Vec3 u = q - p;
      const double d = norm(u);
      if (d <= done) continue;
      rep.converged = false;
      const Vec3 shift = u * (0.5 * (d - two_a) / d);
      p += shift;
      q -= shift;
    }
  }
  return rep;
}

}  // namespace sand::aggregate
