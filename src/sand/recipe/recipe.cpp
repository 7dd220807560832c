#include "sand/recipe/recipe.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <utility>

#include <fmt/format.h>

#include "sand/core/error.hpp"
#include "sand/core/rng.hpp"

#ifndef SAND_RECIPE_DATA_DIR
#define SAND_RECIPE_DATA_DIR "data/recipe"
#endif

namespace sand::recipe {

// ---------------------------------------------------------------------------------------------
// energy scales

MaterialScales material_scales(const Material& m) {
  // The material's own derived constants (core/material.cpp), which validate it too: the recipe
  // scales energies with exactly the E_br and E_roll the records (and so its tables) carry.
  const DerivedConstants d = derive(m);
  return {d.mass, d.E_roll, d.E_br};
}

// ---------------------------------------------------------------------------------------------
// tables

std::string_view branch_name(Branch b) {
  switch (b) {
    case Branch::hit_and_stick: return "hit-and-stick";
    case Branch::local: return "local";
    case Branch::global: return "global";
    case Branch::mass_ratio: return "mass-ratio";
  }
  return "?";
}

double hit_and_stick_volume(double v_large, double v_small) {
  if (v_large < v_small) std::swap(v_large, v_small);
  // Okuzumi et al. 2009 void volume: 0.99 V_2 for equal aggregates (BCCA), growing with the
  // volume ratio up to 6.94 V_2 (BPCA, reached at V_1/V_2 ~ 644)
  const double void_over_small = std::min(0.99 - 1.03 * std::log(2.0 / (1.0 + v_large / v_small)), 6.94);
  return v_large + v_small + void_over_small * v_small;
}

namespace {

bool known_row_axis(std::string_view a) {
  return a == "E_over_N_Ebr" || a == "E_over_N_Eroll" || a == "E_over_Nmu_Ebr";
}

}  // namespace

TableSet load_tables(const std::string& dir) {
  TableSet s;
  Table* slots[7] = {&s.global_q, &s.global_M_r, &s.global_M_G, &s.global_sigma_G, &s.global_phi_ratio,
                     &s.local_ejected_mass, &s.local_phi_ratio};
  for (std::size_t k = 0; k < kTableNames.size(); ++k) {
    const std::string path = dir + "/" + std::string(kTableNames[k]) + ".csv";
    Table t = read_table(path);
    if (!known_row_axis(t.rows.name))
      throw Error(fmt::format("{}: row_axis must be E_over_N_Ebr, E_over_N_Eroll or E_over_Nmu_Ebr, got '{}'", path,
                              t.rows.name));
    if (t.cols.name != "phi_ini")
      throw Error(fmt::format("{}: col_axis must be phi_ini, got '{}'", path, t.cols.name));
    *slots[k] = std::move(t);
  }
  return s;
}

bool RatioTables::usable() const {
  for (Quantity q : {Quantity::q, Quantity::M_r, Quantity::M_G, Quantity::sigma_G, Quantity::phi_ratio})
    if (!table[index(q)]) return false;
  return true;
}

namespace {

/// Checks one mass-ratio table's axes; throws naming `where`.
void check_ratio_table(const Table& t, const std::string& where) {
  if (t.outer.size() != 1 || t.outer[0].name != "mass_ratio")
    throw Error(fmt::format("{}: a mass-ratio table must have the one outer axis 'mass_ratio'", where));
  if (!known_row_axis(t.rows.name))
    throw Error(fmt::format("{}: row_axis must be E_over_N_Ebr, E_over_N_Eroll or E_over_Nmu_Ebr, got '{}'", where, t.rows.name));
  if (t.cols.name != "phi_ini") throw Error(fmt::format("{}: col_axis must be phi_ini, got '{}'", where, t.cols.name));
  if (!(t.outer[0].values.back() <= 1.0 + 1e-12))
    throw Error(fmt::format("{}: mass ratios m_small/m_large are <= 1, the axis reaches {}", where, t.outer[0].values.back()));
}

void ratio_range(RatioTables& r) {
  r.ratio_min = 0, r.ratio_max = 0;
  if (!r.usable()) return;
  r.ratio_max = 1;
  for (const auto& t : r.table)
    if (t) {
      r.ratio_min = std::max(r.ratio_min, t->outer[0].values.front());
      r.ratio_max = std::min(r.ratio_max, t->outer[0].values.back());
    }
}

}  // namespace

RatioTables load_ratio_tables(const std::string& dir) {
  RatioTables r;
  if (dir.empty() || !std::filesystem::is_directory(dir)) return r;
  r.dir = dir;
  for (const auto& q : kQuantities) {
    const std::string path = dir + "/" + std::string(q.name) + ".csv";
    if (!std::filesystem::exists(path)) continue;
    Table t = read_table(path);
    check_ratio_table(t, path);
    r.table[index(q.id)] = std::move(t);
  }
  ratio_range(r);
  return r;
}

BranchRule parse_branch_rule(std::string_view name, std::string_view what) {
  if (name == "auto" || name == "automatic") return BranchRule::automatic;
  if (name == "seed") return BranchRule::seed;
  throw Error(fmt::format("{}: expected auto or seed, got '{}'", what, name));
}

void save_tables(const std::string& dir, const TableSet& s) {
  const Table* all[7] = {&s.global_q,         &s.global_M_r,         &s.global_M_G,     &s.global_sigma_G,
                         &s.global_phi_ratio, &s.local_ejected_mass, &s.local_phi_ratio};
  for (std::size_t k = 0; k < kTableNames.size(); ++k)
    write_table(dir + "/" + std::string(kTableNames[k]) + ".csv", *all[k]);
}

std::string default_table_dir() {
  if (const char* env = std::getenv("SAND_RECIPE_TABLES"); env && *env) return env;
  return SAND_RECIPE_DATA_DIR;
}

// ---------------------------------------------------------------------------------------------
// distribution

namespace {

constexpr double kSqrt2 = std::numbers::sqrt2;

/// Fraction of a power law dM/dln m ~ m^q on [lo, hi] lying below x (stable for q -> 0).
double power_law_fraction_below(double q, double lo, double hi, double x) {
  if (x <= lo) return 0.0;
  if (x >= hi) return 1.0;
  const double la = std::log(x / lo), lb = std::log(hi / lo);
  if (q == 0.0) return la / lb;
  return std::expm1(q * la) / std::expm1(q * lb);
}

double gauss_cdf(double x, double mean, double sigma) { return 0.5 * std::erfc(-(x - mean) / (sigma * kSqrt2)); }

/// Fraction of a truncated Gaussian (in dM/dm) on [lo, hi] below x.
double gauss_fraction_below(double mean, double sigma, double lo, double hi, double x) {
  if (x <= lo) return 0.0;
  if (x >= hi) return 1.0;
  if (sigma <= 0.0) return x > mean ? 1.0 : 0.0;
  const double c_lo = gauss_cdf(lo, mean, sigma), c_hi = gauss_cdf(hi, mean, sigma);
  const double span = c_hi - c_lo;
  if (!(span > 0.0)) return x > 0.5 * (lo + hi) ? 1.0 : 0.0;  // all of it far outside: a delta
  return std::clamp((gauss_cdf(x, mean, sigma) - c_lo) / span, 0.0, 1.0);
}

}  // namespace

double Distribution::mass_below(double x) const {
  double m = 0.0;
  if (pl_mass > 0.0) {
    if (pl_hi > pl_lo) m += pl_mass * power_law_fraction_below(q, pl_lo, pl_hi, x);
    else if (x > pl_lo) m += pl_mass;  // degenerate range: all at pl_lo
  }
  if (g_mass > 0.0) {
    if (g_hi > g_lo && g_sigma > 0.0) m += g_mass * gauss_fraction_below(g_mean, g_sigma, g_lo, g_hi, x);
    else if (x > std::clamp(g_mean, g_lo, g_hi)) m += g_mass;
  }
  for (int k = 0; k < n_lumps; ++k)
    if (x > lump_mass[k]) m += lump_mass[k];
  return m;
}

double Distribution::dM_dlnm(double m) const {
  double f = 0.0;
  if (pl_mass > 0.0 && pl_hi > pl_lo && m >= pl_lo && m <= pl_hi) {
    // xi1 from pl_mass = xi1 (hi^q - lo^q)/q, or xi1 ln(hi/lo) for q = 0
    const double lb = std::log(pl_hi / pl_lo);
    const double norm = q == 0.0 ? lb : std::pow(pl_lo, q) * std::expm1(q * lb) / q;
    f += pl_mass / norm * std::pow(m, q);
  }
  if (g_mass > 0.0 && g_sigma > 0.0 && m >= g_lo && m <= g_hi) {
    const double span = gauss_cdf(g_hi, g_mean, g_sigma) - gauss_cdf(g_lo, g_mean, g_sigma);
    if (span > 0.0) {
      const double z = (m - g_mean) / g_sigma;
      const double dMdm = g_mass / span * std::exp(-0.5 * z * z) / (g_sigma * std::sqrt(2.0 * std::numbers::pi));
      f += m * dMdm;
    }
  }
  return f;
}

double Distribution::small_fragment_phi(double m) const { return std::min(1.0, std::cbrt(m0 / m)); }

// ---------------------------------------------------------------------------------------------
// the recipe

Recipe::Recipe() : Recipe(Material{}, default_table_dir()) {}

Recipe::Recipe(const Material& material, TableSet tables)
    : material_(material), scales_(material_scales(material)), tables_(std::move(tables)) {
  Table* all[7] = {&tables_.global_q,         &tables_.global_M_r,         &tables_.global_M_G,
                         &tables_.global_sigma_G,   &tables_.global_phi_ratio,   &tables_.local_ejected_mass,
                         &tables_.local_phi_ratio};
  for (std::size_t k = 0; k < 7; ++k) {
    all[k]->validate(kTableNames[k]);
    if (!known_row_axis(all[k]->rows.name))
      throw Error(fmt::format("table {}: row_axis must be E_over_N_Ebr, E_over_N_Eroll or E_over_Nmu_Ebr, got '{}'",
                              kTableNames[k], all[k]->rows.name));
    if (all[k]->cols.name != "phi_ini")
      throw Error(fmt::format("table {}: col_axis must be phi_ini, got '{}'", kTableNames[k], all[k]->cols.name));
    all[k]->prepare();
    axis_[k] = axis_code(all[k]->rows.name);
  }
}

Recipe::Recipe(const Material& material, const std::string& table_dir, BranchRule rule)
    : Recipe(material, load_tables(table_dir)) {
  set_ratio_tables(load_ratio_tables(table_dir + "/mass-ratio"));
  rule_ = rule;
}

void Recipe::set_ratio_tables(RatioTables tables) {
  for (std::size_t k = 0; k < kQuantityCount; ++k) {
    auto& t = tables.table[k];
    if (!t) continue;
    const std::string where = fmt::format("mass-ratio table {}", kQuantities[k].name);
    t->validate(where);
    check_ratio_table(*t, where);
    t->prepare();
    ratio_axis_[k] = axis_code(t->rows.name);
    ratio_line_[k] = axis_code(std::string(kQuantities[k].axis));
  }
  ratio_range(tables);
  ratio_ = std::move(tables);
}

void Recipe::check(const Collision& c) const {
  auto mass = [&](double m, std::string_view what) {
    if (!std::isfinite(m) || m <= 0.0) throw Error(fmt::format("{} must be a finite mass > 0 g, got {}", what, m));
    if (m < scales_.m0 * (1.0 - 1e-9))
      throw Error(fmt::format("{} = {} g is below one monomer mass ({} g for {})", what, m, scales_.m0, material_.name));
  };
  auto phi = [&](double p, std::string_view what) {
    if (!std::isfinite(p) || p <= 0.0 || p > 1.0) throw Error(fmt::format("{} must be in (0, 1], got {}", what, p));
  };
  mass(c.m1, "m1");
  mass(c.m2, "m2");
  phi(c.phi1, "phi1");
  phi(c.phi2, "phi2");
  if (!std::isfinite(c.v) || c.v < 0.0) throw Error(fmt::format("v must be a finite velocity >= 0 cm/s, got {}", c.v));
}

Outcome Recipe::evaluate(const Collision& c) const {
  check(c);
  return evaluate_unchecked(c);
}

int Recipe::axis_code(const std::string& a) {
  if (a == "E_over_N_Ebr") return 0;
  if (a == "E_over_N_Eroll") return 1;
  return 2;  // "E_over_Nmu_Ebr" (validated at construction)
}

namespace {

/// The three scaled energies and their log10, shared by the table look-ups of one evaluation.
struct AxisValues {
  double x[3];
  double lx[3];
  explicit AxisValues(const Energies& e) {
    x[0] = e.E_over_N_Ebr;
    x[1] = e.E_over_N_Eroll;
    x[2] = e.E_over_Nmu_Ebr;
    for (int k = 0; k < 3; ++k) lx[k] = std::log10(x[k]);
  }
  double get(const Table& t, int code, double phi, bool& in_domain) const {
    const Lookup l = t.interpolate_transformed(x[code], t.rows.scale == AxisScale::log ? lx[code] : x[code], phi);
    in_domain = in_domain && l.in_domain;
    return l.value;
  }
  double get_outer(const Table& t, int code, double ratio, double phi, bool& in_domain) const {
    const Lookup l = t.interpolate_outer(&ratio, 1, x[code], t.rows.scale == AxisScale::log ? lx[code] : x[code], phi);
    in_domain = in_domain && l.in_domain;
    return l.value;
  }
  /// A mass-ratio table at (ratio, phi), between its two bracketing ratio slices along the line
  /// on which the quantity's own energy scaling (`line`, its registry axis) stays at the query's
  /// value, linearly in log ratio (docs/mass-ratio.md, "Which normalisation"). For a line of
  /// constant E/N (codes 0, 1) the row coordinate E/(N_mu E_br) of slice r_i is the query's
  /// times g(r) / g(r_i), g(r) = N_mu / N = r / (1 + r)^2; along E/(N_mu E_br) (code 2) it is the
  /// query's own, the plain multilinear look-up. At a ratio node the slice is read exactly.
  double get_ratio_line(const Table& t, int row_code, int line_code, double ratio, double phi, bool& in_domain) const {
    const bool row_per_n = row_code != 2, line_per_n = line_code != 2;
    if (row_per_n == line_per_n) return get_outer(t, row_code, ratio, phi, in_domain);
    const std::vector<double>& r = t.outer[0].values;
    std::size_t i = 0;
    while (i + 2 < r.size() && ratio > r[i + 1]) ++i;
    double w = r.size() == 1 ? 0.0 : (std::log(ratio) - std::log(r[i])) / (std::log(r[i + 1]) - std::log(r[i]));
    w = std::clamp(w, 0.0, 1.0);  // the branch is taken inside the axis (to a 1e-9 slack)
    auto g = [](double q) { return q / ((1.0 + q) * (1.0 + q)); };
    double v = 0.0;
    for (int side = 0; side < 2; ++side) {
      const double weight = side == 0 ? 1.0 - w : w;
      if (weight == 0.0) continue;
      const double ri = r[std::min(i + static_cast<std::size_t>(side), r.size() - 1)];
      // row coordinate at slice ri with the query's value of the line's scaling
      const double xi = row_per_n ? x[row_code] * g(ri) / g(ratio) : x[row_code] * g(ratio) / g(ri);
      const Lookup l = t.interpolate_outer(&ri, 1, xi, t.rows.scale == AxisScale::log ? std::log10(xi) : xi, phi);
      in_domain = in_domain && l.in_domain;
      v += weight == 1.0 ? l.value : weight * l.value;
    }
    return v;
  }
};

/// The seed's five quantities of an outcome into its registry array.
void fill_seed_quantities(Outcome& o) {
  o.quantities[index(Quantity::q)] = o.q;
  o.quantities[index(Quantity::M_r)] = o.M_r;
  o.quantities[index(Quantity::M_G)] = o.M_G;
  o.quantities[index(Quantity::sigma_G)] = o.sigma_G;
  o.quantities[index(Quantity::phi_ratio)] = o.phi_ratio;
}

/// The global branch's distribution from q, M_r, M_G, sigma_G and phi_ratio (seed eq. fit-function).
void global_distribution(Outcome& o, double m0) {
  Distribution& d = o.distribution;
  const double M = o.m_total;
  o.phi_large = std::min(1.0, o.phi_mean * o.phi_ratio);
  o.ejected_mass = M * o.M_r / (1.0 + o.M_r);
  d.pl_mass = o.ejected_mass;
  d.q = o.q;
  d.pl_lo = m0;
  d.pl_hi = std::max(m0, 0.25 * M);
  d.g_mass = M - d.pl_mass;
  d.g_mean = o.M_G * M;
  d.g_sigma = o.sigma_G * M;
  d.g_lo = m0;
  d.g_hi = M;
  d.g_phi = o.phi_large;
}

}  // namespace

Outcome Recipe::evaluate_unchecked(const Collision& c) const {
  Outcome o;
  o.quantities.fill(std::numeric_limits<double>::quiet_NaN());
  const double M = c.m1 + c.m2;
  o.m_total = M;
  o.energies = scale_energies(scales_, c.m1, c.m2, c.v);
  const Energies& e = o.energies;
  const bool first_small = c.m1 <= c.m2;
  const double m_small = first_small ? c.m1 : c.m2, m_large = first_small ? c.m2 : c.m1;
  const double phi_large_in = first_small ? c.phi2 : c.phi1;
  o.mass_ratio = m_small / m_large;
  o.phi_mean = (c.phi1 * c.m1 + c.phi2 * c.m2) / M;
  Distribution& d = o.distribution;
  d.m0 = scales_.m0;
  d.total = M;

  if (e.E_over_Eroll < 5.0) {
    o.branch = Branch::hit_and_stick;
    // volumes in units of the monomer volume; V_a >= V_b
    const double V1 = e.N1 / c.phi1, V2 = e.N2 / c.phi2;
    const double Va = std::max(V1, V2), Vb = std::min(V1, V2);
    const double V = hit_and_stick_volume(Va, Vb);
    const double phi = std::min(1.0, e.N / V);
    o.phi_large = phi;
    o.phi_ratio = phi / o.phi_mean;
    d.n_lumps = 1;
    d.lump_mass[0] = M;
    d.lump_phi[0] = phi;
    fill_seed_quantities(o);
    return o;
  }

  bool in = true;
  const AxisValues ax(e);
  const TableSet& t = tables_;
  // The mass-ratio tables where they cover the ratio (a relative slack of 1e-9 for rounding).
  if (rule_ == BranchRule::automatic && ratio_.usable() && o.mass_ratio >= ratio_.ratio_min * (1.0 - 1e-9)) {
    o.branch = Branch::mass_ratio;
    for (std::size_t k = 0; k < kQuantityCount; ++k)
      if (const auto& tk = ratio_.table[k])
        o.quantities[k] = ax.get_ratio_line(*tk, ratio_axis_[k], ratio_line_[k], o.mass_ratio, o.phi_mean, in);
    o.q = o.quantities[index(Quantity::q)];
    o.M_r = std::max(0.0, o.quantities[index(Quantity::M_r)]);
    o.M_G = o.quantities[index(Quantity::M_G)];
    o.sigma_G = std::max(0.0, o.quantities[index(Quantity::sigma_G)]);
    o.phi_ratio = o.quantities[index(Quantity::phi_ratio)];
    global_distribution(o, scales_.m0);
    o.in_domain = in;
    return o;
  }
  if (o.mass_ratio > kLocalMassRatio || e.E > 5.0 * e.N * scales_.E_br) {
    o.branch = Branch::global;
    o.q = ax.get(t.global_q, axis_[0], o.phi_mean, in);
    o.M_r = std::max(0.0, ax.get(t.global_M_r, axis_[1], o.phi_mean, in));
    o.M_G = ax.get(t.global_M_G, axis_[2], o.phi_mean, in);
    o.sigma_G = std::max(0.0, ax.get(t.global_sigma_G, axis_[3], o.phi_mean, in));
    o.phi_ratio = ax.get(t.global_phi_ratio, axis_[4], o.phi_mean, in);
    global_distribution(o, scales_.m0);
    fill_seed_quantities(o);
    o.in_domain = in;
    return o;
  }

  o.branch = Branch::local;
  o.ejected_over_projectile = std::max(0.0, ax.get(t.local_ejected_mass, axis_[5], o.phi_mean, in));
  o.phi_ratio = ax.get(t.local_phi_ratio, axis_[6], o.phi_mean, in);
  // the ejecta slope comes from the global q table at the local energy E/(N_mu E_br); its
  // clamping is expected (the local energies reach 58.6, the global axis 14.6) and does not
  // clear in_domain
  bool ignored = true;
  o.q = ax.get(t.global_q, 2, o.phi_mean, ignored);
  double ej = o.ejected_over_projectile * m_small;
  if (ej > M) {  // the table asks for more than there is: everything is ejected
    ej = M;
    in = false;
  }
  o.ejected_mass = ej;
  const double target = M - ej;
  o.M_r = target > 0.0 ? ej / target : std::numeric_limits<double>::infinity();
  o.M_G = target / M;
  o.sigma_G = 0.0;
  o.phi_large = std::min(1.0, phi_large_in * o.phi_ratio);
  d.pl_mass = ej;
  d.q = o.q;
  d.pl_lo = scales_.m0;
  d.pl_hi = std::clamp(std::min(ej, 0.25 * M), scales_.m0, std::max(scales_.m0, 0.25 * M));
  if (target > 0.0) {
    d.n_lumps = 1;
    d.lump_mass[0] = target;
    d.lump_phi[0] = o.phi_large;
  }
  fill_seed_quantities(o);
  o.in_domain = in;
  return o;
}

// ---------------------------------------------------------------------------------------------
// sampling

namespace {

/// Inverse CDF draw of a continuous size (in monomers) from the number density per d ln k
/// ~ k^(q-1) on [lo, hi] (the power law of dM/dln m ~ m^q divided by m).
double draw_power_law(double q, double lo, double hi, double u) {
  if (hi <= lo) return lo;
  const double p = q - 1.0;
  const double lb = std::log(hi / lo);
  if (std::abs(p) < 1e-12) return lo * std::exp(u * lb);
  // CDF(k) = expm1(p ln(k/lo)) / expm1(p lb)
  return lo * std::exp(std::log1p(u * std::expm1(p * lb)) / p);
}

/// Tabulated CDF of the Gaussian component G(k) on [1, K]. G is the mass-weighted distribution
/// (dM/dm), so a draw from it is the size of the fragment that holds a randomly chosen monomer.
struct GaussCdf {
  std::vector<double> k, c;  // nodes and cumulative (unnormalised)
  GaussCdf(double mean, double sigma, double K) {
    const int n = 512;
    k.resize(n + 1);
    c.resize(n + 1);
    for (int i = 0; i <= n; ++i) k[i] = 1.0 + (K - 1.0) * i / n;
    c[0] = 0.0;
    auto dens = [&](double x) {
      const double z = sigma > 0 ? (x - mean) / sigma : 0.0;
      return std::exp(-0.5 * z * z);
    };
    for (int i = 1; i <= n; ++i) c[i] = c[i - 1] + 0.5 * (dens(k[i - 1]) + dens(k[i])) * (k[i] - k[i - 1]);
  }
  double at(double x) const {  // C(x) by linear interpolation
    if (x <= k.front()) return 0.0;
    if (x >= k.back()) return c.back();
    const double h = k[1] - k[0];
    const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>((x - k[0]) / h), k.size() - 2);
    const double t = (x - k[i]) / h;
    return c[i] + t * (c[i + 1] - c[i]);
  }
  double inverse(double target) const {
    const auto it = std::lower_bound(c.begin(), c.end(), target);
    if (it == c.begin()) return k.front();
    if (it == c.end()) return k.back();
    const std::size_t i = static_cast<std::size_t>(it - c.begin());
    const double dc = c[i] - c[i - 1];
    const double t = dc > 0 ? (target - c[i - 1]) / dc : 0.0;
    return k[i - 1] + t * (k[i] - k[i - 1]);
  }
};

std::int64_t to_count(double x, std::int64_t remaining) {
  const double r = std::round(x);
  if (!(r >= 1.0)) return 1;
  if (r >= static_cast<double>(remaining)) return remaining;
  return static_cast<std::int64_t>(r);
}

}  // namespace

