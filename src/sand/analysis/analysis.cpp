// The analysis (analysis.hpp): the b weights, the names of the fit choices, the grouping of the
// records into points (analyse) and their JSON. The records are read in analysis_records.cpp,
// fitted in analysis_fit.cpp and bootstrapped in analysis_bootstrap.cpp.
#include "sand/analysis/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <set>
#include <tuple>

#include <fmt/format.h>

#include "sand/analysis/analysis_impl.hpp"
#include "sand/core/error.hpp"
#include "sand/core/rng.hpp"

namespace sand::analysis {
namespace {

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

void check_limit(const OptionLimit& limit, double value) {
  if (!(value >= limit.lo && value <= limit.hi))
    throw Error(fmt::format("{} must be in [{:g}, {:g}], got {:g}", limit.name, limit.lo, limit.hi, value));
}

void check_fit_options(const FitOptions& o) {
  check_limit(limits::bins_per_decade, o.bins_per_decade);
  check_limit(limits::min_bins, o.min_bins);
  check_limit(limits::q_min_M_r, o.q_min_M_r);
  check_limit(limits::split, o.split);
  check_limit(limits::bootstrap, o.bootstrap);
  check_limit(limits::interval_level, o.interval_level);
  check_limit(limits::bootstrap_seed, static_cast<double>(o.bootstrap_seed));
}

Analysis analyse(const std::vector<nlohmann::json>& records, const FitOptions& o) {
  check_fit_options(o);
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

}  // namespace sand::analysis
