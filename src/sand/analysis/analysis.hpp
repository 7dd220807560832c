#pragma once
/// \file analysis.hpp
/// From a sweep's results to the seed's recipe quantities (Paszun & Dominik 2009, sections
/// "Average over the impact parameter" and "Distribution of fragment masses").
///
/// Impact-parameter average (seed eq. b-average):
///   <Q>_b = \int_0^{b_max} Q(b) 2 pi b db / (pi b_max^2),
/// discretised over the sampled values b_0 < ... < b_{K-1} (in units of b_max) either as
///   midpoint rings (default): ring k spans [r_k, r_{k+1}], r_0 = 0, r_k = (b_{k-1} + b_k)/2,
///     r_K = 1, weight w_k = r_{k+1}^2 - r_k^2;
///   trapezoid: Q linear between samples, constant below b_0 and above b_{K-1}.
/// Both give weights summing to 1. At each b the orientations are averaged with equal weight.
///
/// Mass distribution: F(m) = f(m) m^2, the mass per logarithmic mass interval (seed eq.
/// fit-function), here the mass fraction per unit ln(m/m0) in bins of width 1/B decades
/// centred on 10^(k/B) m0 (k = 0: the monomer bin).
///
/// Fits (seed section "Distribution of fragment masses"): fragments of at most a quarter of the
/// total mass form the power-law component (the seed: "the power-law component extends from a
/// monomer mass to a quarter of the total mass"), the rest the Gaussian component.
///   q: least-squares slope of ln F vs ln m over the non-empty bins of the power-law component
///      (or the likelihood fit); q = 0 (and q_fitted = false) where M_r < q_min_M_r, as the seed does;
///   M_r = (mass in the power-law component) / (mass in the Gaussian component);
///   M_G = mass-weighted mean fragment mass of the Gaussian component / total mass (seed eq.
///         mean-gaussian), sigma_G = mass-weighted standard deviation / total mass;
///   phi_ratio = mass-weighted mean phi_sigma of the Gaussian fragments / phi_ini, with phi_ini
///         the mass-weighted phi_sigma of the two colliding aggregates (seed eq. psig-mw);
///   ejected_mass = (total mass - largest fragment) / projectile mass (local branch).
/// If no fragment exceeds a quarter of the total mass the largest fragment of each collision is
/// taken as the Gaussian component, so that M_G and M_r stay defined (the seed's tables always
/// carry one). All masses are in units of the monomer mass m0 unless "/ total mass".
///
/// analysis_impl.hpp says which file defines what; tables.hpp writes an analysis as recipe
/// tables, comparison.hpp compares them with the seed's, growth.hpp and hdf5_out.hpp build on it.
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "sand/core/scaling.hpp"
#include "sand/recipe/quantities.hpp"

