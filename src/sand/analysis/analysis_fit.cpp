// The analysis's fits (analysis.hpp): F(m) of a weighted set of collisions and the seed's
// quantities (q, M_r, M_G, sigma_G, phi_ratio) with those beyond the seed (recipe/quantities.hpp).
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "sand/analysis/analysis.hpp"
#include "sand/core/error.hpp"

namespace sand::analysis {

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

}  // namespace sand::analysis