std::vector<Fragment> Recipe::sample(const Outcome& o, std::uint64_t seed) const {
  Rng rng(seed);
  return sample(o, rng);
}

std::vector<Fragment> Recipe::sample(const Outcome& o, Rng& rng) const {
  const Distribution& d = o.distribution;
  const auto n_of = [&](double m) { return std::max<std::int64_t>(1, std::llround(m / scales_.m0)); };
  const std::int64_t N = n_of(o.energies.N1 * scales_.m0) + n_of(o.energies.N2 * scales_.m0);
  std::vector<Fragment> out;
  if (o.branch == Branch::hit_and_stick) {
    out.push_back({N, d.lump_phi[0], 2});
    return out;
  }
  // split the integer monomer count between the components
  std::int64_t n_pl = std::clamp<std::int64_t>(std::llround(d.pl_mass / d.total * static_cast<double>(N)), 0, N);
  std::int64_t n_big = N - n_pl;
  if (o.branch == Branch::local && d.n_lumps == 0) {  // everything ejected
    n_pl = N;
    n_big = 0;
  }
  if (o.branch == Branch::local && d.n_lumps == 1 && n_big == 0 && N > 1) {  // keep the target
    n_big = 1;
    n_pl = N - 1;
  }
  // power law: sizes from the number density per d ln k ~ k^(q-1) on [1, min(k_hi, remaining)]
  const double k_hi = std::max(1.0, d.pl_hi / scales_.m0);
  std::int64_t left = n_pl;
  while (left > 0) {
    const double hi = std::min(k_hi, static_cast<double>(left));
    const std::int64_t k = to_count(draw_power_law(d.q, 1.0, hi, rng.uniform()), left);
    out.push_back({k, std::min(1.0, std::cbrt(1.0 / static_cast<double>(k))), 0});
    left -= k;
  }
  if (n_big == 0) return out;
  if (o.branch == Branch::local) {
    out.push_back({n_big, d.lump_phi[0], 2});
    return out;
  }
  // Gaussian: the few large fragments. Each is drawn from G itself (mass-weighted: the fragment
  // holding a random monomer, so the first one follows G exactly), truncated to what is left;
  // the last one takes the remainder.
  const double mean = d.g_mean / scales_.m0, sigma = d.g_sigma / scales_.m0;
  if (sigma <= 0.0 || n_big == 1) {
    out.push_back({n_big, d.g_phi, 1});
    return out;
  }
  const GaussCdf cdf(mean, sigma, static_cast<double>(n_big));
  left = n_big;
  while (left > 0) {
    const double c_left = cdf.at(static_cast<double>(left));
    std::int64_t k;
    if (!(c_left > 0.0)) {
      k = left;
    } else {
      k = to_count(cdf.inverse(rng.uniform() * c_left), left);
    }
    out.push_back({k, d.g_phi, 1});
    left -= k;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// grids and kernels

void bin_masses(const Distribution& d, const double* edges, std::size_t n_edges, double* out) {
  const std::size_t n = n_edges - 1;
  double below = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double upto = k + 1 == n ? d.total : d.mass_below(edges[k + 1]);
    out[k] = upto - below;
    below = upto;
  }
}

std::vector<double> log_grid_edges(const std::vector<double>& c) {
  if (c.size() < 2) throw Error(fmt::format("mass grid needs at least 2 bins, got {}", c.size()));
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!std::isfinite(c[i]) || c[i] <= 0.0)
      throw Error(fmt::format("mass grid value {} must be finite and > 0, got {}", i, c[i]));
    if (i > 0 && !(c[i] > c[i - 1]))
      throw Error(fmt::format("mass grid must be strictly increasing: value {} = {} after {}", i, c[i], c[i - 1]));
  }
  std::vector<double> e(c.size() + 1);
  for (std::size_t i = 1; i < c.size(); ++i) e[i] = std::sqrt(c[i - 1] * c[i]);
  e[0] = c[0] * c[0] / e[1];
  e[c.size()] = c.back() * c.back() / e[c.size() - 1];
  return e;
}

