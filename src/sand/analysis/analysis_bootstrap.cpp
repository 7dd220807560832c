// The analysis's intervals (analysis_impl.hpp): the cluster bootstrap of one b-averaged point.
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <string>

#include "sand/analysis/analysis_impl.hpp"
#include "sand/core/rng.hpp"

namespace sand::analysis {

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

}  // namespace sand::analysis
