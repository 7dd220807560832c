#pragma once
/// \file analysis_impl.hpp
/// Private to the analysis's own files (analysis.hpp is its public face). analysis.hpp's functions
/// are defined by job:
///   analysis.cpp            b weights, the names of the fit choices, the grouping into points
///                           (analyse), the points' JSON
///   analysis_records.cpp    a results record -> Collision; select_compatible
///   analysis_fit.cpp        F(m) and the fits (fit_weighted, slope_likelihood, fit_value)
///   analysis_bootstrap.cpp  the bootstrap intervals of a b-averaged point (below)
/// The tables are written by tables.hpp and compared by comparison.hpp.
#include <cstdint>
#include <utility>
#include <vector>

#include "sand/analysis/analysis.hpp"

namespace sand::analysis {

/// The share-`level` central interval of each quantity over bootstrap replicates of one
/// b-averaged point: `strata` holds, per impact parameter, the collisions run there and its
/// weight; a replicate redraws each stratum's collisions with replacement (misses handled as
/// in the estimate) and refits. Percentile interval, the replicates' NaNs (an undefined
/// phi_ratio) left out.
/// Cluster bootstrap: with several aggregate realisations at every b, R - 1 of the R
/// realisations are drawn, then m - 1 of each one's m orientations at each b; with one, the
/// orientations of each stratum alone (n - 1 of n, McCarthy & Snowden 1985). Fills p.interval,
/// p.interval_complete and p.bootstrap_replicates; `seed` seeds the draws.
void bootstrap_point(Point& p, const std::vector<std::pair<double, std::vector<const Collision*>>>& strata,
                     const FitOptions& o, std::uint64_t seed);

}  // namespace sand::analysis
