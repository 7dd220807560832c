#include "sand/analysis/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <map>
#include <numeric>
#include <set>

#include <fmt/format.h>

#include "sand/core/error.hpp"
#include "sand/core/rng.hpp"
#include "sand/recipe/table.hpp"

namespace sand::analysis {
namespace {

namespace fs = std::filesystem;

double num_or(const nlohmann::json& j, const char* key, double fallback) {
  auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return fallback;
  return it->get<double>();
}

/// Rounds to 6 significant digits, for grouping keys.
std::string key_num(double x) { return fmt::format("{:.6g}", x); }

}  // namespace

std::vector<double> b_weights(const std::vector<double>& b, BWeights scheme) {
  if (b.empty()) throw Error("b-average: no impact parameters");
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (!(b[k] >= 0 && b[k] <= 1)) throw Error(fmt::format("b-average: b/b_max must be in [0, 1], got {}", b[k]));
    if (k && !(b[k] > b[k - 1])) throw Error("b-average: the b values must be sorted and distinct");
  }
  const std::size_t K = b.size();
  std::vector<double> w(K, 0.0);
  if (scheme == BWeights::midpoint) {
    for (std::size_t k = 0; k < K; ++k) {
      const double lo = k == 0 ? 0.0 : 0.5 * (b[k - 1] + b[k]);
      const double hi = k + 1 == K ? 1.0 : 0.5 * (b[k] + b[k + 1]);
      w[k] = hi * hi - lo * lo;
    }
  } else {
    w[0] += b[0] * b[0];                      // Q = Q_0 on [0, b_0]
    w[K - 1] += 1.0 - b[K - 1] * b[K - 1];    // Q = Q_{K-1} on [b_{K-1}, 1]
    for (std::size_t k = 0; k + 1 < K; ++k) {  // Q linear on [a, c]
      const double a = b[k], c = b[k + 1], h = c - a;
      const double s2 = c * c - a * a, s3 = (c * c * c - a * a * a) * 2.0 / 3.0;
      w[k] += (c * s2 - s3) / h;
      w[k + 1] += (s3 - a * s2) / h;
    }
  }
  return w;
}

Collision collision_from_record(const nlohmann::json& r) {
  Collision c;
  if (!r.contains("task") || !r["task"].is_object()) throw Error("results record without \"task\"");
  const auto& t = r["task"];
  c.id = t.value("id", std::string());
  c.class_name = t.value("class", std::string("?"));
  c.phi_label = num_or(t, "phi", 0.0);
  c.velocity = num_or(t, "velocity", NAN);
  c.b_frac = num_or(t, "b_frac", 0.0);
  c.orientation = t.value("orientation", 0);
  c.realisation = t.value("realisation", 0);
  c.miss = r.contains("classification") && r["classification"].is_string() && r["classification"] == "miss";
  if (r.contains("classification") && r["classification"].is_string()) c.classification = r["classification"].get<std::string>();
  c.settled = !r.contains("settled") || !r["settled"].is_boolean() || r["settled"].get<bool>();
  c.fake = r.contains("fake") && r["fake"].is_boolean() && r["fake"].get<bool>();
  if (t.contains("model") && t["model"].is_string()) c.model = t["model"].get<std::string>();
  else if (r.contains("model") && r["model"].is_object())  // the family's runs differ by beta: its description
    c.model = r["model"].value("description", r["model"].value("name", std::string()));
  if (r.contains("program") && r["program"].is_object())
    c.version = r["program"].value("version", std::string("?")) + " (" + r["program"].value("git", std::string("?")) + ")";
  if (r.contains("material") && r["material"].is_object())
    c.material = fmt::format("{} {:.6g}", r["material"].value("name", std::string("?")), num_or(r["material"], "radius", NAN));
  c.n1 = num_or(r, "N1", num_or(t, "N1", NAN));
  c.n2 = num_or(r, "N2", num_or(t, "N2", NAN));
  if (!std::isfinite(c.n1) || !std::isfinite(c.n2) || c.n1 <= 0 || c.n2 <= 0)
    throw Error(fmt::format("results record {}: no monomer counts N1, N2", c.id));
  c.mass_ratio = num_or(t, "mass_ratio", c.n1 / c.n2);
  if (!std::isfinite(c.velocity)) throw Error(fmt::format("results record {}: no task.velocity", c.id));
  const double p1 = num_or(r, "projectile_phi_sigma", NAN), p2 = num_or(r, "target_phi_sigma", NAN);
  c.phi_ini = (std::isfinite(p1) && std::isfinite(p2)) ? (c.n1 * p1 + c.n2 * p2) / (c.n1 + c.n2) : NAN;
  c.phi_reference = std::min(c.n1, c.n2) / std::max(c.n1, c.n2) < FitOptions::kLocalMassRatio ? (c.n1 > c.n2 ? p1 : p2)
                                                                                               : c.phi_ini;
  const double m0 = num_or(t, "m0", NAN), e_br = num_or(t, "E_br", NAN), e_roll = num_or(t, "E_roll", NAN);
  if (std::isfinite(m0) && std::isfinite(e_br) && std::isfinite(e_roll)) {
    // E = mu v^2 / 2 with mu = m0 N1 N2 / (N1 + N2) (the seed's and the recipe's definition).
    const double n = c.n1 + c.n2, nmu = c.n1 * c.n2 / n;
    const double e = 0.5 * m0 * nmu * c.velocity * c.velocity;
    c.e_over_n_ebr = e / (n * e_br);
    c.e_over_n_eroll = e / (n * e_roll);
    c.e_over_nmu_ebr = e / (nmu * e_br);
  } else {
    c.e_over_n_ebr = num_or(r, "E_over_N_Ebr", NAN);
    c.e_over_n_eroll = num_or(r, "E_over_N_Eroll", NAN);
    c.e_over_nmu_ebr = num_or(r, "E_over_Nmu_Ebr", NAN);
  }
  if (!r.contains("fragments") || !r["fragments"].is_array() || r["fragments"].empty())
    throw Error(fmt::format("results record {}: no fragments", c.id));
  for (const auto& f : r["fragments"]) {
    Fragment fr;
    fr.x = num_or(f, "n", NAN);
    if (!std::isfinite(fr.x) && std::isfinite(m0)) fr.x = num_or(f, "mass", NAN) / m0;
    if (!(fr.x > 0)) throw Error(fmt::format("results record {}: a fragment without a monomer count n", c.id));
    fr.phi = num_or(f, "phi_sigma", NAN);
    fr.from_projectile = num_or(f, "from_projectile", NAN);
    // A compacted record (scripts/compact_results.py) lists equal small fragments once, with
    // their number in "count".
    fr.weight = num_or(f, "count", 1.0);
    if (!(fr.weight >= 1.0) || fr.weight != std::floor(fr.weight))
      throw Error(fmt::format("results record {}: a fragment count must be a whole number >= 1", c.id));
    c.fragments.push_back(fr);
  }
  if (!std::isfinite(c.phi_ini)) {  // fall back to the nominal class value
    c.phi_ini = c.phi_label > 0 ? c.phi_label : NAN;
  }
  return c;
}

