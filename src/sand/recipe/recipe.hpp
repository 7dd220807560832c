#pragma once
/// \file recipe.hpp
/// The collision recipe of Paszun & Dominik 2009 (the seed, section "The Recipe"), as a library
/// for coagulation codes. One evaluation is a few table look-ups (no allocation).
///
/// Selection (seed Fig. algorithm-globloc), with E = mu v^2/2 and N = N1 + N2:
///   E < 5 E_roll                                  -> hit-and-stick
///   else m_small/m_large > 0.1 or E > 5 N E_br    -> global   (0.1: kLocalMassRatio, core/scaling.hpp)
///   else                                          -> local
/// With tables over the mass ratio (mass-ratio/<quantity>.csv beside the seven, written by
/// `sand analyse` from a sweep over mass ratios; issue 26) and BranchRule::automatic, every
/// collision that is not hit-and-stick and whose m_small/m_large lies inside their mass-ratio axis
/// takes the mass-ratio branch instead: q, M_r, M_G, sigma_G, phi_ratio (and every other
/// quantity the folder holds) interpolated in log(m_small/m_large), log energy and phi -- between
/// two ratio slices along the line on which the quantity's own energy scaling (its registry axis:
/// E/N for the seed's global quantities, E/N_mu for the erosion and the new ones) is constant,
/// the normalisation under which each varies least across the ratio (docs/mass-ratio.md) --, the
/// distribution built as in the global branch. BranchRule::seed keeps the seed's rule.
/// Collisions of different phi use <phi>_m = (phi1 m1 + phi2 m2)/(m1 + m2) (seed eq. psig-mw).
///
/// Global branch: fragment mass spectrum (seed eq. fit-function)
///   F(m) = dM/dln m = xi1 m^q                   on [m0, M/4]     (power law, mass M_r/(1+M_r) M)
///        + m * xi2 N(m; M_G M, sigma_G M)        on [m0, M]       (Gaussian, mass 1/(1+M_r) M)
/// with M = m1 + m2. The Gaussian is read as a Gaussian in dM/dm, so that M_G is exactly the
/// mass-weighted mean of seed eq. mean-gaussian; both components are normalised to their mass
/// exactly (the truncated Gaussian through erf). The large fragments get phi = <phi>_m x
/// phi_ratio(E/(N E_roll)); small (power-law) fragments get phi = (m/m0)^(-1/3) (seed eq.
/// psig-small prints +1/3, a sign typo: a filling factor above 1 is impossible).
///
/// Local branch: ejected mass m_ej = table(E/(N_mu E_br)) x m_small; the target (mass M - m_ej)
/// keeps phi_target x phi_ratio(E/(N E_roll)); the ejecta follow the power law with the slope
/// of the global q table at E/(N_mu E_br) (the seed gives no local slope) on [m0, min(m_ej, M/4)].
///
/// Hit-and-stick: the masses merge; the volumes (V_i = N_i V0 / phi_i) combine by the void-volume
/// rule of Okuzumi, Tanaka & Sakagami 2009 (ApJ 707, 1247), which Okuzumi, Tanaka, Kobayashi &
/// Wada 2012 (ApJ 752, 106, sect. 2) use for hit-and-stick collisions:
///   V_1+2 = V_1 + V_2 + V_void,  V_void = min(0.99 - 1.03 ln(2 / (1 + V_1/V_2)), 6.94) V_2,
/// with V_1 >= V_2 (hit_and_stick_volume below). Equal aggregates give 2.99 V (BCCA, D_f ~ 1.9);
/// a monomer on a large aggregate adds 7.94 V0 (BPCA, phi -> 0.126). See docs/recipe.md for what
/// of this was checked against which source.
///
/// Slope conventions (never converted silently): the seed's q is the slope of the mass per
/// logarithmic mass interval, F(m) = f(m) m^2 ~ m^q; the number density per unit mass is
/// f(m) ~ m^(q-2) (DustPy-style n(m) ~ m^gamma has gamma = q - 2).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sand/core/material.hpp"
#include "sand/recipe/energy.hpp"
#include "sand/recipe/quantities.hpp"
#include "sand/recipe/table.hpp"

namespace sand {
class Rng;
}