Kernel kernel(const Recipe& r, const std::vector<double>& centres, const std::vector<double>& phi,
              const std::vector<double>& v, BelowMonomer below) {
  const std::size_t n = centres.size();
  const std::vector<double> edges = log_grid_edges(centres);
  if (phi.size() != n && phi.size() != 1)
    throw Error(fmt::format("phi must have 1 or {} values (one per bin), got {}", n, phi.size()));
  if (v.size() != n * n && v.size() != 1)
    throw Error(fmt::format("v must have 1 or {} values (n x n), got {}", n * n, v.size()));
  Kernel K;
  K.n = n;
  K.mass.assign(n * n * n, 0.0);
  K.branch.assign(n * n, 0);
  K.in_domain.assign(n * n, 1);
  const double m0 = r.scales().m0;
  if (below == BelowMonomer::error)
    for (std::size_t i = 0; i < n; ++i)
      if (centres[i] < m0 * (1.0 - 1e-9))
        throw Error(fmt::format("mass grid value {} = {} g is below one monomer mass ({} g for {}); let such bins "
                                "collide as monomers with --below-monomer monomer (Python: below_monomer='monomer')",
                                i, centres[i], m0, r.material().name));
  // a bin below one monomer collides as one monomer (when asked); its pair keeps its own mass
  std::vector<double> me(centres);
  if (below == BelowMonomer::monomer)
    for (double& x : me)
      if (x < m0) {
        x = m0;
        ++K.below_monomer_bins;
      }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const Collision c{me[i], me[j], phi.size() == 1 ? phi[0] : phi[i], phi.size() == 1 ? phi[0] : phi[j],
                        v.size() == 1 ? v[0] : v[i * n + j]};
      const Outcome o = r.evaluate(c);
      K.branch[i * n + j] = static_cast<std::int8_t>(o.branch);
      const bool raised = me[i] != centres[i] || me[j] != centres[j];
      K.in_domain[i * n + j] = o.in_domain && !raised ? 1 : 0;
      double* out = &K.mass[(i * n + j) * n];
      bin_masses(o.distribution, edges.data(), edges.size(), out);
      if (raised) {
        const double scale = (centres[i] + centres[j]) / (me[i] + me[j]);
        for (std::size_t k = 0; k < n; ++k) out[k] *= scale;
      }
    }
  return K;
}

}  // namespace sand::recipe