double slope_likelihood(const std::vector<double>& counts) {
  // Profile log-likelihood of counts n_m ~ Poisson(A m^p), p = q - 2, with A at its optimum
  // sum(n) / sum(m^p): L(p) = p sum(n_m ln m) - N ln(sum_m m^p). It is concave in p (the second
  // term is a log-sum-exp), so its maximum is where dL/dp = S1 - N <ln m>_p = 0; found by
  // bisection on the monotone derivative.
  std::size_t distinct = 0;
  double total = 0, s1 = 0;
  for (std::size_t m = 1; m < counts.size(); ++m) {
    if (counts[m] > 0) ++distinct;
    total += counts[m];
    s1 += counts[m] * std::log(static_cast<double>(m));
  }
  if (distinct < 2 || !(total > 0)) return NAN;
  const std::size_t m_max = counts.size() - 1;
  auto derivative = [&](double p) {
    double z = 0, zl = 0;
    for (std::size_t m = 1; m <= m_max; ++m) {
      const double lm = std::log(static_cast<double>(m));
      const double e = std::exp(p * lm);
      z += e;
      zl += e * lm;
    }
    return s1 - total * zl / z;
  };
  double lo = -12.0, hi = 8.0;  // q - 2 from -12 to 8: far beyond any physical slope
  if (derivative(lo) <= 0) return lo + 2.0;
  if (derivative(hi) >= 0) return hi + 2.0;
  for (int it = 0; it < 100 && hi - lo > 1e-10; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (derivative(mid) > 0) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi) + 2.0;
}

Fit fit_weighted(const std::vector<const Collision*>& cs, const std::vector<double>& ws, const FitOptions& o) {
  if (cs.size() != ws.size() || cs.empty()) throw Error("fit: no collisions");
  Fit f;
  f.collisions = cs.size();
  const int B = std::max(1, o.bins_per_decade);
  double n_max = 1;
  for (const auto* c : cs) n_max = std::max(n_max, c->n_total());
  const std::size_t K = static_cast<std::size_t>(std::ceil(B * std::log10(n_max))) + 1;
  const double dln = std::log(10.0) / B;
  auto bin_of = [&](double x) {
    return std::min(K - 1, static_cast<std::size_t>(std::max(0.0, std::floor(B * std::log10(x) + 0.5))));
  };
  f.bin_x.resize(K);
  for (std::size_t k = 0; k < K; ++k) f.bin_x[k] = std::pow(10.0, static_cast<double>(k) / B);
  f.F.assign(K, 0.0);
  std::vector<double> fs(K, 0.0);
  std::vector<double> small_counts(2, 0.0);  // weighted fragment counts per monomer count
  double m_s = 0, m_g = 0, m_g1 = 0, phi_g = 0, phi_w = 0;
  std::vector<std::pair<double, double>> g;  // (mu, weight*mu) of the Gaussian fragments
  bool transfer_unknown = false, class_unknown = false;  // a record without from_projectile / classification
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const Collision& c = *cs[i];
    const double w = ws[i];
    const double n = c.n_total();
    double x_max = 0;
    bool has_g = false;
    for (const auto& fr : c.fragments) {
      x_max = std::max(x_max, fr.x);
      if (fr.x > o.split * n) has_g = true;
    }
    bool fallback_used = false;
    for (const auto& fr : c.fragments) {
      const double mu = fr.x / n;  // mass fraction of one such fragment
      const double mass = w * fr.weight * mu;
      f.F[bin_of(fr.x)] += mass / dln;
      const bool in_g = has_g ? fr.x > o.split * n : (!fallback_used && fr.x == x_max);
      if (!has_g && in_g) fallback_used = true;
      if (in_g) {
        m_g += mass;
        m_g1 += mass * mu;
        g.emplace_back(mu, mass);
        // A global miss restructures nothing: by default its aggregates are left out of phi (a
        // local pass-through stays in: the target's phi unchanged is that outcome's answer).
        const bool skip_phi = c.miss && o.phi_of_hits_only && c.mass_ratio >= FitOptions::kLocalMassRatio;
        if (const double div = c.phi_divisor(); std::isfinite(fr.phi) && std::isfinite(div) && div > 0 && !skip_phi) {
          phi_g += mass * fr.phi / div;
          phi_w += mass;
        }
      } else {
        m_s += mass;
        fs[bin_of(fr.x)] += mass / dln;
        const auto m = static_cast<std::size_t>(std::llround(fr.x));
        if (m >= 1) {
          if (m >= small_counts.size()) small_counts.resize(m + 1, 0.0);
          small_counts[m] += w * fr.weight;  // weighted number of fragments of m monomers
        }
      }
    }
    f.largest_fraction += w * x_max / n;
    f.ejected_mass += w * (n - x_max) / std::min(c.n1, c.n2);
    const double n_p = std::min(c.n1, c.n2), n_t = std::max(c.n1, c.n2);
    f.largest_over_target += w * x_max / n_t;
    f.growth_efficiency += w * (x_max - n_t) / n_p;
    // The projectile (the smaller aggregate)'s remnant is the fragment with the most of its
    // monomers, the target's the fragment with the most target monomers; where they are two
    // fragments, the target monomers in the first were transferred (Hasegawa et al. 2021).
    {
      const bool n1_is_projectile = c.n1 <= c.n2;  // from_projectile counts N1's monomers
      const Fragment* pr = nullptr;
      const Fragment* tr = nullptr;
      double pr_from_p = -1, tr_from_t = -1;
      for (const auto& fr : c.fragments) {
        if (!std::isfinite(fr.from_projectile)) {
          transfer_unknown = true;
          break;
        }
        const double from_p = n1_is_projectile ? fr.from_projectile : fr.x - fr.from_projectile;
        if (from_p > pr_from_p) pr = &fr, pr_from_p = from_p;
        if (fr.x - from_p > tr_from_t) tr = &fr, tr_from_t = fr.x - from_p;
      }
      if (!transfer_unknown && pr && pr != tr) f.transferred_mass += w * (pr->x - pr_from_p) / n_p;
    }
    if (const auto cls = recipe::outcome_class(c.classification)) {
      switch (*cls) {
        case recipe::Quantity::p_sticking: f.p_sticking += w; break;
        case recipe::Quantity::p_bouncing: f.p_bouncing += w; break;
        case recipe::Quantity::p_erosion: f.p_erosion += w; break;
        case recipe::Quantity::p_fragmentation: f.p_fragmentation += w; break;
        default: f.p_miss += w; break;
      }
    } else {
      class_unknown = true;
    }
    f.e_over_n_ebr += w * c.e_over_n_ebr;
    f.e_over_n_eroll += w * c.e_over_n_eroll;
    f.e_over_nmu_ebr += w * c.e_over_nmu_ebr;
    f.phi_ini += w * c.phi_ini;
  }
  // Bin widths for whole monomer counts: the sum of 1/m over the integers a bin holds (its
  // nominal width ln(10)/B would make the small bins, which hold one integer or none, look
  // emptier than they are, and bias q low). Non-integer masses (synthetic tests) use dln.
  std::vector<double> width(K, 0.0);
  bool integer_masses = true;
  for (const auto* c : cs)
    for (const auto& fr : c->fragments) integer_masses = integer_masses && fr.x == std::round(fr.x);
  if (integer_masses) {
    for (long m = 1; m <= static_cast<long>(std::llround(n_max)); ++m) width[bin_of(static_cast<double>(m))] += 1.0 / static_cast<double>(m);
    // Only the bins of the small-fragment range (upper edge at most split x N) take the
    // integer widths: the large fragments are few and far apart, and there F keeps the nominal
    // width (so that the large component is not inflated in a bin holding a handful of integers).
    const double edge_factor = std::pow(10.0, 0.5 / B);
    for (std::size_t k = 0; k < K; ++k) {
      const double scale = width[k] > 0 ? dln / width[k] : 0.0;
      if (f.bin_x[k] * edge_factor <= o.split * n_max) f.F[k] *= scale;
      fs[k] *= scale;
    }
  }
  int n_pts = 0;
  for (std::size_t k = 0; k < K; ++k) n_pts += fs[k] > 0;
  f.q_bins = n_pts;
  const double M_r = m_g > 0 ? m_s / m_g : 0.0;
  const bool strong_enough = o.q_min_M_r > 0 ? M_r >= o.q_min_M_r && n_pts >= 2 : n_pts >= std::max(2, o.min_bins);
  if (strong_enough) {
    if (o.slope_fit == SlopeFit::likelihood && integer_masses) {
      // The power law spans every mass the small component can hold, 1 .. split x N.
      const auto m_split = static_cast<std::size_t>(std::floor(o.split * n_max));
      if (small_counts.size() < m_split + 1) small_counts.resize(m_split + 1, 0.0);
      f.q = slope_likelihood(small_counts);
      f.q_fitted = std::isfinite(f.q);
      if (!f.q_fitted) f.q = 0.0;
    } else {
      // Least squares of ln F on ln m over the occupied bins of the small component.
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (std::size_t k = 0; k < K; ++k) {
        if (fs[k] <= 0) continue;
        const double lx = std::log(f.bin_x[k]), ly = std::log(fs[k]);
        sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
      }
      const double den = n_pts * sxx - sx * sx;
      if (den > 0) {
        f.q = (n_pts * sxy - sx * sy) / den;
        f.q_fitted = true;
      }
    }
  }
  f.M_r = M_r;
  f.M_G = m_g > 0 ? m_g1 / m_g : 0.0;
  double var = 0;
  for (const auto& [mu, mass] : g) var += mass * (mu - f.M_G) * (mu - f.M_G);
  f.sigma_G = m_g > 0 ? std::sqrt(std::max(0.0, var / m_g)) : 0.0;
  f.phi_ratio = phi_w > 0 ? phi_g / phi_w : NAN;
  if (transfer_unknown) f.transferred_mass = NAN;
  if (class_unknown) f.p_sticking = f.p_bouncing = f.p_erosion = f.p_fragmentation = f.p_miss = NAN;
  return f;
}