namespace sand::recipe {

enum class Branch : int { hit_and_stick = 0, local = 1, global = 2, mass_ratio = 3 };
[[nodiscard]] std::string_view branch_name(Branch b);

/// Volume of the hit-and-stick product of aggregates with volumes v_large >= v_small > 0 (any
/// unit; the arguments are swapped if needed): v_large + v_small + V_void with
/// V_void = min(0.99 - 1.03 ln(2 / (1 + v_large/v_small)), 6.94) v_small (Okuzumi et al. 2009).
[[nodiscard]] double hit_and_stick_volume(double v_large, double v_small);

/// The seven tables; each file is <dir>/<name>.csv with the names in kTableNames.
struct TableSet {
  Table global_q, global_M_r, global_M_G, global_sigma_G, global_phi_ratio;
  Table local_ejected_mass, local_phi_ratio;
};
inline constexpr std::array<std::string_view, 7> kTableNames{
    "global_q", "global_M_r", "global_M_G", "global_sigma_G", "global_phi_ratio", "local_ejected_mass", "local_phi_ratio"};
/// Loads and validates the seven tables of a directory (each must declare one of the row axes
/// E_over_N_Ebr, E_over_N_Eroll, E_over_Nmu_Ebr and the column axis phi_ini). Throws sand::Error.
[[nodiscard]] TableSet load_tables(const std::string& dir);
/// Writes the seven tables as <dir>/<name>.csv (validated; the directory must exist).
void save_tables(const std::string& dir, const TableSet& tables);
/// Tables over the mass ratio, one per registered quantity present (recipe/quantities.hpp), each
/// with the outer axis mass_ratio (log), a known energy row axis and the column axis phi_ini.
struct RatioTables {
  std::array<std::optional<Table>, kQuantityCount> table;
  std::string dir;  // where they were read ("" = none)
  /// q, M_r, M_G, sigma_G and phi_ratio present: enough to build a distribution.
  [[nodiscard]] bool usable() const;
  /// The mass ratios every table covers: [ratio_min, ratio_max] (0, 0 when unusable).
  double ratio_min = 0, ratio_max = 0;
};
/// Reads <dir>/<quantity>.csv for every registered quantity found there; a missing directory
/// gives empty tables. Throws sand::Error for a malformed table or a wrong axis.
[[nodiscard]] RatioTables load_ratio_tables(const std::string& dir);

/// Which branches the recipe may use: automatic (the mass-ratio tables where they cover the
/// ratio, the seed's rule elsewhere) or seed (the seed's rule always).
enum class BranchRule { automatic, seed };
[[nodiscard]] BranchRule parse_branch_rule(std::string_view name, std::string_view what = "branch");

/// $SAND_RECIPE_TABLES if set, else the data/recipe folder of the source tree this was built from.
[[nodiscard]] std::string default_table_dir();

/// The inputs of one collision (cgs).
struct Collision {
  double m1;    // [g]
  double m2;    // [g]
  double phi1;  // filling factor (0, 1]
  double phi2;  // filling factor (0, 1]
  double v;     // relative velocity [cm/s]
};

/// The fragment mass distribution of one outcome, continuous part plus up to two single
/// fragments ("lumps": the merged aggregate, the local-branch target). Masses in g.
struct Distribution {
  double m0 = 0;     // monomer mass [g]
  double total = 0;  // m1 + m2 [g]
  // power law dM/dln m = xi1 m^q on [pl_lo, pl_hi] holding pl_mass
  double pl_mass = 0, q = 0, pl_lo = 0, pl_hi = 0;
  // Gaussian dM/dm ~ exp(-(m - g_mean)^2 / (2 g_sigma^2)) on [g_lo, g_hi] holding g_mass
  double g_mass = 0, g_mean = 0, g_sigma = 0, g_lo = 0, g_hi = 0;
  double g_phi = 1;  // filling factor of the Gaussian fragments
  int n_lumps = 0;
  std::array<double, 2> lump_mass{0, 0};
  std::array<double, 2> lump_phi{1, 1};

  /// Mass [g] of fragments with m < x (continuous part integrated analytically).
  [[nodiscard]] double mass_below(double x) const;
  /// Continuous part of F(m) = dM/dln m [g] at m.
  [[nodiscard]] double dM_dlnm(double m) const;
  /// f(m) = F(m) / m^2: number of fragments per unit mass interval [1/g].
  [[nodiscard]] double number_density(double m) const { return dM_dlnm(m) / (m * m); }
  /// Filling factor of a power-law fragment of mass m: (m/m0)^(-1/3).
  [[nodiscard]] double small_fragment_phi(double m) const;
};

struct Outcome {
  Branch branch = Branch::hit_and_stick;
  Energies energies{};
  bool in_domain = true;  // every table look-up was inside the tabulated domain (no clamping)
  double m_total = 0;     // m1 + m2 [g]
  double mass_ratio = 0;  // m_small / m_large [-]
  double phi_mean = 0;    // <phi>_m [-]
  // Per-branch keys (always filled, see docs/recipe.md):
  double q = 0;          // power-law slope (global: table; local: ejecta slope; hit-and-stick: 0)
  double M_r = 0;        // power-law mass over large-fragment mass
  double M_G = 1;        // mean large-fragment mass over m_total
  double sigma_G = 0;    // width of the large-fragment component over m_total (0: one fragment)
  double phi_ratio = 1;  // phi of the large fragment(s) over phi_ini
  double phi_large = 0;  // phi of the large fragment(s) / target / merged aggregate
  double ejected_mass = 0;  // [g] mass in the power law (local: ejecta; global: M_r/(1+M_r) M)
  double ejected_over_projectile = 0;  // local table value (0 elsewhere)
  /// Every registered quantity the branch's tables give (NaN where none does): in the
  /// mass-ratio branch all those of its folder, elsewhere q, M_r, M_G, sigma_G, phi_ratio.
  std::array<double, kQuantityCount> quantities{};
  Distribution distribution;
};

/// One discrete fragment of a sampled outcome.
struct Fragment {
  std::int64_t monomers;  // integer monomer count >= 1
  double phi;             // filling factor
  int component;          // 0 power law, 1 Gaussian, 2 lump (merged aggregate / target)
};

class Recipe {
 public:
  /// Quartz (the seed's material) and the tables in default_table_dir().
  Recipe();
  Recipe(const Material& material, TableSet tables);
  /// The seven tables of table_dir, and the mass-ratio tables of table_dir/mass-ratio if present.
  Recipe(const Material& material, const std::string& table_dir, BranchRule rule = BranchRule::automatic);

