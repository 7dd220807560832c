#pragma once
/// \file comparison.hpp
/// Comparisons of our recipe tables with the seed's: cell by cell (compare_tables, the last
/// function below), and one that can tell agreement from noise (issue 22; docs/reproduction.md,
/// "How the tables are compared").
///
/// Per cell of a seed table (its nodes; ours looked up at the nearest row within 5 % and column
/// within 0.02, as compare_tables):
///   d = T(sand) - T(seed),  z = d / sqrt(s_sand^2 + s_seed^2),
/// T the identity, or log10(max(x, floor)) for the tables that span decades (M_r: floor 1e-3,
/// ejected mass: floor 0.1 projectile masses). A cell is trivial, and left out, when both sides
/// are 0 by convention (q = 0 both; T at the floor both).
///   s_sand = max(half the 68 % bootstrap interval, sand's own roughness along energy),
///   s_seed = the seed table's roughness along energy,
/// roughness = the RMS residual of each interior row from the linear interpolation (in log E)
/// of its two neighbours, divided by sqrt(1 + a^2 + (1 - a)^2) (what white noise of standard
/// deviation s gives), per table and energy range: for sand over its non-trivial cells, for the
/// seed over all its cells but its q = 0 (a convention), whatever part of the grid we ran.
/// Curvature of the true curve counts as roughness, so s_seed is an upper estimate of its noise.
/// Reported per table and energy range (low / high: E >= 0.9 N E_br, >= 1.3 N E_roll,
/// >= 3 N_mu E_br): cells, chi^2 per cell, the share with |z| < 2, the mean signed difference
/// (a bias is not noise) with its standard error, the RMS difference.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sand::analysis {

/// One table and energy range of the fair comparison.
struct FairSummary {
  std::string table, range;  // range: "low", "high" or "all"
  std::size_t cells = 0, trivial = 0, without_sand = 0;
  double chi2_per_cell = 0, share_within_2 = 0, bias = 0, bias_se = 0, rms = 0;
  double s_seed = 0, s_sand_median = 0;
  bool in_log = false;
};

/// The transform T of a table's values (log10 with its floor, or the identity) and whether a
/// pair of values is trivial (both 0 by convention).
[[nodiscard]] double comparison_transform(const std::string& table, double x);
[[nodiscard]] bool comparison_trivial(const std::string& table, double sand, double seed);
/// Roughness along energy of a column-major set of transformed values: rows (energies, ascending)
/// and per row a value (NaN = leave out). Returns NaN when no interior row has both neighbours.
[[nodiscard]] double roughness_along_energy(const std::vector<double>& energies, const std::vector<double>& values);

/// The fair comparison of dir/<table>.csv (with dir/interval/<table>_lo.csv, _hi.csv) against
/// reference/<table>.csv for every shipped table present in both. Returns the summaries (per
/// table: low, high and all) and fills `cells` with every compared cell (z, d, s_sand, s_seed).
[[nodiscard]] std::vector<FairSummary> fair_comparison(const std::string& dir, const std::string& reference,
                                                       nlohmann::json& cells);

/// The summaries as a markdown table, with the tolerances for the mean difference.
[[nodiscard]] std::string fair_comparison_markdown(const std::vector<FairSummary>& summaries);

/// Cell-by-cell comparison of dir/<name>.csv with reference/<name>.csv for every shipped table
/// name present in both, at the reference's nodes (nearest row by energy within 5%, nearest
/// column by phi within 0.02). Returns a printable report and fills `json` with the cells.
[[nodiscard]] std::string compare_tables(const std::string& dir, const std::string& reference, nlohmann::json& json);

}  // namespace sand::analysis