SlopeFit parse_slope_fit(std::string_view name, std::string_view what) {
  if (name == "likelihood") return SlopeFit::likelihood;
  if (name == "bins") return SlopeFit::bins;
  throw Error(fmt::format("{}: expected likelihood or bins, got '{}'", what, name));
}

BWeights parse_b_weights(std::string_view name, std::string_view what) {
  if (name == "midpoint") return BWeights::midpoint;
  if (name == "trapezoid") return BWeights::trapezoid;
  throw Error(fmt::format("{}: expected midpoint or trapezoid, got '{}'", what, name));
}

FitOptions::Misses parse_misses(std::string_view name, std::string_view what) {
  if (name == "include") return FitOptions::Misses::include;
  if (name == "exclude") return FitOptions::Misses::exclude;
  if (name == "exclude-local") return FitOptions::Misses::exclude_local;
  throw Error(fmt::format("{}: expected include, exclude or exclude-local, got '{}'", what, name));
}

const char* misses_name(FitOptions::Misses m) {
  return m == FitOptions::Misses::include ? "include" : m == FitOptions::Misses::exclude ? "exclude" : "exclude-local";
}

double fit_value(const Fit& f, recipe::Quantity q) {
  using Q = recipe::Quantity;
  switch (q) {
    case Q::q: return f.q;
    case Q::M_r: return f.M_r;
    case Q::M_G: return f.M_G;
    case Q::sigma_G: return f.sigma_G;
    case Q::phi_ratio: return f.phi_ratio;
    case Q::ejected_mass: return f.ejected_mass;
    case Q::largest_fraction: return f.largest_fraction;
    case Q::largest_over_target: return f.largest_over_target;
    case Q::transferred_mass: return f.transferred_mass;
    case Q::growth_efficiency: return f.growth_efficiency;
    case Q::p_sticking: return f.p_sticking;
    case Q::p_bouncing: return f.p_bouncing;
    case Q::p_erosion: return f.p_erosion;
    case Q::p_fragmentation: return f.p_fragmentation;
    case Q::p_miss: return f.p_miss;
  }
  return NAN;
}

double fit_quantity(const Fit& f, std::string_view name) {
  if (const auto q = recipe::find_quantity(name)) return fit_value(f, *q);
  throw Error(fmt::format("no quantity '{}'", name));
}

