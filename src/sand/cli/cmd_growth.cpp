// sand growth RESULTS.jsonl [MORE.jsonl ...] [--json] [-o DIR] [--bootstrap N]
// The growth efficiency f_gro(v), b-averaged, and the growth threshold per class and contact
// model, with bootstrap intervals (src/sand/analysis/growth.hpp; docs/ice.md).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "sand/analysis/growth.hpp"
#include "sand/cli/checks.hpp"
#include "sand/cli/commands.hpp"
#include "sand/core/error.hpp"
#include "sand/core/provenance.hpp"
#include "sand/study/results.hpp"

namespace sand::cli {
namespace {

namespace fs = std::filesystem;

struct GrowthArgs {
  std::vector<std::string> inputs;
  bool json = false;
  std::string out_dir, b_scheme = "midpoint", model;
  bool allow_mixed_versions = false;
  int bootstrap = 1000;
  double interval_level = 0.68;
  std::uint64_t bootstrap_seed = 2009;
};

std::string num(double x, const char* f = "{:.3g}") { return std::isfinite(x) ? fmt::format(fmt::runtime(f), x) : std::string("-"); }

std::string threshold_text(const analysis::GrowthCurve& g) {
  const double c = 0.01;  // cm/s -> m/s
  if (g.threshold.below) return fmt::format("below {} m/s (f_gro <= 0 at the first velocity)", num(g.threshold.v * c));
  if (g.threshold.above) return fmt::format("above {} m/s (f_gro > 0 at every velocity)", num(g.points.back().velocity * c));
  std::string s = fmt::format("{} m/s", num(g.threshold.v * c));
  if (g.replicates > 0) {
    s += fmt::format(" [{}, {}]", num(g.threshold_lo * c), num(g.threshold_hi * c));
    if (g.share_below > 0 || g.share_above > 0)
      s += fmt::format(" ({:.0f}% of replicates below the grid, {:.0f}% above)", 100 * g.share_below, 100 * g.share_above);
  }
  return s;
}

std::string text(const std::vector<analysis::GrowthCurve>& curves, const analysis::GrowthOptions& o) {
  std::string s;
  for (const auto& g : curves) {
    s += fmt::format("{} | model {} | {} | m_p/m_t = {:g} ({:g} onto {:g} monomers), {} realisations\n", g.class_name, g.model,
                     g.material, g.mass_ratio, g.n_projectile, g.n_target, g.realisations);
    s += fmt::format("  {:>9} {:>10} {:>8} {:>17} {:>6} {:>6} {:>9}\n", "v[m/s]", "E/(NEbr)", "f_gro",
                     o.bootstrap > 0 ? fmt::format("{:.0f}% interval", 100 * o.interval_level) : std::string("interval"), "runs",
                     "misses", "unsettled");
    for (const auto& p : g.points)
      s += fmt::format("  {:>9} {:>10} {:>8} {:>17} {:>6} {:>6} {:>9}\n", num(p.velocity / 100, "{:.4g}"), num(p.e_over_n_ebr),
                       num(p.f_gro, "{:.3f}"), fmt::format("[{}, {}]", num(p.lo, "{:.3f}"), num(p.hi, "{:.3f}")), p.collisions,
                       p.misses, p.unsettled);
    if (!g.dropped_velocities.empty()) {
      std::string dv;
      for (double v : g.dropped_velocities) dv += (dv.empty() ? "" : ", ") + num(v / 100, "{:.4g}");
      s += fmt::format("  left out (not yet run at every b): {} m/s\n", dv);
    }
    s += "  growth threshold: " + threshold_text(g) + "\n";
  }
  return s;
}

void run(const GrowthArgs& a) {
  analysis::GrowthOptions o;
  o.b_scheme = analysis::parse_b_weights(a.b_scheme);
  o.bootstrap = a.bootstrap;
  o.interval_level = a.interval_level;
  o.bootstrap_seed = a.bootstrap_seed;
  o.model = a.model;
  o.allow_mixed_versions = a.allow_mixed_versions;
  const std::vector<nlohmann::json> records = study::read_results(a.inputs);
  std::size_t duplicates = 0;
  const auto curves = analysis::growth_curves(analysis::unique_collisions(records, &duplicates), o);
  nlohmann::json j = analysis::growth_json(curves, o);
  j["program"] = program_info();
  j["inputs"] = {{"results", a.inputs}, {"duplicates", duplicates}};
  const std::string summary = text(curves, o);
  if (!a.out_dir.empty()) {
    fs::create_directories(a.out_dir);
    const std::string path = (fs::path(a.out_dir) / "growth.json").string();
    std::ofstream f(path);
    if (!(f << j.dump(1) << '\n')) throw Error(fmt::format("writing '{}' failed", path));
    const std::string tpath = (fs::path(a.out_dir) / "growth.txt").string();
    std::ofstream t(tpath);
    if (!(t << summary)) throw Error(fmt::format("writing '{}' failed", tpath));
  }
  if (a.json)
    fmt::print("{}\n", j.dump(1));
  else
    fmt::print("{}", summary);
}

}  // namespace

void register_growth(CLI::App& app) {
  auto a = std::make_shared<GrowthArgs>();
  auto* cmd = app.add_subcommand("growth",
                                 "growth efficiency f_gro = (M_largest - M_target) / M_projectile against velocity, "
                                 "b-averaged, and the growth threshold, per class and contact model, from sweep results");
  cmd->add_option("results", a->inputs, "results files (JSON lines; several are merged without duplicates)")->required();
  cmd->add_flag("--json", a->json, "print the curves as JSON");
  cmd->add_option("-o,--output", a->out_dir, "write growth.json and growth.txt here");
  cmd->add_option("--model", a->model, "only the records of this contact model (default: every model, a curve set each)");
  cmd->add_option("--b-weights", a->b_scheme, "impact-parameter weights: midpoint (rings between samples) or trapezoid");
  cmd->add_flag("--allow-mixed-versions", a->allow_mixed_versions,
                "accept records written by different program versions (refused by default)");
  cmd->add_option("--bootstrap", a->bootstrap,
                  "whole-curve bootstrap replicates (realisations and orientations redrawn; 0 = no intervals)")
      ->transform(integer_in(analysis::limits::bootstrap));
  cmd->add_option("--interval", a->interval_level, "central share of the replicates each interval holds")->check(real_in(analysis::limits::interval_level));
  cmd->add_option("--bootstrap-seed", a->bootstrap_seed, "seed of the bootstrap draws")->transform(integer_in(analysis::limits::bootstrap_seed));
  cmd->callback([a] { run(*a); });
}

}  // namespace sand::cli