  [[nodiscard]] const Material& material() const { return material_; }
  [[nodiscard]] const MaterialScales& scales() const { return scales_; }
  [[nodiscard]] const TableSet& tables() const { return tables_; }
  [[nodiscard]] const RatioTables& ratio_tables() const { return ratio_; }
  [[nodiscard]] BranchRule branch_rule() const { return rule_; }
  /// Replaces the mass-ratio tables (validated; an empty set turns the branch off).
  void set_ratio_tables(RatioTables tables);
  void set_branch_rule(BranchRule rule) { rule_ = rule; }

  /// Throws sand::Error naming the argument (m1, m2, phi1, phi2, v) and its value: masses must
  /// be finite and >= one monomer mass, phi in (0, 1], v finite and >= 0.
  void check(const Collision& c) const;
  /// check() then evaluate_unchecked().
  [[nodiscard]] Outcome evaluate(const Collision& c) const;
  /// The recipe without input checks (for vectorised callers that checked already).
  [[nodiscard]] Outcome evaluate_unchecked(const Collision& c) const;

  /// Discrete fragments of one outcome; the monomer counts add up exactly to
  /// round(m1/m0) + round(m2/m0). Reproducible for a given Rng state. The integer count goes
  /// to the components in the ratio M_r : 1; power-law sizes are drawn from the number density
  /// (dN/dln k ~ k^(q-1)) on [1, min(M/4, left)], Gaussian sizes from G (mass-weighted) on
  /// [1, left]; the last fragment of a component takes what is left.
  [[nodiscard]] std::vector<Fragment> sample(const Outcome& o, Rng& rng) const;
  [[nodiscard]] std::vector<Fragment> sample(const Outcome& o, std::uint64_t seed) const;

 private:
  /// Which energy a table's row axis is: 0 E/(N E_br), 1 E/(N E_roll), 2 E/(N_mu E_br).
  static int axis_code(const std::string& name);
  Material material_;
  MaterialScales scales_;
  TableSet tables_;
  std::array<int, 7> axis_{};  // axis_code of each table, in kTableNames order
  RatioTables ratio_;
  std::array<int, kQuantityCount> ratio_axis_{};  // axis_code of each mass-ratio table
  /// axis_code of each quantity's own energy scaling (its registry axis): between two ratio
  /// slices the tables are read along the line on which it is constant
  std::array<int, kQuantityCount> ratio_line_{};
  BranchRule rule_ = BranchRule::automatic;
};

/// Mass [g] of the outcome in each bin of a grid with edges e_0 < ... < e_n; mass below e_0
/// goes to bin 0 and above e_n to bin n-1, so the bins hold m1 + m2 (to rounding).
void bin_masses(const Distribution& d, const double* edges, std::size_t n_edges, double* out);
/// Bin edges of a logarithmic grid of bin centres: geometric midpoints, the outer edges half a
/// step beyond the first and last centre. Throws if the centres are not > 0 and increasing.
[[nodiscard]] std::vector<double> log_grid_edges(const std::vector<double>& centres);

/// The collision kernel for a Smoluchowski solver on the grid of bin centres m_k:
/// K[(i n + j) n + k] = mass [g] in bin k from one collision of m_i with m_j at v[i n + j]
/// (phi[i], phi[j]); branch[i n + j], in_domain[i n + j] per pair.
struct Kernel {
  std::size_t n = 0;
  std::vector<double> mass;             // n x n x n [g]
  std::vector<std::int8_t> branch;      // n x n
  std::vector<std::uint8_t> in_domain;  // n x n
  std::size_t below_monomer_bins = 0;   // bins with m_k < m0 (evaluated as monomers, see kernel())
};
/// What kernel() does with bin centres below one monomer mass m0 (DustPy's default grid starts
/// at 1e-12 g, a quartz monomer is 2.4e-12 g): refuse them (error, the default), or evaluate
/// such a partner as one monomer and scale the outcome to the pair's own mass (monomer; the
/// pair's in_domain is then false).
enum class BelowMonomer { error, monomer };
[[nodiscard]] Kernel kernel(const Recipe& r, const std::vector<double>& centres, const std::vector<double>& phi,
                            const std::vector<double>& v, BelowMonomer below = BelowMonomer::error);

}  // namespace sand::recipe