namespace {

/// The share-`level` central interval of each quantity over bootstrap replicates of one
/// b-averaged point: `strata` holds, per impact parameter, the collisions run there and its
/// weight; a replicate redraws each stratum's collisions with replacement (misses handled as
/// in the estimate) and refits. Percentile interval, the replicates' NaNs (an undefined
/// phi_ratio) left out.
void bootstrap_point(Point& p, const std::vector<std::pair<double, std::vector<const Collision*>>>& strata,
                     const FitOptions& o, std::uint64_t seed) {
  Rng rng(seed);
  std::map<std::string, std::vector<double>> replicate_values;  // quantity -> its value in each replicate
  p.interval_complete = true;
  for (const auto& [w, list] : strata) p.interval_complete = p.interval_complete && list.size() > 1;
  // Several aggregate realisations: a realisation's aggregates are the same at every b, so its
  // collisions are not independent across the strata. Two stages then: draw R - 1 of the R
  // realisations with replacement (the clusters, as McCarthy & Snowden's n - 1 below), and within
  // each drawn realisation, at every b, m - 1 of its m orientations there. The spread between
  // realisations then enters whole, where the per-stratum draws would dilute it over the strata.
  // One realisation (and older records): the orientations of each stratum are drawn on their own.
  std::set<int> realisations;
  for (const auto& [w, list] : strata)
    for (const Collision* c : list) realisations.insert(c->realisation);
  // stratum -> realisation -> its collisions there
  std::vector<std::map<int, std::vector<const Collision*>>> by_realisation(strata.size());
  for (std::size_t s = 0; s < strata.size(); ++s)
    for (const Collision* c : strata[s].second) by_realisation[s][c->realisation].push_back(c);
  bool clustered = realisations.size() > 1;
  for (const auto& m : by_realisation) clustered = clustered && m.size() == realisations.size();
  const std::vector<int> units(realisations.begin(), realisations.end());
  if (clustered) {
    p.interval_complete = true;
    for (const auto& m : by_realisation)
      for (const auto& [r, list] : m) p.interval_complete = p.interval_complete && list.size() > 1;
  }
  std::vector<const Collision*> cs;
  std::vector<double> ws;
  std::vector<int> drawn;
  for (int r = 0; r < o.bootstrap; ++r) {
    cs.clear();
    ws.clear();
    if (clustered) {
      const std::size_t n = units.size();
      drawn.clear();
      for (std::size_t i = 0; i + 1 < n; ++i) drawn.push_back(units[rng.below(n)]);
      for (std::size_t s = 0; s < strata.size(); ++s) {
        for (int u : drawn) {
          const auto& list = by_realisation[s].at(u);
          const std::size_t m = list.size(), picks = m > 1 ? m - 1 : 1;
          for (std::size_t i = 0; i < picks; ++i) {
            const Collision* c = m > 1 ? list[rng.below(m)] : list.front();
            if (o.drops_misses(p.mass_ratio) && c->miss) continue;
            cs.push_back(c);
            // Each drawn realisation carries the same weight at b, whatever its orientation count.
            ws.push_back(strata[s].first / static_cast<double>(drawn.size() * picks));
          }
        }
      }
    } else {
    for (const auto& [w, list] : strata) {
      // n - 1 draws from the n orientations of a stratum (McCarthy & Snowden 1985): the spread
      // of a stratified mean then matches its unbiased variance estimate, where n draws would
      // shrink it by (n - 1)/n, a factor 2 for two orientations. One orientation: kept, no spread.
      const std::size_t n = list.size();
      const std::size_t draws = n > 1 ? n - 1 : 1;
      for (std::size_t i = 0; i < draws; ++i) {
        const Collision* c = n > 1 ? list[rng.below(n)] : list.front();
        if (o.drops_misses(p.mass_ratio) && c->miss) continue;
        cs.push_back(c);
        ws.push_back(w / static_cast<double>(draws));
      }
    }
    }
    if (cs.empty()) continue;
    const double wsum = std::accumulate(ws.begin(), ws.end(), 0.0);
    for (double& x : ws) x /= wsum;
    const Fit f = fit_weighted(cs, ws, o);
    for (const auto& q : recipe::kQuantities) {
      const double v = fit_value(f, q.id);
      if (std::isfinite(v)) replicate_values[std::string(q.name)].push_back(v);
    }
  }
  p.bootstrap_replicates = o.bootstrap;
  const double tail = 0.5 * (1.0 - o.interval_level);
  for (auto& entry : replicate_values) {
    std::vector<double>& v = entry.second;  // a named reference: clang 14 cannot capture bindings
    std::sort(v.begin(), v.end());
    // Linear interpolation between order statistics (the "type 7" quantile).
    auto quantile = [&](double u) {
      const double h = u * static_cast<double>(v.size() - 1);
      const auto lo = static_cast<std::size_t>(std::floor(h));
      const std::size_t hi = std::min(v.size() - 1, lo + 1);
      return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
    };
    p.interval[entry.first] = {quantile(tail), quantile(1.0 - tail)};
  }
}

}  // namespace

std::vector<Collision> select_compatible(std::vector<Collision> cs, const FitOptions& o) {
  auto values = [&](auto get) {
    std::set<std::string> v;
    for (const auto& c : cs) v.insert(get(c));
    return v;
  };
  auto list = [](const std::set<std::string>& v) {
    std::string out;
    for (const auto& x : v) out += (out.empty() ? "" : ", ") + (x.empty() ? std::string("(none)") : x);
    return out;
  };
  const auto fakes = values([](const Collision& c) { return std::string(c.fake ? "fake" : "engine"); });
  if (fakes.size() > 1) throw Error("analyse: the results mix fake-runner records with engine records; analyse them apart");
  if (!o.model.empty()) {
    std::vector<Collision> keep;
    for (auto& c : cs)
      if (c.model == o.model) keep.push_back(std::move(c));
    if (keep.empty()) throw Error(fmt::format("analyse: --model {}: no record of that model", o.model));
    cs = std::move(keep);
  }
  const auto models = values([](const Collision& c) { return c.model; });
  if (models.size() > 1)
    throw Error(fmt::format("analyse: the results hold {} contact models ({}); choose one with --model", models.size(), list(models)));
  const auto materials = values([](const Collision& c) { return c.material; });
  if (materials.size() > 1)
    throw Error(fmt::format("analyse: the results hold {} materials ({}); analyse them apart", materials.size(), list(materials)));
  const auto versions = values([](const Collision& c) { return c.version; });
  if (versions.size() > 1 && !o.allow_mixed_versions)
    throw Error(fmt::format("analyse: the results were written by {} program versions ({}); rerun them with one, or pass "
                            "--allow-mixed-versions",
                            versions.size(), list(versions)));
  return cs;
}

Analysis analyse(const std::vector<nlohmann::json>& records, const FitOptions& o) {
  Analysis a;
  std::vector<Collision> cs;
  std::set<std::string> ids;
  for (const auto& r : records) {
    Collision c = collision_from_record(r);
    if (!c.id.empty() && !ids.insert(c.id).second) {
      ++a.duplicates;
      continue;
    }
    cs.push_back(std::move(c));
  }
  cs = select_compatible(std::move(cs), o);
  a.records = cs.size();
  if (!cs.empty()) a.model = cs.front().model, a.material = cs.front().material;
  {
    std::set<std::string> v;
    for (const auto& c : cs) v.insert(c.version);
    a.versions.assign(v.begin(), v.end());
  }
  // Column axis of a class (at a mass ratio): the nominal phi, else the mean measured phi_ini.
  std::map<std::string, std::pair<double, int>> phi_sum;
  auto class_key = [](const Collision& c) { return c.class_name + "|" + key_num(c.mass_ratio); };
  for (const auto& c : cs) {
    auto& [s, n] = phi_sum[class_key(c)];
    if (std::isfinite(c.phi_ini)) s += c.phi_ini, ++n;
  }
  // group -> b -> collisions
  std::map<std::tuple<std::string, double, double>, std::map<double, std::vector<const Collision*>>> groups;
  for (const auto& c : cs) groups[{c.class_name, std::stod(key_num(c.mass_ratio)), c.velocity}][c.b_frac].push_back(&c);
  for (const auto& [key, by_b] : groups) {
    const auto& [cls, ratio, v] = key;
    Point base;
    base.class_name = cls;
    base.mass_ratio = ratio;
    base.velocity = v;
    const Collision& first = *by_b.begin()->second.front();
    const auto& ps = phi_sum[class_key(first)];
    base.phi_axis = first.phi_label > 0 ? first.phi_label : (ps.second ? ps.first / ps.second : 0.0);
    base.orientations_min = SIZE_MAX;
    std::vector<const Collision*> all;
    std::vector<double> bvals;
    for (const auto& [b, list] : by_b) {
      bvals.push_back(b);
      base.orientations_min = std::min(base.orientations_min, list.size());
      base.orientations_max = std::max(base.orientations_max, list.size());
      for (const auto* c : list) base.misses += c->miss ? 1 : 0;
      for (const auto* c : list) base.unsettled += c->settled ? 0 : 1;
    }
    base.b_values = bvals;
    const bool drop_misses = o.drops_misses(ratio);
    const std::vector<double> wb = b_weights(bvals, o.b_scheme);
    std::vector<double> ws;
    std::vector<std::pair<double, std::vector<const Collision*>>> strata;  // (w_b, collisions at b)
    std::size_t k = 0;
    for (const auto& [b, list] : by_b) {
      strata.emplace_back(wb[k], list);
      std::vector<const Collision*> used;
      for (const auto* c : list)
        if (!(drop_misses && c->miss)) used.push_back(c);
      const std::size_t n_all = list.size();
      ++k;
      if (used.empty()) continue;  // every orientation missed: no weight (misses dropped)
      std::vector<double> w1(used.size(), 1.0 / static_cast<double>(used.size()));
      Point pb = base;
      pb.b_frac = b;
      pb.b_values = {b};
      pb.orientations_min = pb.orientations_max = n_all;
      pb.misses = 0;
      for (const auto* c : list) pb.misses += c->miss ? 1 : 0;
      pb.unsettled = 0;
      for (const auto* c : list) pb.unsettled += c->settled ? 0 : 1;
      pb.fit = fit_weighted(used, w1, o);
      a.per_b.push_back(std::move(pb));
      // A miss has weight zero; the hits at b keep theirs (w_b / orientations at b).
      for (const auto* c : used) {
        all.push_back(c);
        ws.push_back(wb[k - 1] / static_cast<double>(n_all));
      }
    }
    if (all.empty()) continue;
    const double wsum = std::accumulate(ws.begin(), ws.end(), 0.0);
    for (double& w : ws) w /= wsum;  // 1 unless misses were dropped
    base.fit = fit_weighted(all, ws, o);
    if (o.bootstrap > 0) {
      // The seed of a point depends on its key only, so adding a point leaves the others' draws.
      const std::string id = fmt::format("{}|{}|{}", cls, key_num(ratio), key_num(v));
      bootstrap_point(base, strata, o, Rng::mix(o.bootstrap_seed, fnv1a64(id)));
    }
    a.averaged.push_back(std::move(base));
  }
  return a;
}

