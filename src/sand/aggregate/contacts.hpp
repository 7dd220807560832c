#pragma once
/// \file contacts.hpp
/// Input checks of an aggregate's contact graph: an aggregate read from a file should be one
/// connected piece, but a file written with few digits (6 significant digits leave gaps of
/// ~4e-6 of a diameter) has contacts that the collision set-up, which bonds pairs within
/// 2a (1 + 1e-6), would miss. snap_near_contacts closes such near-contacts (docs/file-format.md).
#include <cstddef>

#include "sand/aggregate/aggregate.hpp"

namespace sand::aggregate {

struct SnapReport {
  int components = 1;         // connected pieces when pairs within 2a (1 + snap_tol) count as touching
  std::size_t snapped = 0;    // pairs whose gap was in (bond_tol, snap_tol] of 2a and was closed
  double largest_gap = 0;     // largest such gap [fraction of 2a]
  bool converged = true;      // every near-contact ends within 2a (1 + bond_tol / 2)
};

/// Gaps (d - 2a) / 2a up to `snap_tol` are contacts; those above `bond_tol` are closed by moving
/// both monomers along their axis until d = 2a (a few sweeps, moves of order snap_tol a). Pairs at
/// or inside contact are left alone. When the aggregate falls into several pieces at snap_tol,
/// nothing is moved and report.components says how many.
[[nodiscard]] SnapReport snap_near_contacts(Aggregate& agg, double snap_tol = 1e-4, double bond_tol = 1e-6);

}  // namespace sand::aggregate
