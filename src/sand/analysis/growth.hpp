#pragma once
/// \file growth.hpp
/// Growth efficiency and growth threshold of a sweep (issue 25; docs/ice.md).
///
/// The growth efficiency of one collision (Wada et al. 2009, 2013; Hasegawa et al. 2021):
///   f_gro = (M_largest - M_target) / M_projectile,
/// with M_largest the heaviest fragment after the collision, M_target the mass of the larger
/// aggregate before it (the record's N2) and M_projectile the smaller (N1). f_gro = 1: perfect
/// sticking; 0: the target is left as heavy as it was (a miss, a bounce, or as much eroded as
/// gained); < 0: the target lost mass (about -1 for equal masses shattered into small pieces).
///
/// Per velocity, f_gro is averaged over the orientations at each b and over b with the seed's area
/// weights (analysis.hpp, b_weights). The growth threshold v_gro is the lowest velocity where the
/// b-averaged f_gro(v) falls from above 0 to 0 or below, linearly interpolated in v between the
/// two bracketing velocities. Its interval comes from a bootstrap of whole curves: each replicate
/// draws R - 1 of the R aggregate realisations with replacement (one realisation holds the same
/// pair of aggregates at every v and b, so the curve's points are not independent) and, within a
/// realisation, m - 1 of its m orientations at each (v, b) (McCarthy & Snowden, as analysis_bootstrap.cpp),
/// recomputes f_gro(v) and its crossing. With one realisation, the orientations alone are drawn.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sand/analysis/analysis.hpp"

namespace sand::analysis {

/// (largest fragment - N2) / N1 of one collision, in monomer masses; N1 <= N2 is the projectile.
[[nodiscard]] double growth_efficiency(const Collision& c);

/// The lowest v where f(v) falls from > 0 to <= 0, interpolated linearly between the two
/// velocities. `below` is set when f <= 0 already at the first velocity, `above` when f stays > 0
/// at every velocity (then the result is NaN). Velocities must be increasing.
struct Crossing {
  double v = 0;
  bool below = false, above = false;
  [[nodiscard]] bool found() const { return !below && !above; }
};
[[nodiscard]] Crossing growth_crossing(const std::vector<double>& v, const std::vector<double>& f);

struct GrowthOptions {
  BWeights b_scheme = BWeights::midpoint;
  int bootstrap = 1000;        // whole-curve replicates (0 = no intervals)
  double interval_level = 0.68;
  std::uint64_t bootstrap_seed = 2009;
  std::string model;           // "" = every model in the results, one curve set each
  bool allow_mixed_versions = false;
};

/// bootstrap, interval_level and bootstrap_seed against the analysis's limits; growth_curves()
/// calls it first.
void check_growth_options(const GrowthOptions& o);

struct GrowthPoint {
  double velocity = 0;          // cm/s
  double f_gro = 0;             // b-averaged
  double lo = 0, hi = 0;        // bootstrap interval (= f_gro without replicates)
  double e_over_n_ebr = 0;      // the records' E / (N E_br), averaged
  std::size_t collisions = 0, misses = 0, unsettled = 0;
  std::vector<double> b_values, f_per_b;  // orientation-averaged f_gro at each b
};

struct GrowthCurve {
  std::string class_name, model, material;
  double mass_ratio = 1;        // N1 / N2
  double n_projectile = 0, n_target = 0;
  std::size_t realisations = 0;
  std::vector<GrowthPoint> points;  // increasing velocity
  /// Velocities [cm/s] left out because some impact parameter has no collision there yet.
  std::vector<double> dropped_velocities;
  Crossing threshold;               // of the estimate
  /// The threshold's bootstrap interval (cm/s) over the replicates that cross inside the grid;
  /// `share_below` / `share_above` of the replicates cross below the first / above the last velocity.
  double threshold_lo = 0, threshold_hi = 0, share_below = 0, share_above = 0;
  int replicates = 0;
};

/// Curves per (model, material, class, mass ratio), sorted by those keys. A velocity not run at
/// every impact parameter is left out (GrowthCurve::dropped_velocities). Throws sand::Error for
/// records that may not be averaged together (select_compatible) or a group without a complete velocity.
/// The records' collisions, each id once (`duplicates`, if given, counts the repeats).
[[nodiscard]] std::vector<Collision> unique_collisions(const std::vector<nlohmann::json>& records, std::size_t* duplicates = nullptr);

[[nodiscard]] std::vector<GrowthCurve> growth_curves(const std::vector<Collision>& collisions, const GrowthOptions& options);

[[nodiscard]] nlohmann::json growth_json(const std::vector<GrowthCurve>& curves, const GrowthOptions& options);

}  // namespace sand::analysis