nlohmann::json point_json(const Point& p) {
  const Fit& f = p.fit;
  auto fin = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  nlohmann::json j = {{"class", p.class_name},
                      {"phi_axis", p.phi_axis},
                      {"mass_ratio", p.mass_ratio},
                      {"velocity", p.velocity},
                      {"b_frac", p.b_frac < 0 ? nlohmann::json("averaged") : nlohmann::json(p.b_frac)},
                      {"b_values", p.b_values},
                      {"orientations_min", p.orientations_min},
                      {"orientations_max", p.orientations_max},
                      {"collisions", f.collisions},
                      {"misses", p.misses},
                      {"unsettled", p.unsettled},
                      {"E_over_N_Ebr", fin(f.e_over_n_ebr)},
                      {"E_over_N_Eroll", fin(f.e_over_n_eroll)},
                      {"E_over_Nmu_Ebr", fin(f.e_over_nmu_ebr)},
                      {"phi_ini", fin(f.phi_ini)},
                      {"q", f.q},
                      {"q_fitted", f.q_fitted},
                      {"q_bins", f.q_bins},
                      {"M_r", fin(f.M_r)},
                      {"M_G", fin(f.M_G)},
                      {"sigma_G", fin(f.sigma_G)},
                      {"phi_ratio", fin(f.phi_ratio)},
                      {"ejected_mass", fin(f.ejected_mass)},
                      {"largest_fraction", fin(f.largest_fraction)},
                      {"F_m_over_m0", f.bin_x},
                      {"F", f.F}};
  for (const auto& q : recipe::kQuantities)  // every registered quantity, the seed's above included
    if (q.id != recipe::Quantity::q) j[std::string(q.name)] = fin(fit_value(f, q.id));
  if (p.bootstrap_replicates > 0) {
    nlohmann::json iv = nlohmann::json::object();
    for (const auto& [q, b] : p.interval) iv[q] = {b.lo, b.hi};
    j["interval"] = iv;
    j["interval_complete"] = p.interval_complete;
    j["bootstrap_replicates"] = p.bootstrap_replicates;
  }
  return j;
}

nlohmann::json analysis_json(const Analysis& a, const FitOptions& o, const std::vector<std::string>& results,
                             const std::string& study, const nlohmann::json& program) {
  nlohmann::json j = {{"program", program},
                      {"inputs",
                       {{"results", results},
                        {"study", study},
                        {"bins_per_decade", o.bins_per_decade},
                        {"min_bins", o.min_bins},
                        {"q_min_M_r", o.q_min_M_r},
                        {"split", o.split},
                        {"b_weights", o.b_scheme == BWeights::midpoint ? "midpoint" : "trapezoid"},
                        {"misses", misses_name(o.misses)},
                        {"model", o.model},
                        {"slope_fit", o.slope_fit == SlopeFit::likelihood ? "likelihood" : "bins"},
                        {"allow_mixed_versions", o.allow_mixed_versions},
                        {"phi_of_hits_only", o.phi_of_hits_only},
                        {"bootstrap", o.bootstrap},
                        {"interval_level", o.interval_level},
                        {"bootstrap_seed", o.bootstrap_seed}}},
                      {"model", a.model},
                      {"material", a.material},
                      {"record_versions", a.versions},
                      {"collisions", a.records},
                      {"duplicates", a.duplicates}};
  j["points"] = nlohmann::json::array();
  for (const auto& p : a.averaged) j["points"].push_back(point_json(p));
  j["per_b"] = nlohmann::json::array();
  for (const auto& p : a.per_b) j["per_b"].push_back(point_json(p));
  return j;
}

nlohmann::json table_provenance(const nlohmann::json& j) {
  const nlohmann::json in = j.value("inputs", nlohmann::json::object());
  auto joined = [](const nlohmann::json& list, bool file_names) {
    std::string out;
    for (const auto& x : list) {
      std::string v = x.is_string() ? x.get<std::string>() : x.dump();
      if (file_names) v = fs::path(v).filename().string();
      out += (out.empty() ? "" : file_names ? " " : ", ") + v;
    }
    return out;
  };
  return {{"program", j.value("program", nlohmann::json::object())},
          {"study", in.value("study", std::string())},
          {"model", j.value("model", std::string())},
          {"material", j.value("material", std::string())},
          {"records_written_by", joined(j.value("record_versions", nlohmann::json::array()), false)},
          {"results", joined(in.value("results", nlohmann::json::array()), true)},
          {"collisions", std::to_string(j.value("collisions", 0))},
          {"seeds", "per collision in the results (task.seed, from the study's seed)"},
          {"fit", fmt::format("split {}, {} bins per decade, min_bins {}, slope {}, b weights {}, misses: {}, phi_ratio {}{}",
                              in.value("split", 0.25), in.value("bins_per_decade", 5), in.value("min_bins", 3),
                              in.value("slope_fit", std::string()), in.value("b_weights", std::string()),
                              in.value("misses", std::string("include")),
                              in.value("phi_of_hits_only", true) ? "over the hits" : "with the misses",
                              in.value("q_min_M_r", 0.0) > 0 ? fmt::format(", q fitted where M_r >= {}", in.value("q_min_M_r", 0.0))
                                                              : std::string())},
          {"interval_level", in.value("interval_level", 0.68)},
          {"bootstrap", fmt::format("{} replicates, seed {}", in.value("bootstrap", 0),
                                    in.value("bootstrap_seed", std::uint64_t{0}))}};
}

