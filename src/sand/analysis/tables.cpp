// The analysis's recipe tables (tables.hpp): per mass ratio and impact parameter, the shipped
// tables' names with their intervals' ends, over the mass ratio per class, and the mass-ratio
// axis (mass-ratio/).
#include "sand/analysis/tables.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <string_view>

#include <fmt/format.h>

#include "sand/recipe/table.hpp"

namespace fs = std::filesystem;

namespace sand::analysis {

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

}  // namespace sand::analysis