namespace sand::analysis {

enum class BWeights { midpoint, trapezoid };

/// Weights of the sorted, distinct b/b_max values (each in [0, 1]); they sum to 1.
/// Throws sand::Error for an empty, unsorted or out-of-range list.
[[nodiscard]] std::vector<double> b_weights(const std::vector<double>& b, BWeights scheme = BWeights::midpoint);

/// One fragment, weighted: `weight` copies of a fragment of x monomer masses.
struct Fragment {
  double x = 1;       // mass / m0
  double phi = 1;     // phi_sigma
  double weight = 1;  // number of such fragments (a real number after averaging)
  double from_projectile = NAN;  // monomers of it that came from the projectile (NaN: not recorded)
};

/// One collision, reduced from a results line.
struct Collision {
  std::string id, class_name;
  double phi_label = 0;      // nominal phi of the class (0 = none)
  double mass_ratio = 1;     // nominal m_p / m_t (N1/N2 for file classes)
  double velocity = 0, b_frac = 0;
  int orientation = 0;
  int realisation = 0;       // aggregate realisation (task.realisation; 0 in older records)
  double n1 = 0, n2 = 0;     // projectile and target monomers
  double phi_ini = 0;        // (N1 phi1 + N2 phi2) / (N1 + N2)
  /// What the large fragments' phi is divided by in phi_ratio: phi_ini (seed eq. psig-mw) when
  /// N_small / N_large >= 0.1; below, the larger aggregate's own phi (the seed's local table is
  /// "the relative change in the geometrical filling factor for the target particle", and a
  /// monomer's phi_sigma of 1 would otherwise lower the ratio by ~1 % for nothing).
  double phi_reference = NAN;  // NaN: phi_ini
  [[nodiscard]] double phi_divisor() const { return std::isfinite(phi_reference) && phi_reference > 0 ? phi_reference : phi_ini; }
  double e_over_n_ebr = 0, e_over_n_eroll = 0, e_over_nmu_ebr = 0;
  bool miss = false;         // classification "miss"
  std::string classification;  // the record's outcome class (collision/classify.hpp), "" if none
  bool settled = true;       // false: stopped at a time limit (the fragments are the state then)
  bool fake = false;         // made by the fake runner (pipeline tests), not the engine
  std::string model;         // contact-model preset ("" in records older than the presets)
  std::string version;       // program version and git revision that wrote the record
  std::string material;      // material name and radius, e.g. "quartz 6e-05"
  std::vector<Fragment> fragments;
  [[nodiscard]] double n_total() const { return n1 + n2; }
};

/// A results line as a Collision: the record's fields through its one reader
/// (record::record_from_json), the study's "task" from the keys it keeps untyped. Throws
/// sand::Error naming the missing or malformed key.
[[nodiscard]] Collision collision_from_record(const nlohmann::json& record);


/// How q is fitted (docs/study.md, "The slope q").
enum class SlopeFit {
  likelihood,  // maximum likelihood of the weighted fragment counts per monomer count (default)
  bins,        // least squares of ln F over the occupied bins (each normalised by the integers it holds)
};

struct FitOptions {
  int bins_per_decade = 5;
  int min_bins = 3;          // occupied power-law bins needed to fit q (when q_min_M_r is 0)
  /// q is fitted where the small component is strong enough, M_r >= q_min_M_r (and its
  /// fragments fill at least two bins), and q = 0 below: the seed prints q = 0 in every cell with
  /// M_r <= 0.0114 and a fitted q in every cell with M_r >= 0.0147 ("for very weak erosion, the
  /// slope of the power-law cannot be determined and a value of q = 0 is assumed"); 0.013 is
  /// their geometric middle. 0: the older gate, min_bins occupied bins (docs/reproduction.md).
  double q_min_M_r = 0.013;
  /// Least squares of ln F over the occupied log bins (default): the seed fits "a power-law to
  /// the first part of the distribution" and subtracts it from the distribution, a fit to the
  /// binned F(m) of its figures. likelihood: counts per monomer count (docs/study.md).
  SlopeFit slope_fit = SlopeFit::bins;
  double split = 0.25;       // power-law component: m <= split x total mass
  BWeights b_scheme = BWeights::midpoint;
  /// Misses (classification "miss": the aggregates never touch, or a small projectile passes
  /// through the target's gaps). include (default): a miss counts as two unchanged aggregates
  /// (the seed: "grazing collisions contribute in the original, pre-impact mass bin"; its local
  /// table's ~1 projectile mass "ejected" from the loosest target at every energy is the
  /// passing monomer, docs/reproduction.md). exclude: dropped everywhere, the weights
  /// renormalised over the hits. exclude_local: dropped in the local branch only (the other
  /// reading of the seed's "exclude missed collisions").
  enum class Misses { include, exclude, exclude_local };
  Misses misses = Misses::include;
  [[nodiscard]] bool drops_misses(double mass_ratio) const {
    return misses == Misses::exclude || (misses == Misses::exclude_local && mass_ratio < kLocalMassRatio);
  }
  /// phi_ratio over the collisions that touched (default): a miss leaves two unchanged
  /// aggregates, which count for the masses (M_G, M_r) but say nothing about restructuring.
  /// With them, the low-energy phi/phi_ini of fluffy classes, half of whose b-weight misses,
  /// is pulled towards 1 (0.91-0.97 at N = 1000 against the seed's 0.82-0.87; without them
  /// 0.78-0.92; docs/reproduction.md). false: misses count with phi/phi_ini = 1. Global branch
  /// only: in the local branch a monomer that passes through leaves the target as it was, the
  /// outcome the local phi table describes (and counts in ejected_mass, as the seed's does).
  bool phi_of_hits_only = true;
  /// Below this mass ratio m_p/m_t a point belongs to the local branch (seed: "monomers onto
  /// aggregates of 1000 grains" against equal masses).
  static constexpr double kLocalMassRatio = sand::kLocalMassRatio;  // core/scaling.hpp, as the recipe
  /// Records of one contact model only ("" = the results must hold a single model).
  std::string model;
  /// Accept records written by different program versions (default: refused).
  bool allow_mixed_versions = false;
  /// Bootstrap replicates per b-averaged point (0 = no intervals). Each replicate redraws, at
  /// every impact parameter with n > 1 orientations, n - 1 of them with replacement (stratified
  /// by b, so the b weights stay as they are; n - 1 makes the spread unbiased for small n), and
  /// refits.
  int bootstrap = 0;
  double interval_level = 0.68;           // central share of the replicates the interval holds
  std::uint64_t bootstrap_seed = 2009;    // replicates are reproducible for a seed
};

/// The accepted range of a numeric analysis option, one place for every front end: the library
/// checks it (check_fit_options, check_growth_options), the command line builds its validators
/// and help from it, Python passes its arguments through. `name` is the option's name in the
/// library and in Python; the command line spells it as its flag.
struct OptionLimit {
  std::string_view name;
  double lo, hi;
};
namespace limits {
inline constexpr OptionLimit bins_per_decade{"bins_per_decade", 1, 100};
inline constexpr OptionLimit min_bins{"min_bins", 2, 1000};
inline constexpr OptionLimit q_min_M_r{"q_min_M_r", 0, 1e6};
inline constexpr OptionLimit split{"split", 0, 1};
inline constexpr OptionLimit bootstrap{"bootstrap", 0, 100000};
inline constexpr OptionLimit interval_level{"interval", 0.01, 0.999};
inline constexpr OptionLimit bootstrap_seed{"bootstrap_seed", 0, 1e12};
}  // namespace limits
/// Throws sand::Error "<name> must be in [lo, hi], got x" for a value outside (or NaN).
void check_limit(const OptionLimit& limit, double value);
/// Every numeric option of `o` against its limit; analyse() calls it first.
void check_fit_options(const FitOptions& o);

/// The names of the fit choices on the command line and in Python ("likelihood"/"bins",
/// "midpoint"/"trapezoid", "include"/"exclude"/"exclude-local") and back; an unknown name throws
/// sand::Error naming `what` (the option) and the choices.
[[nodiscard]] SlopeFit parse_slope_fit(std::string_view name, std::string_view what = "--slope-fit");
[[nodiscard]] BWeights parse_b_weights(std::string_view name, std::string_view what = "--b-weights");
[[nodiscard]] FitOptions::Misses parse_misses(std::string_view name, std::string_view what = "--misses");
[[nodiscard]] const char* misses_name(FitOptions::Misses m);

/// Checks that a set of collisions may be averaged together and keeps those of the requested
/// model: refuses (sand::Error, naming what differs and the values) fake-engine records mixed
/// with real ones, several materials, several program versions (unless allowed) and several
/// contact models when none is chosen.
[[nodiscard]] std::vector<Collision> select_compatible(std::vector<Collision> collisions, const FitOptions& options);

/// The fitted quantities of one averaged distribution.
struct Fit {
  double q = 0;
  bool q_fitted = false;
  int q_bins = 0;
  double M_r = 0, M_G = 0, sigma_G = 0, phi_ratio = 0, ejected_mass = 0, largest_fraction = 0;
  // Beyond the seed (recipe/quantities.hpp): b-weighted means over the collisions.
  double largest_over_target = 0, transferred_mass = 0, growth_efficiency = 0;
  double p_sticking = 0, p_bouncing = 0, p_erosion = 0, p_fragmentation = 0, p_miss = 0;
  double e_over_n_ebr = 0, e_over_n_eroll = 0, e_over_nmu_ebr = 0, phi_ini = 0;
  std::vector<double> bin_x, F;  // bin centres [m0] and the averaged F (mass fraction per ln m);
                                 // a bin's mass is divided by the sum of 1/m over the whole
                                 // monomer counts m it holds (its width for integer masses),
                                 // F = 0 where it holds none
  std::size_t collisions = 0;
};

/// Maximum-likelihood slope q of weighted fragment counts per whole monomer count m in
/// [1, m_max]: counts ~ Poisson(A m^(q-2)) (F(m) = f(m) m^2 ~ m^q), A profiled out. `counts[m]` is
/// the weighted number of fragments of m monomers (index 0 unused). Returns NaN when fewer
/// than two distinct masses are present.
[[nodiscard]] double slope_likelihood(const std::vector<double>& counts);

/// A weighted set of collisions (weights sum to 1) -> the fit. Exposed for tests with
/// synthetic distributions.
[[nodiscard]] Fit fit_weighted(const std::vector<const Collision*>& collisions, const std::vector<double>& weights,
                               const FitOptions& options);

/// One parameter point: a class, a mass ratio and a velocity; optionally one b (b >= 0).
struct Point {
  std::string class_name;
  double phi_axis = 0;       // nominal phi, else the mean measured phi_ini
  double mass_ratio = 1;
  double velocity = 0;
  double b_frac = -1;        // -1: averaged over b
  std::vector<double> b_values;  // the b values present
  std::size_t orientations_min = 0, orientations_max = 0;
  std::size_t misses = 0;        // collisions that missed (dropped where FitOptions::drops_misses)
  std::size_t unsettled = 0;     // collisions that stopped at a time limit
  Fit fit;
  /// Bootstrap interval per quantity (the names of recipe::kQuantities); empty without --bootstrap. An impact parameter run with a
  /// single orientation contributes no spread, so `interval_complete` is false when any b has
  /// one orientation: the interval then holds only the spread of the other b values.
  struct Bounds {
    double lo = 0, hi = 0;
  };
  std::map<std::string, Bounds> interval;
  bool interval_complete = false;
  int bootstrap_replicates = 0;
};

/// The value of a quantity of a fit (every quantity of recipe::kQuantities carries an interval).
[[nodiscard]] double fit_value(const Fit& f, recipe::Quantity q);
/// The same by name (recipe::kQuantities' names); throws on others.
[[nodiscard]] double fit_quantity(const Fit& f, std::string_view name);

struct Analysis {
  std::vector<Point> averaged;  // b-averaged points
  std::vector<Point> per_b;     // per impact parameter (orientation average only)
  std::size_t records = 0, duplicates = 0;
  std::string model, material;        // of the records analysed (select_compatible: one each)
  std::vector<std::string> versions;  // program versions that wrote them
};

/// Groups the records by (class, mass ratio, velocity), averages and fits.
[[nodiscard]] Analysis analyse(const std::vector<nlohmann::json>& records, const FitOptions& options);

[[nodiscard]] nlohmann::json point_json(const Point& p);

/// The whole analysis as `sand analyse --json` prints it (and the Python module returns it):
/// program, inputs (the results files, the study and every fit option), model, material, the
/// versions that wrote the records, collisions, duplicates, points, per_b.
[[nodiscard]] nlohmann::json analysis_json(const Analysis& a, const FitOptions& o, const std::vector<std::string>& results,
                                           const std::string& study, const nlohmann::json& program);

}  // namespace sand::analysis