namespace {

double axis_of(const Fit& f, std::string_view axis) {
  if (axis == "E_over_N_Ebr") return f.e_over_n_ebr;
  if (axis == "E_over_N_Eroll") return f.e_over_n_eroll;
  return f.e_over_nmu_ebr;
}

/// Builds the table of one quantity over (velocity rows, class columns) from points of one
/// mass ratio (and one b). Rows with a missing or non-finite cell are dropped (reported).
/// Which number of a point a table holds: the estimate or an end of its bootstrap interval.
/// or the fewest orientations run at one of its impact parameters (an interval needs two).
enum class CellValue { estimate, lower, upper, orientations };

double cell_value(const Point& p, std::string_view q, CellValue which) {
  if (which == CellValue::estimate) return fit_quantity(p.fit, q);
  if (which == CellValue::orientations) return static_cast<double>(p.orientations_min);
  const auto it = p.interval.find(std::string(q));
  if (it == p.interval.end()) return NAN;
  return which == CellValue::lower ? it->second.lo : it->second.hi;
}

std::optional<recipe::Table> build_table(const std::vector<const Point*>& pts, const recipe::QuantityInfo& qd, std::string& note,
                                         CellValue which = CellValue::estimate) {
  std::map<double, std::string> cols;  // phi -> class
  std::set<double> vels;
  std::map<std::pair<double, std::string>, const Point*> cell;
  for (const auto* p : pts) {
    auto [it, fresh] = cols.emplace(p->phi_axis, p->class_name);
    if (!fresh && it->second != p->class_name) {
      note += fmt::format("classes '{}' and '{}' have the same phi axis value {}; table skipped. ", it->second,
                          p->class_name, p->phi_axis);
      return std::nullopt;
    }
    vels.insert(p->velocity);
    cell[{p->velocity, p->class_name}] = p;
  }
  recipe::Table t;
  t.quantity = std::string(qd.name);
  t.rows.name = std::string(qd.axis);
  t.rows.scale = recipe::AxisScale::log;
  t.cols.name = "phi_ini";
  t.cols.scale = recipe::AxisScale::linear;
  for (const auto& [phi, cls] : cols) t.cols.values.push_back(phi);
  for (double v : vels) {
    std::vector<double> row;
    double axis = 0;
    bool ok = true;
    for (const auto& [phi, cls] : cols) {
      auto it = cell.find({v, cls});
      if (it == cell.end()) {
        ok = false;
        break;
      }
      const double val = cell_value(*it->second, qd.name, which);
      if (!std::isfinite(val)) {
        ok = false;
        break;
      }
      row.push_back(val);
      axis += axis_of(it->second->fit, qd.axis);
    }
    if (!ok) {
      note += fmt::format("{}: row v = {} cm/s dropped (missing or undefined cells). ", qd.name, v);
      continue;
    }
    axis /= static_cast<double>(cols.size());
    if (!t.rows.values.empty() && !(axis > t.rows.values.back())) {
      note += fmt::format("{}: row v = {} cm/s dropped (energy axis not increasing). ", qd.name, v);
      continue;
    }
    t.rows.values.push_back(axis);
    t.values.insert(t.values.end(), row.begin(), row.end());
  }
  if (t.rows.values.empty()) return std::nullopt;
  t.set_meta("description", std::string(qd.description));
  return t;
}

}  // namespace

