// sand analyse RESULTS.jsonl [MORE.jsonl ...] [--json | --csv] [-o DIR] [--compare REFDIR] [--plots]
// Impact-parameter averaging, F(m), the seed's fits, recipe tables and the comparison with the
// seed's tables (see docs/study.md).
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sand/analysis/analysis.hpp"
#include "sand/analysis/comparison.hpp"
#include "sand/analysis/hdf5_out.hpp"
#include "sand/analysis/tables.hpp"
#include "sand/cli/checks.hpp"
#include "sand/cli/commands.hpp"
#include "sand/core/error.hpp"
#include "sand/core/provenance.hpp"
#include "sand/study/results.hpp"

extern char** environ;

namespace sand::cli {
namespace {

namespace fs = std::filesystem;

struct AnalyseArgs {
  std::vector<std::string> inputs;
  bool json = false, csv = false, plots = false;
  std::string out_dir, compare, b_scheme = "midpoint";
  int bins_per_decade = 5, min_bins = 3;
  bool exclude_misses = false;
  std::string misses = "include";
  bool phi_with_misses = false;
  std::string model;               // "" = the results must hold one contact model
  bool allow_mixed_versions = false;
  std::string slope_fit = "bins";
  double q_min_M_r = 0.013;
  double split = 0.25;
  std::string hdf5;                // also write the analysis as HDF5 here
  int bootstrap = 200;             // replicates per point for the intervals (0 = none)
  double interval_level = 0.68;
  std::uint64_t bootstrap_seed = 2009;
};

std::string fmt_num(double x) { return std::isfinite(x) ? fmt::format("{:.4g}", x) : std::string("nan"); }

std::string csv_text(const analysis::Analysis& a) {
  std::string s =
      "class,phi_axis,mass_ratio,velocity_cm_s,b_frac,collisions,E_over_N_Ebr,E_over_N_Eroll,E_over_Nmu_Ebr,phi_ini,q,"
      "q_fitted,M_r,M_G,sigma_G,phi_ratio,ejected_mass,largest_fraction,unsettled_share";
  // The quantities beyond the seed's, from the registry, after the older columns.
  for (const auto& q : recipe::kQuantities)
    if (q.id > recipe::Quantity::largest_fraction) s += "," + std::string(q.name);
  s += "\n";
  auto row = [&](const analysis::Point& p) {
    const auto& f = p.fit;
    const double unsettled = f.collisions ? static_cast<double>(p.unsettled) / static_cast<double>(f.collisions) : 0.0;
    s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", p.class_name, p.phi_axis, p.mass_ratio,
                     p.velocity, p.b_frac < 0 ? std::string("avg") : fmt::format("{}", p.b_frac), f.collisions,
                     f.e_over_n_ebr, f.e_over_n_eroll, f.e_over_nmu_ebr, f.phi_ini, f.q, f.q_fitted ? 1 : 0, f.M_r,
                     f.M_G, f.sigma_G, f.phi_ratio, f.ejected_mass, f.largest_fraction, unsettled);
    for (const auto& q : recipe::kQuantities)
      if (q.id > recipe::Quantity::largest_fraction) s += fmt::format(",{}", analysis::fit_value(f, q.id));
    s += "\n";
  };
  for (const auto& p : a.averaged) row(p);
  for (const auto& p : a.per_b) row(p);
  return s;
}

std::string text_summary(const analysis::Analysis& a) {
  std::string s = fmt::format("{} collisions, {} b-averaged points{}\n", a.records, a.averaged.size(),
                              a.duplicates ? fmt::format(" ({} duplicate lines ignored)", a.duplicates) : "");
  s += fmt::format("{:<14} {:>6} {:>7} {:>9} {:>10} {:>6} {:>9} {:>7} {:>7} {:>7} {:>8} {:>7} {:>9}\n", "class", "phi", "m1/m2",
                   "v[cm/s]", "E/(NEbr)", "q", "M_r", "M_G", "sig_G", "phi/phi0", "ejected", "largest", "unsettled");
  for (const auto& p : a.averaged) {
    const auto& f = p.fit;
    s += fmt::format("{:<14} {:>6} {:>7} {:>9} {:>10} {:>6} {:>9} {:>7} {:>7} {:>7} {:>8} {:>7} {:>9}{}\n", p.class_name,
                     fmt_num(p.phi_axis), fmt_num(p.mass_ratio), fmt_num(p.velocity), fmt_num(f.e_over_n_ebr),
                     f.q_fitted ? fmt::format("{:.2f}", f.q) : std::string("0*"), fmt_num(f.M_r), fmt_num(f.M_G),
                     fmt_num(f.sigma_G), fmt_num(f.phi_ratio), fmt_num(f.ejected_mass), fmt_num(f.largest_fraction),
                     fmt::format("{}/{}", p.unsettled, f.collisions), p.orientations_min != p.orientations_max ? "  (uneven orientations)" : "");
  }
  std::size_t misses = 0;
  for (const auto& p : a.averaged) misses += p.misses;
  std::size_t unsettled = 0;
  for (const auto& p : a.averaged) unsettled += p.unsettled;
  s += "q = 0* : too few small fragments to fit a slope (the seed's convention)\n";
  s += fmt::format("settled: {} of {} collisions ({:.0f}%); an unsettled one stopped at a time limit\n", a.records - unsettled,
                   a.records, a.records ? 100.0 * static_cast<double>(a.records - unsettled) / static_cast<double>(a.records) : 100.0);
  if (misses) s += fmt::format("{} collisions missed (classification \"miss\"); see --exclude-misses\n", misses);
  return s;
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error(fmt::format("-o: cannot write '{}'", path));
  f << text;
}

std::string find_plot_script() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> candidates = {"scripts/plot_study.py"};
  if (!ec) {
    candidates.push_back(exe.parent_path() / ".." / "scripts" / "plot_study.py");
    candidates.push_back(exe.parent_path() / "scripts" / "plot_study.py");
  }
  for (const auto& c : candidates)
    if (fs::exists(c)) return c.lexically_normal().string();
  return {};
}

