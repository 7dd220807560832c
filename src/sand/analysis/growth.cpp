#include "sand/analysis/growth.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include <fmt/format.h>

#include "sand/core/error.hpp"
#include "sand/core/rng.hpp"

namespace sand::analysis {

double growth_efficiency(const Collision& c) {
  double x_max = 0;
  for (const auto& fr : c.fragments) x_max = std::max(x_max, fr.x);
  const double n_p = std::min(c.n1, c.n2), n_t = std::max(c.n1, c.n2);
  return (x_max - n_t) / n_p;
}

Crossing growth_crossing(const std::vector<double>& v, const std::vector<double>& f) {
  if (v.size() != f.size() || v.empty()) throw Error("growth_crossing: velocities and values differ in length or are empty");
  Crossing c;
  if (!(f[0] > 0)) {
    c.below = true;
    c.v = v[0];
    return c;
  }
  for (std::size_t i = 0; i + 1 < v.size(); ++i) {
    if (f[i] > 0 && !(f[i + 1] > 0)) {
      c.v = v[i] + (v[i + 1] - v[i]) * f[i] / (f[i] - f[i + 1]);
      return c;
    }
  }
  c.above = true;
  c.v = NAN;
  return c;
}

namespace {

/// One curve's collisions: velocity index -> b index -> realisation -> f_gro of its orientations.
struct CurveData {
  std::vector<double> v, b;
  std::vector<double> wb;
  std::vector<int> realisations;
  std::vector<std::vector<std::map<int, std::vector<double>>>> f;  // [v][b][realisation]
};

/// f_gro(v) for one draw: `units` are the realisations taken (with repetition), and at each
/// (v, b, realisation) `pick` chooses the orientations (identity for the estimate).
template <class Pick>
std::vector<double> curve_values(const CurveData& d, const std::vector<int>& units, Pick&& pick) {
  std::vector<double> out(d.v.size(), 0.0);
  for (std::size_t iv = 0; iv < d.v.size(); ++iv) {
    double sum_w = 0, sum = 0;
    for (std::size_t ib = 0; ib < d.b.size(); ++ib) {
      const auto& by_r = d.f[iv][ib];
      double s = 0;
      int n = 0;
      for (int u : units) {
        auto it = by_r.find(u);
        if (it == by_r.end() || it->second.empty()) continue;
        s += pick(it->second);
        ++n;
      }
      if (n == 0) continue;
      sum += d.wb[ib] * s / n;
      sum_w += d.wb[ib];
    }
    out[iv] = sum_w > 0 ? sum / sum_w : NAN;
  }
  return out;
}

double mean(const std::vector<double>& x) {
  double s = 0;
  for (double y : x) s += y;
  return x.empty() ? NAN : s / static_cast<double>(x.size());
}

double quantile(std::vector<double> x, double u) {
  if (x.empty()) return NAN;
  std::sort(x.begin(), x.end());
  const double h = u * static_cast<double>(x.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(x.size() - 1, lo + 1);
  return x[lo] + (h - static_cast<double>(lo)) * (x[hi] - x[lo]);
}

std::string num_key(double x) { return fmt::format("{:.6g}", x); }

}  // namespace

std::vector<Collision> unique_collisions(const std::vector<nlohmann::json>& records, std::size_t* duplicates) {
  std::vector<Collision> cs;
  std::set<std::string> ids;
  std::size_t dup = 0;
  for (const auto& r : records) {
    Collision c = collision_from_record(r);
    if (!c.id.empty() && !ids.insert(c.id).second) {
      ++dup;
      continue;
    }
    cs.push_back(std::move(c));
  }
  if (duplicates) *duplicates = dup;
  return cs;
}

void check_growth_options(const GrowthOptions& o) {
  check_limit(limits::bootstrap, o.bootstrap);
  check_limit(limits::interval_level, o.interval_level);
  check_limit(limits::bootstrap_seed, static_cast<double>(o.bootstrap_seed));
}

std::vector<GrowthCurve> growth_curves(const std::vector<Collision>& all, const GrowthOptions& o) {
  check_growth_options(o);
  std::set<std::string> models;
  for (const auto& c : all) models.insert(c.model);
  if (!o.model.empty() && !models.count(o.model))
    throw Error(fmt::format("growth: no records of model '{}' in the results", o.model));
  std::vector<GrowthCurve> curves;
  for (const auto& model : models) {
    if (!o.model.empty() && model != o.model) continue;
    FitOptions fo;
    fo.model = model;
    fo.allow_mixed_versions = o.allow_mixed_versions;
    const std::vector<Collision> cs = select_compatible(all, fo);
    // (class, mass ratio) -> the collisions
    std::map<std::pair<std::string, std::string>, std::vector<const Collision*>> groups;
    for (const auto& c : cs) groups[{c.class_name, num_key(c.mass_ratio)}].push_back(&c);
    for (const auto& [key, list] : groups) {
      GrowthCurve g;
      g.class_name = key.first;
      g.model = model;
      g.material = list.front()->material;
      g.mass_ratio = std::stod(key.second);
      g.n_projectile = std::min(list.front()->n1, list.front()->n2);
      g.n_target = std::max(list.front()->n1, list.front()->n2);
      CurveData d;
      std::set<double> vs, bs;
      std::set<int> rs;
      for (const Collision* c : list) vs.insert(c->velocity), bs.insert(c->b_frac), rs.insert(c->realisation);
      d.v.assign(vs.begin(), vs.end());
      d.b.assign(bs.begin(), bs.end());
      d.realisations.assign(rs.begin(), rs.end());
      d.wb = b_weights(d.b, o.b_scheme);
      d.f.assign(d.v.size(), std::vector<std::map<int, std::vector<double>>>(d.b.size()));
      g.points.resize(d.v.size());
      for (std::size_t iv = 0; iv < d.v.size(); ++iv) g.points[iv].velocity = d.v[iv];
      for (const Collision* c : list) {
        const auto iv = static_cast<std::size_t>(std::lower_bound(d.v.begin(), d.v.end(), c->velocity) - d.v.begin());
        const auto ib = static_cast<std::size_t>(std::lower_bound(d.b.begin(), d.b.end(), c->b_frac) - d.b.begin());
        d.f[iv][ib][c->realisation].push_back(growth_efficiency(*c));
        auto& p = g.points[iv];
        ++p.collisions;
        p.misses += c->miss ? 1 : 0;
        p.unsettled += c->settled ? 0 : 1;
        p.e_over_n_ebr += c->e_over_n_ebr;
      }
      g.realisations = d.realisations.size();
      // A velocity must have been run at every b (the b weights are the study's): one that was
      // not (a sweep still running) is left out of the curve and listed in dropped_velocities.
      for (std::size_t iv = d.v.size(); iv-- > 0;) {
        bool complete = true;
        for (std::size_t ib = 0; ib < d.b.size(); ++ib) complete = complete && !d.f[iv][ib].empty();
        if (complete) continue;
        g.dropped_velocities.insert(g.dropped_velocities.begin(), d.v[iv]);
        d.v.erase(d.v.begin() + static_cast<std::ptrdiff_t>(iv));
        d.f.erase(d.f.begin() + static_cast<std::ptrdiff_t>(iv));
        g.points.erase(g.points.begin() + static_cast<std::ptrdiff_t>(iv));
      }
      if (d.v.empty())
        throw Error(fmt::format("growth: class '{}' (model {}) has no velocity run at every impact parameter", g.class_name, model));
      const std::vector<double> f = curve_values(d, d.realisations, [](const std::vector<double>& x) { return mean(x); });
      for (std::size_t iv = 0; iv < d.v.size(); ++iv) {
        auto& p = g.points[iv];
        p.f_gro = p.lo = p.hi = f[iv];
        p.e_over_n_ebr /= static_cast<double>(p.collisions);
        p.b_values = d.b;
        for (std::size_t ib = 0; ib < d.b.size(); ++ib) {
          double s = 0;
          int n = 0;
          for (const auto& [r, x] : d.f[iv][ib]) s += mean(x), ++n;
          p.f_per_b.push_back(s / n);
        }
      }
      g.threshold = growth_crossing(d.v, f);
      g.threshold_lo = g.threshold_hi = g.threshold.v;
      if (o.bootstrap > 0) {
        Rng rng(Rng::mix(o.bootstrap_seed, fnv1a64(fmt::format("{}|{}|{}", model, g.class_name, key.second))));
        std::vector<std::vector<double>> per_v(d.v.size());
        std::vector<double> crossings;
        int below = 0, above = 0;
        std::vector<int> units;
        const std::size_t R = d.realisations.size();
        for (int rep = 0; rep < o.bootstrap; ++rep) {
          units.clear();
          if (R > 1)
            for (std::size_t i = 0; i + 1 < R; ++i) units.push_back(d.realisations[rng.below(R)]);
          else
            units = d.realisations;
          auto pick = [&](const std::vector<double>& x) {
            const std::size_t m = x.size();
            if (m == 1) return x.front();
            double s = 0;
            for (std::size_t i = 0; i + 1 < m; ++i) s += x[rng.below(m)];
            return s / static_cast<double>(m - 1);
          };
          const std::vector<double> fr = curve_values(d, units, pick);
          for (std::size_t iv = 0; iv < d.v.size(); ++iv) per_v[iv].push_back(fr[iv]);
          const Crossing c = growth_crossing(d.v, fr);
          if (c.below) ++below;
          else if (c.above) ++above;
          else crossings.push_back(c.v);
        }
        const double tail = 0.5 * (1 - o.interval_level);
        for (std::size_t iv = 0; iv < d.v.size(); ++iv) {
          g.points[iv].lo = quantile(per_v[iv], tail);
          g.points[iv].hi = quantile(per_v[iv], 1 - tail);
        }
        // Replicates crossing outside the grid count at its ends, so that they widen the interval
        // the way they should (and the shares say how many there were).
        std::vector<double> ends = crossings;
        for (int i = 0; i < below; ++i) ends.push_back(d.v.front());
        for (int i = 0; i < above; ++i) ends.push_back(d.v.back());
        g.threshold_lo = quantile(ends, tail);
        g.threshold_hi = quantile(ends, 1 - tail);
        g.share_below = static_cast<double>(below) / o.bootstrap;
        g.share_above = static_cast<double>(above) / o.bootstrap;
        g.replicates = o.bootstrap;
      }
      curves.push_back(std::move(g));
    }
  }
  if (curves.empty()) throw Error("growth: no collisions to analyse");
  return curves;
}

nlohmann::json growth_json(const std::vector<GrowthCurve>& curves, const GrowthOptions& o) {
  auto fin = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  nlohmann::json out = nlohmann::json::array();
  for (const auto& g : curves) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& p : g.points)
      pts.push_back({{"velocity", p.velocity},
                     {"f_gro", fin(p.f_gro)},
                     {"f_gro_lo", fin(p.lo)},
                     {"f_gro_hi", fin(p.hi)},
                     {"E_over_N_Ebr", fin(p.e_over_n_ebr)},
                     {"collisions", p.collisions},
                     {"misses", p.misses},
                     {"unsettled", p.unsettled},
                     {"b_values", p.b_values},
                     {"f_gro_per_b", p.f_per_b}});
    const char* where = g.threshold.below ? "below the grid" : g.threshold.above ? "above the grid" : "inside the grid";
    out.push_back({{"class", g.class_name},
                   {"model", g.model},
                   {"material", g.material},
                   {"mass_ratio", g.mass_ratio},
                   {"n_projectile", g.n_projectile},
                   {"n_target", g.n_target},
                   {"realisations", g.realisations},
                   {"dropped_velocities", g.dropped_velocities},
                   {"points", pts},
                   {"threshold",
                    {{"velocity", fin(g.threshold.found() ? g.threshold.v : NAN)},
                     {"where", where},
                     {"lo", fin(g.threshold_lo)},
                     {"hi", fin(g.threshold_hi)},
                     {"share_below_grid", g.share_below},
                     {"share_above_grid", g.share_above},
                     {"replicates", g.replicates}}}});
  }
  return {{"units", "velocity: cm/s; f_gro = (M_largest - M_target) / M_projectile, dimensionless"},
          {"options",
           {{"b_weights", o.b_scheme == BWeights::midpoint ? "midpoint" : "trapezoid"},
            {"bootstrap", o.bootstrap},
            {"interval_level", o.interval_level},
            {"bootstrap_seed", o.bootstrap_seed},
            {"model", o.model}}},
          {"curves", out}};
}

}  // namespace sand::analysis