std::vector<std::string> write_tables(const Analysis& a, const std::string& dir, const nlohmann::json& prov) {
  std::vector<std::string> written;
  const double interval_level = prov.value("interval_level", 0.68);
  fs::create_directories(dir);
  std::map<double, std::vector<const Point*>> by_ratio;
  std::map<std::pair<double, double>, std::vector<const Point*>> by_ratio_b;
  for (const auto& p : a.averaged) by_ratio[p.mass_ratio].push_back(&p);
  for (const auto& p : a.per_b) by_ratio_b[{p.mass_ratio, p.b_frac}].push_back(&p);
  const std::string program = prov.contains("program") ? prov["program"].dump() : "sand";
  const std::string study = prov.value("study", std::string("?"));
  double local_ratio = -1;
  for (const auto& [r, pts] : by_ratio)
    if (r < FitOptions::kLocalMassRatio && (local_ratio < 0 || r < local_ratio)) local_ratio = r;
  auto emit = [&](recipe::Table t, const std::string& path, const std::string& branch, double ratio,
                  const std::string& bdesc) {
    t.set_meta("branch", branch);
    t.set_meta("mass_ratio", fmt::format("{:g}", ratio));
    t.set_meta("impact_parameter", bdesc);
    t.set_meta("source", "sand analyse of study '" + study + "'");
    t.set_meta("program", program);
    // The rest of the provenance (model, material, results files, seeds, fit options) as given.
    for (const auto& [key, value] : prov.items())
      if (key != "program" && key != "study") t.set_meta(key, value.is_string() ? value.get<std::string>() : value.dump());
    fs::create_directories(fs::path(path).parent_path());
    recipe::write_table(path, t);
    written.push_back(path);
  };
  std::string note;
  for (const auto& [r, pts] : by_ratio) {
    const std::string rdir = fmt::format("{}/ratio_{:g}", dir, r);
    const std::string branch = r > FitOptions::kLocalMassRatio ? "global" : "local";
    for (const auto& qd : recipe::kQuantities) {
      auto t = build_table(pts, qd, note);
      if (!t) continue;
      emit(*t, fmt::format("{}/{}.csv", rdir, qd.name), branch, r, "averaged (seed eq. b-average)");
      const std::string q(qd.name);
      std::string name;
      if (r == 1.0 && qd.seed && q != "ejected_mass") name = "global_" + q;
      // The seed's local phi table uses E/(N E_roll) with N the total: as our phi_ratio table.
      if (r == local_ratio && (q == "ejected_mass" || q == "phi_ratio")) name = "local_" + q;
      if (name.empty()) continue;
      emit(*t, fmt::format("{}/{}.csv", dir, name), name.substr(0, name.find('_')), r, "averaged (seed eq. b-average)");
      // The interval's ends, as tables of the same shape (rows where an end is undefined are dropped).
      std::size_t complete = 0, cells = 0;
      int replicates = 0;
      for (const auto* p : pts) {
        cells += 1;
        complete += p->interval_complete ? 1 : 0;
        replicates = std::max(replicates, p->bootstrap_replicates);
      }
      if (replicates == 0) continue;
      for (const auto& [which, end] : {std::pair{CellValue::lower, "lo"}, std::pair{CellValue::upper, "hi"},
                                       std::pair{CellValue::orientations, "orientations"}}) {
        std::string end_note;
        auto te = build_table(pts, qd, end_note, which);
        if (!te) continue;
        const std::string_view e = end;
        if (e == "orientations") {
          te->quantity = "orientations";
          te->set_meta("description", "fewest orientations run at one impact parameter of the cell (an interval needs 2)");
        }
        te->set_meta("interval", fmt::format("{} of the bootstrap interval holding {:g}% of {} replicates (stratified by b); "
                                             "{} of {} points have more than one orientation at every b",
                                             e == "lo" ? "lower end" : e == "hi" ? "upper end" : "orientations per cell",
                                             100 * interval_level, replicates, complete, cells));
        emit(*te, fmt::format("{}/interval/{}_{}.csv", dir, name, end), name.substr(0, name.find('_')), r,
             "averaged (seed eq. b-average)");
      }
    }
  }
  for (const auto& [rb, pts] : by_ratio_b) {
    const std::string bdir = fmt::format("{}/ratio_{:g}/b_{:g}", dir, rb.first, rb.second);
    for (const auto& qd : recipe::kQuantities) {
      auto t = build_table(pts, qd, note);
      if (!t) continue;
      emit(*t, fmt::format("{}/{}.csv", bdir, qd.name), rb.first > FitOptions::kLocalMassRatio ? "global" : "local", rb.first,
           fmt::format("b/b_max = {:g} (orientation average only)", rb.second));
    }
  }
  // Over the mass ratio (the seed simulated 1e-3 ... 1 but tabulated only the limits): per
  // class, rows = velocity [cm/s], columns = mass ratio (the scaled energies differ between
  // the columns of one row, so the row axis is the velocity itself).
  std::map<std::string, std::vector<const Point*>> by_class;
  for (const auto& p : a.averaged) by_class[p.class_name].push_back(&p);
  for (const auto& [cls, pts] : by_class) {
    std::set<double> ratios, vels;
    std::map<std::pair<double, double>, const Point*> cell;
    for (const auto* p : pts) {
      ratios.insert(p->mass_ratio);
      vels.insert(p->velocity);
      cell[{p->velocity, p->mass_ratio}] = p;
    }
    if (ratios.size() < 2) continue;
    for (const auto& qd : recipe::kQuantities) {
      recipe::Table t;
      t.quantity = std::string(qd.name);
      t.rows.name = "velocity";
      t.rows.unit = "cm/s";
      t.rows.scale = recipe::AxisScale::log;
      t.cols.name = "mass_ratio";
      t.cols.scale = recipe::AxisScale::log;
      t.cols.values.assign(ratios.begin(), ratios.end());
      for (double v : vels) {
        std::vector<double> row;
        for (double r : ratios) {
          auto it = cell.find({v, r});
          const double val = it == cell.end() ? NAN : fit_quantity(it->second->fit, qd.name);
          if (!std::isfinite(val)) break;
          row.push_back(val);
        }
        if (row.size() != ratios.size()) {
          note += fmt::format("{} vs mass ratio, class {}: row v = {} dropped. ", qd.name, cls, v);
          continue;
        }
        t.rows.values.push_back(v);
        t.values.insert(t.values.end(), row.begin(), row.end());
      }
      if (t.rows.values.empty()) continue;
      t.set_meta("description", std::string(qd.description) + "; over velocity and mass ratio m_p/m_t");
      t.set_meta("class", cls);
      t.set_meta("impact_parameter", "averaged (seed eq. b-average)");
      t.set_meta("source", "sand analyse of study '" + study + "'");
      t.set_meta("program", program);
      const std::string path = fmt::format("{}/class_{}/{}_vs_mass_ratio.csv", dir, cls, qd.name);
      fs::create_directories(fs::path(path).parent_path());
      recipe::write_table(path, t);
      written.push_back(path);
    }
  }
  // The mass ratio as a recipe axis (issue 26): per quantity one table over (mass_ratio,
  // E_over_Nmu_Ebr, phi_ini), mass-ratio/<quantity>.csv, with its interval's ends. E / (N_mu E_br)
  // = m0 v^2 / (2 E_br) at every mass ratio, so one velocity is one row in every slice.
  {
    std::map<std::string, std::map<double, std::map<double, const Point*>>> grid;  // class -> ratio -> v -> point
    std::set<double> ratios;
    for (const auto& p : a.averaged) {
      grid[p.class_name][p.mass_ratio][p.velocity] = &p;
      ratios.insert(p.mass_ratio);
    }
    if (ratios.size() >= 2) {
      // the classes run at every ratio, each at the velocities common to all of them
      std::map<double, std::string> cols;  // phi -> class
      std::set<double> vels;
      bool first = true;
      for (const auto& [cls, by_r] : grid) {
        if (by_r.size() != ratios.size()) {
          note += fmt::format("mass-ratio tables: class '{}' is not run at every mass ratio; left out. ", cls);
          continue;
        }
        double phi = 0;
        for (const auto& [r, by_v] : by_r) phi += by_v.begin()->second->phi_axis;
        phi /= static_cast<double>(by_r.size());
        if (!cols.emplace(phi, cls).second) {
          note += fmt::format("mass-ratio tables: classes '{}' and '{}' share phi {}; '{}' left out. ", cols[phi], cls, phi, cls);
          continue;
        }
        for (const auto& [r, by_v] : by_r) {
          std::set<double> here;
          for (const auto& [v, p] : by_v) here.insert(v);
          if (first) vels = here, first = false;
          std::set<double> both;
          std::set_intersection(vels.begin(), vels.end(), here.begin(), here.end(), std::inserter(both, both.begin()));
          vels = both;
        }
      }
      for (const auto& qd : recipe::kQuantities) {
        if (cols.empty() || vels.empty()) break;
        for (const auto& [which, end] : {std::pair{CellValue::estimate, ""}, std::pair{CellValue::lower, "lo"},
                                         std::pair{CellValue::upper, "hi"}}) {
          recipe::Table t;
          t.quantity = std::string(qd.name);
          recipe::Axis ra;
          ra.name = "mass_ratio";
          ra.scale = recipe::AxisScale::log;
          ra.values.assign(ratios.begin(), ratios.end());
          t.outer = {ra};
          t.rows.name = "E_over_Nmu_Ebr";
          t.rows.scale = recipe::AxisScale::log;
          t.cols.name = "phi_ini";
          for (const auto& [phi, cls] : cols) t.cols.values.push_back(phi);
          // a velocity with an undefined cell at any ratio is dropped from every slice
          std::vector<double> keep;
          for (double v : vels) {
            bool ok = true;
            for (double r : ratios)
              for (const auto& [phi, cls] : cols) ok = ok && std::isfinite(cell_value(*grid[cls][r][v], qd.name, which));
            if (ok) keep.push_back(v);
          }
          if (keep.empty()) continue;
          for (double v : keep) {
            double e = 0;
            std::size_t n = 0;
            for (double r : ratios)
              for (const auto& [phi, cls] : cols) e += grid[cls][r][v]->fit.e_over_nmu_ebr, ++n;
            t.rows.values.push_back(e / static_cast<double>(n));
          }
          if (!std::is_sorted(t.rows.values.begin(), t.rows.values.end())) continue;
          for (double r : ratios)
            for (double v : keep)
              for (const auto& [phi, cls] : cols) t.values.push_back(cell_value(*grid[cls][r][v], qd.name, which));
          t.set_meta("description", std::string(qd.description) + "; over the mass ratio m_p/m_t, E/(N_mu E_br) and phi_ini");
          t.set_meta("branch", "mass-ratio");
          std::string classes;
          for (const auto& [phi, cls] : cols) classes += (classes.empty() ? "" : " ") + fmt::format("{}={:.6g}", cls, phi);
          t.set_meta("classes", classes);
          t.set_meta("impact_parameter", "averaged (seed eq. b-average)");
          if (*end) t.set_meta("interval", fmt::format("{} end of the bootstrap interval holding {:g}% of the replicates",
                                                       std::string_view(end) == "lo" ? "lower" : "upper", 100 * interval_level));
          t.set_meta("source", "sand analyse of study '" + study + "'");
          t.set_meta("program", program);
          for (const auto& [key, value] : prov.items())
            if (key != "program" && key != "study") t.set_meta(key, value.is_string() ? value.get<std::string>() : value.dump());
          const std::string path = *end ? fmt::format("{}/mass-ratio/interval/{}_{}.csv", dir, qd.name, end)
                                        : fmt::format("{}/mass-ratio/{}.csv", dir, qd.name);
          fs::create_directories(fs::path(path).parent_path());
          recipe::write_table(path, t);
          written.push_back(path);
        }
      }
    }
  }
  if (!note.empty()) {
    std::size_t n = 0;
    for (std::size_t pos = note.find("dropped"); pos != std::string::npos; pos = note.find("dropped", pos + 1)) ++n;
    const std::size_t cut = note.find(". ");
    std::fprintf(stderr, "sand analyse: note: %s%s\n", note.substr(0, cut == std::string::npos ? note.size() : cut + 1).c_str(),
                 n > 1 ? fmt::format(" ({} table rows dropped in all: missing or undefined cells, e.g. an impact parameter where every orientation missed)", n).c_str() : "");
  }
  return written;
}