void run(const AnalyseArgs& a) {
  if (a.inputs.empty()) throw Error("sand analyse RESULTS.jsonl: give at least one results file");
  analysis::FitOptions o;
  o.bins_per_decade = a.bins_per_decade;
  o.min_bins = a.min_bins;
  o.q_min_M_r = a.q_min_M_r;
  o.split = a.split;
  o.misses = analysis::parse_misses(a.misses);
  if (a.exclude_misses) o.misses = analysis::FitOptions::Misses::exclude;
  o.phi_of_hits_only = !a.phi_with_misses;
  o.model = a.model;
  o.allow_mixed_versions = a.allow_mixed_versions;
  o.bootstrap = a.bootstrap;
  o.interval_level = a.interval_level;
  o.bootstrap_seed = a.bootstrap_seed;
  o.slope_fit = analysis::parse_slope_fit(a.slope_fit);
  o.b_scheme = analysis::parse_b_weights(a.b_scheme);
  std::string study_name;
  const std::vector<nlohmann::json> records = study::read_results(a.inputs, &study_name);
  const analysis::Analysis an = analysis::analyse(records, o);

  nlohmann::json j = analysis::analysis_json(an, o, a.inputs, study_name, program_info());

  // -o DIR first: `--hdf5 DIR/x.h5` is the usual way to put the file beside the tables.
  if (!a.out_dir.empty()) fs::create_directories(a.out_dir);
  if (!a.hdf5.empty()) {
    const fs::path parent = fs::path(a.hdf5).parent_path();
    if (!parent.empty() && !fs::is_directory(parent))
      throw Error(fmt::format("--hdf5 '{}': folder '{}' does not exist", a.hdf5, parent.string()));
    analysis::write_analysis_hdf5(a.hdf5, j, an);
  }

  std::string comparison;
  std::string ref = a.compare;
  if (!a.out_dir.empty()) {
    const nlohmann::json prov = analysis::table_provenance(j);
    const auto tables = analysis::write_tables(an, a.out_dir + "/tables", prov);
    j["tables"] = tables;
    if (!ref.empty()) {
      nlohmann::json cells;
      comparison = analysis::compare_tables(a.out_dir + "/tables", ref, cells);
      j["comparison"] = cells;
      // The statistic that can tell agreement from noise first (analysis/comparison.hpp).
      nlohmann::json fair_cells;
      const auto fair = analysis::fair_comparison(a.out_dir + "/tables", ref, fair_cells);
      nlohmann::json fair_json = {{"cells", fair_cells}, {"summaries", nlohmann::json::array()}};
      for (const auto& f : fair)
        fair_json["summaries"].push_back({{"table", f.table}, {"range", f.range}, {"cells", f.cells}, {"trivial", f.trivial},
                                          {"without_sand", f.without_sand}, {"chi2_per_cell", f.chi2_per_cell},
                                          {"share_within_2", f.share_within_2}, {"bias", f.bias}, {"bias_se", f.bias_se},
                                          {"rms", f.rms}, {"s_seed", f.s_seed}, {"s_sand_median", f.s_sand_median},
                                          {"in_log10", f.in_log}});
      j["comparison_fair"] = fair_json;
      if (!fair.empty())
        comparison = "\n## z = (sand - seed) / sqrt(s_sand^2 + s_seed^2), per table and energy range\n\n"
                     "s_sand: half the 68 % bootstrap interval, at least sand's roughness along energy; s_seed: the "
                     "seed table's roughness along energy; M_r and the ejected mass in log10 (floors 1e-3 and 0.1); "
                     "cells where both are 0 by convention left out (docs/reproduction.md).\n\n" +
                     analysis::fair_comparison_markdown(fair) + comparison;
      write_file(a.out_dir + "/comparison.md",
                 "# sand tables vs the seed's, cell by cell\n\nreference: " + ref + "\n" + comparison);
    }
    write_file(a.out_dir + "/analysis.json", j.dump(1) + "\n");
    write_file(a.out_dir + "/points.csv", csv_text(an));
    std::fprintf(stderr, "sand analyse: wrote %s/analysis.json, points.csv and %zu tables in %s/tables\n",
                 a.out_dir.c_str(), tables.size(), a.out_dir.c_str());
  } else if (!ref.empty()) {
    throw Error("--compare needs -o DIR (the tables are written there first)");
  }
  if (a.json)
    std::printf("%s\n", j.dump(1).c_str());
  else if (a.csv)
    std::printf("%s", csv_text(an).c_str());
  else
    std::printf("%s", text_summary(an).c_str());
  if (!comparison.empty() && !a.json && !a.csv) std::printf("\n# Comparison with %s\n%s", ref.c_str(), comparison.c_str());
  if (a.plots) {
    if (a.out_dir.empty()) throw Error("--plots needs -o DIR");
    const std::string script = find_plot_script();
    if (script.empty()) throw Error("--plots: scripts/plot_study.py not found (run from the source tree)");
    // Run without a shell (posix_spawn with an argument vector), so that no character of a path
    // (a quote, a space, a $) can change the command.
    const std::vector<std::string> args = {"/usr/bin/python3", script, a.out_dir + "/analysis.json", a.out_dir + "/plots"};
    // The summary above is in stdout's buffer (a pipe is not line-buffered): out before the script's lines.
    std::fflush(stdout);
    std::vector<char*> argv;
    for (const auto& s : args) argv.push_back(const_cast<char*>(s.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
      throw Error("--plots: cannot start /usr/bin/python3 (install python3-matplotlib: scripts/install-deps)");
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
      if (errno != EINTR) throw Error("--plots: lost the plotting process");
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      throw Error(fmt::format("--plots: the plotting script failed: /usr/bin/python3 {} {}/analysis.json {}/plots", script,
                              a.out_dir, a.out_dir));
  }
}

}  // namespace

void register_analyse(CLI::App& app) {
  auto a = std::make_shared<AnalyseArgs>();
  auto* cmd = app.add_subcommand("analyse",
                                 "impact-parameter averages, fragment mass distributions, the seed's fits and recipe "
                                 "tables from sweep results");
  cmd->alias("analyze");
  cmd->add_option("results", a->inputs, "results files (JSON lines; several are merged without duplicates)")->required();
  cmd->add_flag("--json", a->json, "print the analysis as JSON");
  cmd->add_flag("--csv", a->csv, "print one CSV row per point (b-averaged, then per b)");
  cmd->add_option("-o,--output", a->out_dir, "write analysis.json, points.csv and recipe tables (DIR/tables) here");
  cmd->add_option("--hdf5", a->hdf5, "also write the points, per-b points, F(m) and recipe tables to this HDF5 file");
  cmd->add_option("--compare", a->compare, "compare the written tables cell by cell with the tables in this directory (e.g. data/recipe)");
  cmd->add_flag("--plots", a->plots, "make the plots (matplotlib, /usr/bin/python3 scripts/plot_study.py) in DIR/plots");
  cmd->add_option("--bins-per-decade", a->bins_per_decade, "logarithmic mass bins per decade for F(m)")->transform(integer_in(analysis::limits::bins_per_decade));
  cmd->add_option("--min-bins", a->min_bins, "with --q-min-mr 0: occupied small-fragment bins needed to fit q (else q = 0)")->transform(integer_in(analysis::limits::min_bins));
  cmd->add_option("--q-min-mr", a->q_min_M_r,
                  "q is fitted where M_r >= this (default 0.013, the seed's tables), else q = 0; 0: gate by --min-bins")
      ->check(real_in(analysis::limits::q_min_M_r));
  cmd->add_option("--split", a->split, "power-law component: fragments up to this fraction of the total mass")->check(real_in(analysis::limits::split));
  cmd->add_option("--b-weights", a->b_scheme, "impact-parameter weights: midpoint (rings between samples) or trapezoid");
  cmd->add_option("--model", a->model, "analyse only the records of this contact model (needed when the results hold several)");
  cmd->add_flag("--allow-mixed-versions", a->allow_mixed_versions,
                "accept records written by different program versions (refused by default)");
  cmd->add_option("--slope-fit", a->slope_fit,
                  "how q is fitted: bins (least squares of ln F over the occupied log bins, default) or likelihood (counts per monomer count)");
  cmd->add_option("--bootstrap", a->bootstrap,
                  "bootstrap replicates per point for the intervals (orientations redrawn at each b; 0 = none)")
      ->transform(integer_in(analysis::limits::bootstrap));
  cmd->add_option("--interval", a->interval_level, "central share of the replicates each interval holds")
      ->check(real_in(analysis::limits::interval_level));
  cmd->add_option("--bootstrap-seed", a->bootstrap_seed, "seed of the bootstrap draws")->transform(integer_in(analysis::limits::bootstrap_seed));
  cmd->add_option("--misses", a->misses,
                  "collisions that missed: include (default: two unchanged aggregates), exclude (dropped, the "
                  "weights renormalised over the hits) or exclude-local (dropped where the mass ratio is < 0.1)");
  cmd->add_flag("--exclude-misses", a->exclude_misses, "the same as --misses exclude");
  cmd->add_flag("--phi-with-misses", a->phi_with_misses,
                "count missed collisions in phi_ratio (phi/phi_ini = 1); default: phi_ratio over the collisions that touched");
  cmd->callback([a] { run(*a); });
}

}  // namespace sand::cli
