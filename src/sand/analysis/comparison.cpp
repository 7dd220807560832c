#include "sand/analysis/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <string_view>

#include <fmt/format.h>

#include "sand/recipe/table.hpp"

namespace fs = std::filesystem;

namespace sand::analysis {
namespace {

constexpr const char* kTables[] = {"global_q",         "global_M_r",         "global_M_G",     "global_sigma_G",
                                   "global_phi_ratio", "local_ejected_mass", "local_phi_ratio"};

/// Floors of the log tables: below them the value says only "hardly any" (one monomer of 400 is
/// M_r = 2.5e-3 in one collision; the b-average of rarer events goes lower).
double log_floor(const std::string& table) {
  if (table == "global_M_r") return 1e-3;
  if (table == "local_ejected_mass") return 0.1;
  return 0.0;
}

/// Where the "high" energy range starts on a table's row axis.
double high_from(const std::string& axis) {
  if (axis == "E_over_N_Ebr") return 0.9;
  if (axis == "E_over_N_Eroll") return 1.3;
  if (axis == "E_over_Nmu_Ebr") return 3.0;
  return INFINITY;
}

/// The tolerance for a table's mean signed difference (in T units), NaN where none.
double tolerance(const std::string& table, const std::string& range) {
  if (table == "global_q") return range == "high" ? 0.15 : 0.15;
  if (table == "global_M_r") return 0.15;
  if (table == "global_M_G" || table == "global_sigma_G" || table == "global_phi_ratio") return 0.03;
  if (table == "local_ejected_mass") return 0.2;
  if (table == "local_phi_ratio") return 0.02;
  return NAN;
}

std::optional<std::size_t> row_of(const recipe::Table& t, double x) {
  std::optional<std::size_t> oi;
  for (std::size_t k = 0; k < t.n_rows(); ++k)
    if (std::abs(std::log(t.rows.values[k] / x)) < 0.05) oi = k;
  return oi;
}

std::optional<std::size_t> col_of(const recipe::Table& t, double phi) {
  std::optional<std::size_t> oj;
  for (std::size_t k = 0; k < t.n_cols(); ++k)
    if (std::abs(t.cols.values[k] - phi) < 0.02 && (!oj || std::abs(t.cols.values[k] - phi) < std::abs(t.cols.values[*oj] - phi)))
      oj = k;
  return oj;
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

double comparison_transform(const std::string& table, double x) {
  const double floor = log_floor(table);
  if (floor > 0) return std::log10(std::max(x, floor));
  return x;
}

bool comparison_trivial(const std::string& table, double sand, double seed) {
  if (table == "global_q") return sand == 0.0 && seed == 0.0;
  const double floor = log_floor(table);
  if (floor > 0) return sand <= floor && seed <= floor;
  return false;
}

double roughness_along_energy(const std::vector<double>& e, const std::vector<double>& y) {
  double sum = 0;
  int n = 0;
  for (std::size_t i = 1; i + 1 < e.size(); ++i) {
    if (!std::isfinite(y[i - 1]) || !std::isfinite(y[i]) || !std::isfinite(y[i + 1])) continue;
    const double l0 = std::log(e[i - 1]), l1 = std::log(e[i]), l2 = std::log(e[i + 1]);
    const double a = (l2 - l1) / (l2 - l0);  // weight of the left neighbour
    const double r = y[i] - (a * y[i - 1] + (1.0 - a) * y[i + 1]);
    sum += r * r / (1.0 + a * a + (1.0 - a) * (1.0 - a));
    ++n;
  }
  return n ? std::sqrt(sum / n) : NAN;
}

std::vector<FairSummary> fair_comparison(const std::string& dir, const std::string& reference, nlohmann::json& cells) {
  std::vector<FairSummary> out;
  cells = nlohmann::json::array();
  for (const std::string name : kTables) {
    const std::string ours_path = fmt::format("{}/{}.csv", dir, name), ref_path = fmt::format("{}/{}.csv", reference, name);
    if (!fs::exists(ours_path) || !fs::exists(ref_path)) continue;
    const recipe::Table ours = recipe::read_table(ours_path), ref = recipe::read_table(ref_path);
    std::optional<recipe::Table> lo_t, hi_t;
    const std::string lo_path = fmt::format("{}/interval/{}_lo.csv", dir, name);
    const std::string hi_path = fmt::format("{}/interval/{}_hi.csv", dir, name);
    if (fs::exists(lo_path) && fs::exists(hi_path)) lo_t = recipe::read_table(lo_path), hi_t = recipe::read_table(hi_path);
    auto ours_at = [&](const recipe::Table& t, double x, double phi) -> double {
      const auto i = row_of(t, x);
      const auto j = col_of(t, phi);
      return i && j ? t.at(*i, *j) : NAN;
    };
    const std::size_t R = ref.n_rows(), C = ref.n_cols();
    const double split = high_from(ref.rows.name);
    // Transformed values on the seed's grid; NaN where missing or trivial (left out of the roughness).
    std::vector<std::vector<double>> t_seed(C, std::vector<double>(R, NAN)), t_sand(C, std::vector<double>(R, NAN));
    std::vector<std::vector<double>> s_boot(C, std::vector<double>(R, NAN));
    std::vector<std::vector<char>> trivial(C, std::vector<char>(R, 0));
    // The paper's roughness comes from all its cells (not only those we ran), but for its q = 0
    // of "too weak to fit", which is a convention, not a value.
    std::vector<std::vector<double>> t_paper(C, std::vector<double>(R, NAN));
    for (std::size_t j = 0; j < C; ++j)
      for (std::size_t i = 0; i < R; ++i)
        if (!(name == "global_q" && ref.at(i, j) == 0.0)) t_paper[j][i] = comparison_transform(name, ref.at(i, j));
    for (std::size_t j = 0; j < C; ++j)
      for (std::size_t i = 0; i < R; ++i) {
        const double x = ref.rows.values[i], phi = ref.cols.values[j];
        const double seed_v = ref.at(i, j), sand_v = ours_at(ours, x, phi);
        if (!std::isfinite(sand_v)) continue;
        if (comparison_trivial(name, sand_v, seed_v)) {
          trivial[j][i] = 1;
          continue;
        }
        t_seed[j][i] = comparison_transform(name, seed_v);
        t_sand[j][i] = comparison_transform(name, sand_v);
        if (lo_t && hi_t) {
          const double lo = ours_at(*lo_t, x, phi), hi = ours_at(*hi_t, x, phi);
          if (std::isfinite(lo) && std::isfinite(hi))
            s_boot[j][i] = 0.5 * std::abs(comparison_transform(name, hi) - comparison_transform(name, lo));
        }
      }
    // Roughness per energy range: the residual of row i counts in the range of row i.
    auto roughness = [&](const std::vector<std::vector<double>>& t, bool high) {
      double sum = 0;
      int n = 0;
      for (std::size_t j = 0; j < C; ++j)
        for (std::size_t i = 1; i + 1 < R; ++i) {
          if ((ref.rows.values[i] >= split) != high) continue;
          const std::vector<double> e{ref.rows.values[i - 1], ref.rows.values[i], ref.rows.values[i + 1]};
          const std::vector<double> y{t[j][i - 1], t[j][i], t[j][i + 1]};
          const double r = roughness_along_energy(e, y);
          if (std::isfinite(r)) sum += r * r, ++n;
        }
      return n ? std::sqrt(sum / n) : NAN;
    };
    const double all_seed = [&] {
      const double lo = roughness(t_paper, false), hi = roughness(t_paper, true);
      return std::isfinite(lo) && std::isfinite(hi) ? std::sqrt(0.5 * (lo * lo + hi * hi)) : std::isfinite(lo) ? lo : hi;
    }();
    const double all_sand = [&] {
      const double lo = roughness(t_sand, false), hi = roughness(t_sand, true);
      return std::isfinite(lo) && std::isfinite(hi) ? std::sqrt(0.5 * (lo * lo + hi * hi)) : std::isfinite(lo) ? lo : hi;
    }();
    std::map<std::string, std::vector<std::size_t>> members;  // range -> cell indices in `zs`
    std::vector<double> zs, ds, ss;
    FairSummary low{name, "low"}, high{name, "high"}, all{name, "all"};
    for (std::size_t j = 0; j < C; ++j)
      for (std::size_t i = 0; i < R; ++i) {
        const bool is_high = ref.rows.values[i] >= split;
        FairSummary& part = is_high ? high : low;
        if (trivial[j][i]) {
          ++part.trivial, ++all.trivial;
          continue;
        }
        if (!std::isfinite(t_sand[j][i])) {
          ++part.without_sand, ++all.without_sand;
          continue;
        }
        double s_seed = roughness(t_paper, is_high), s_rough = roughness(t_sand, is_high);
        if (!std::isfinite(s_seed)) s_seed = std::isfinite(all_seed) ? all_seed : 0.0;
        if (!std::isfinite(s_rough)) s_rough = all_sand;
        const double s_sand = std::max(std::isfinite(s_boot[j][i]) ? s_boot[j][i] : 0.0, std::isfinite(s_rough) ? s_rough : 0.0);
        const double d = t_sand[j][i] - t_seed[j][i];
        const double s = std::sqrt(s_sand * s_sand + s_seed * s_seed);
        const double z = s > 0 ? d / s : (d == 0 ? 0.0 : INFINITY);
        members[is_high ? "high" : "low"].push_back(zs.size());
        zs.push_back(z), ds.push_back(d), ss.push_back(s_sand);
        cells.push_back({{"table", name}, {"energy", ref.rows.values[i]}, {"phi_ini", ref.cols.values[j]},
                         {"range", is_high ? "high" : "low"}, {"d", d}, {"z", std::isfinite(z) ? nlohmann::json(z) : nlohmann::json(nullptr)},
                         {"s_sand", s_sand}, {"s_seed", s_seed}, {"s_bootstrap", std::isfinite(s_boot[j][i]) ? nlohmann::json(s_boot[j][i]) : nlohmann::json(nullptr)}});
      }
    members["all"] = members["low"];
    members["all"].insert(members["all"].end(), members["high"].begin(), members["high"].end());
    for (FairSummary* part : {&low, &high, &all}) {
      const auto& idx = members[part->range];
      part->in_log = log_floor(name) > 0;
      part->cells = idx.size();
      part->s_seed = part->range == "all" ? all_seed : roughness(t_paper, part->range == "high");
      if (idx.empty()) {
        part->chi2_per_cell = part->share_within_2 = part->bias = part->bias_se = part->rms = part->s_sand_median = NAN;
        out.push_back(*part);
        continue;
      }
      double chi2 = 0, within = 0, sum = 0, sq = 0;
      std::vector<double> s_list;
      for (std::size_t k : idx) {
        chi2 += zs[k] * zs[k];
        within += std::abs(zs[k]) < 2.0 ? 1 : 0;
        sum += ds[k];
        sq += ds[k] * ds[k];
        s_list.push_back(ss[k]);
      }
      const double n = static_cast<double>(idx.size());
      part->chi2_per_cell = chi2 / n;
      part->share_within_2 = within / n;
      part->bias = sum / n;
      part->rms = std::sqrt(sq / n);
      double var = 0;
      for (std::size_t k : idx) var += (ds[k] - part->bias) * (ds[k] - part->bias);
      part->bias_se = idx.size() > 1 ? std::sqrt(var / (n - 1) / n) : NAN;
      part->s_sand_median = median(s_list);
      out.push_back(*part);
    }
  }
  return out;
}

std::string fair_comparison_markdown(const std::vector<FairSummary>& summaries) {
  if (summaries.empty()) return "";
  std::string out =
      "| table | energies | cells (trivial left out) | chi^2 / cell | share |z| < 2 | mean difference (sand - seed) | "
      "tolerance | RMS difference | s_seed | median s_sand |\n|---|---|---|---|---|---|---|---|---|---|\n";
  std::size_t cells = 0;
  double within = 0;
  for (const auto& s : summaries) {
    const double tol = tolerance(s.table, s.range);
    const std::string unit = s.in_log ? " dex" : "";
    std::string verdict = "-";
    if (std::isfinite(tol) && std::isfinite(s.bias))
      verdict = fmt::format("{:.2g}{} {}", tol, unit, std::abs(s.bias) <= tol ? "(met)" : "(**missed**)");
    out += fmt::format("| {} | {} | {} ({}) | {:.3g} | {:.0f} % | {:+.3g} +- {:.2g}{} | {} | {:.3g} | {:.3g} | {:.3g} |\n",
                       s.table, s.range, s.cells, s.trivial, s.chi2_per_cell, 100.0 * s.share_within_2, s.bias, s.bias_se,
                       unit, verdict, s.rms, s.s_seed, s.s_sand_median);
    if (s.range == "all") cells += s.cells, within += s.share_within_2 * static_cast<double>(s.cells);
  }
  out += fmt::format("\nAll tables: |z| < 2 in {} of {} non-trivial cells ({:.0f} %).\n", static_cast<std::size_t>(std::lround(within)),
                     cells, cells ? 100.0 * within / static_cast<double>(cells) : 0.0);
  return out;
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