std::string compare_tables(const std::string& dir, const std::string& reference, nlohmann::json& json) {
  static const char* kNames[] = {"global_q",         "global_M_r",         "global_M_G",     "global_sigma_G",
                                 "global_phi_ratio", "local_ejected_mass", "local_phi_ratio"};
  std::string out, summary;
  json = nlohmann::json::array();
  // Nearest row by energy within 5 %, nearest column by phi within 0.02.
  auto row_of = [](const recipe::Table& t, double x) {
    std::optional<std::size_t> oi;
    for (std::size_t k = 0; k < t.n_rows(); ++k)
      if (std::abs(std::log(t.rows.values[k] / x)) < 0.05) oi = k;
    return oi;
  };
  auto col_of = [](const recipe::Table& t, double phi) {
    std::optional<std::size_t> oj;
    for (std::size_t k = 0; k < t.n_cols(); ++k)
      if (std::abs(t.cols.values[k] - phi) < 0.02 &&
          (!oj || std::abs(t.cols.values[k] - phi) < std::abs(t.cols.values[*oj] - phi)))
        oj = k;
    return oj;
  };
  auto value_at = [&](const std::optional<recipe::Table>& t, double x, double phi) -> std::optional<double> {
    if (!t) return std::nullopt;
    const auto i = row_of(*t, x);
    const auto j = col_of(*t, phi);
    if (!i || !j) return std::nullopt;
    return t->at(*i, *j);
  };
  for (const char* name : kNames) {
    const std::string ours_path = fmt::format("{}/{}.csv", dir, name);
    const std::string ref_path = fmt::format("{}/{}.csv", reference, name);
    if (!fs::exists(ours_path) || !fs::exists(ref_path)) continue;
    const recipe::Table ours = recipe::read_table(ours_path);
    const recipe::Table ref = recipe::read_table(ref_path);
    std::optional<recipe::Table> lo_t, hi_t;
    const std::string lo_path = fmt::format("{}/interval/{}_lo.csv", dir, name);
    const std::string hi_path = fmt::format("{}/interval/{}_hi.csv", dir, name);
    if (fs::exists(lo_path) && fs::exists(hi_path)) lo_t = recipe::read_table(lo_path), hi_t = recipe::read_table(hi_path);
    std::optional<recipe::Table> n_t;  // orientations per cell: an interval from one is no interval
    const std::string n_path = fmt::format("{}/interval/{}_orientations.csv", dir, name);
    if (fs::exists(n_path)) n_t = recipe::read_table(n_path);
    // Mass ratios span decades: their differences are taken in log10.
    const bool in_log = std::string_view(name) == "global_M_r" || std::string_view(name) == "local_ejected_mass";
    out += fmt::format("\n## {}: {} over {} (rows) and phi_ini (columns); cells: seed / sand{} (sand - seed{})\n\n", name,
                       ref.quantity, ref.rows.name, lo_t ? " [interval]" : "", in_log ? ", in log10" : "");
    out += fmt::format("| {} |", ref.rows.name);
    for (double phi : ref.cols.values) out += fmt::format(" {:.3g} |", phi);
    out += "\n|---|";
    for (std::size_t j = 0; j < ref.n_cols(); ++j) out += "---|";
    out += "\n";
    std::size_t compared = 0, with_interval = 0, inside = 0, single = 0;
    double sq = 0;
    for (std::size_t i = 0; i < ref.n_rows(); ++i) {
      const double x = ref.rows.values[i];
      out += fmt::format("| {:.3g} |", x);
      for (std::size_t j = 0; j < ref.n_cols(); ++j) {
        const double phi = ref.cols.values[j];
        const double seed_v = ref.at(i, j);
        nlohmann::json cellj = {{"table", name}, {"energy", x}, {"phi_ini", phi}, {"seed", seed_v}};
        const auto v = value_at(ours, x, phi);
        if (!v) {
          cellj["sand"] = nullptr;
          out += fmt::format(" {:.3g} / - |", seed_v);
          json.push_back(cellj);
          continue;
        }
        cellj["sand"] = *v;
        double diff = *v - seed_v;
        if (in_log) diff = (*v > 0 && seed_v > 0) ? std::log10(*v / seed_v) : NAN;
        if (std::isfinite(diff)) ++compared, sq += diff * diff;
        cellj["difference"] = std::isfinite(diff) ? nlohmann::json(diff) : nlohmann::json(nullptr);
        std::string iv;
        const auto lo = value_at(lo_t, x, phi), hi = value_at(hi_t, x, phi);
        const auto n_or = value_at(n_t, x, phi);
        if (lo && hi && n_or && *n_or < 2) {
          ++single;
          iv = " [1 orientation]";
        } else if (lo && hi) {
          ++with_interval;
          const bool in = *lo <= seed_v && seed_v <= *hi;
          inside += in ? 1 : 0;
          cellj["interval"] = {*lo, *hi};
          cellj["seed_inside"] = in;
          iv = fmt::format(" [{:.3g}, {:.3g}]{}", *lo, *hi, in ? "" : " *");
        }
        out += fmt::format(" {:.3g} / {:.3g}{} ({:+.2g}) |", seed_v, *v, iv, diff);
        json.push_back(cellj);
      }
      out += "\n";
    }
    const double rms = compared ? std::sqrt(sq / static_cast<double>(compared)) : NAN;
    out += fmt::format("\n{} of {} seed cells compared; RMS difference {:.3g}{}", compared, ref.n_rows() * ref.n_cols(), rms,
                       in_log ? " (log10)" : "");
    if (lo_t) out += fmt::format("; the seed's value lies inside our interval in {} of {} cells with an interval (* marks the others)", inside, with_interval);
    if (single) out += fmt::format("; {} cells have one orientation at some b (no interval)", single);
    out += "\n";
    summary += fmt::format("| {} | {} / {} | {:.3g}{} | {} |\n", name, compared, ref.n_rows() * ref.n_cols(), rms,
                           in_log ? " (log10)" : "",
                           lo_t ? fmt::format("{} of {}{}", inside, with_interval,
                                              single ? fmt::format(" ({} cells: 1 orientation)", single) : std::string())
                                : std::string("-"));
  }
  if (out.empty()) return "no table of the same name in both directories\n";
  return "\n| table | cells compared | RMS (sand - seed) | seed inside our interval |\n|---|---|---|---|\n" + summary + out;
}

}  // namespace sand::analysis
