// sand._sand, studies: sweep, analyse (and the recipe tables it writes), growth; the JSON of
// `sand analyse --json` and `sand growth --json`.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "convert.hpp"
#include "sand/collision/collision.hpp"
#include "sand/core/error.hpp"
#include "sand/core/provenance.hpp"
#include "sand/analysis/analysis.hpp"
#include "sand/analysis/growth.hpp"
#include "sand/analysis/hdf5_out.hpp"
#include "sand/analysis/tables.hpp"
#include "sand/study/results.hpp"
#include "sand/study/study.hpp"
#include "sand/study/sweep.hpp"

namespace py = pybind11;
using nlohmann::json;
using sand_py::to_py;

namespace {

// As `sand sweep STUDY -o OUT --jobs K` (src/sand/cli/cmd_sweep.cpp): jobs 0 = every core, the
// failed tasks in `errors`. The counts come back; the package raises when some failed.
py::dict sweep_py(const std::string& study_path, const std::string& out, int jobs, double fake, double interval,
                  const std::string& errors, bool tty) {
  if (jobs < 0) throw sand::Error(fmt::format("jobs: must be at least 1, got {}", jobs));
  const sand::study::Study st = sand::study::load_study(study_path);
  const std::vector<sand::study::Task> tasks = sand::study::expand(st);
  sand::study::SweepOptions o;
  o.jobs = jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o.tty = tty;
  o.progress_interval = interval;
  o.errors_path = errors;
  const sand::study::Runner runner = fake >= 0 ? sand::study::fake_runner(fake)
                                               : sand::study::Runner([](const sand::collision::CollisionSpec& spec) {
                                                   return sand::collision::collide(spec);
                                                 });
  sand::study::SweepStats s;
  std::size_t truncated = 0;
  {
    py::gil_scoped_release release;
    sand::study::ResultsFile results(out);
    truncated = results.truncated_bytes();
    if (truncated)
      std::fprintf(stderr, "sand.sweep: %s: cut a torn last line (%zu bytes) left by an interrupted sweep\n",
                   out.c_str(), truncated);
    s = sand::study::run_sweep(st, tasks, runner, results, o);
  }
  py::dict d;
  d["total"] = s.total;
  d["skipped"] = s.skipped;
  d["done"] = s.done;
  d["failed"] = s.failed;
  d["seconds"] = s.seconds;
  d["jobs"] = o.jobs;
  d["results"] = out;
  d["errors"] = errors;
  d["truncated_bytes"] = truncated;
  return d;
}

// The same JSON as `sand analyse --json` (src/sand/cli/cmd_analyse.cpp); with `tables`, the recipe
// tables `sand analyse -o OUT` writes into OUT/tables are written there (listed under "tables").
py::dict analyse_py(const std::vector<std::string>& inputs, const std::string& model, int bins_per_decade, int min_bins,
                    double split, const std::string& b_weights, const std::string& misses, const std::string& slope_fit,
                    bool allow_mixed_versions, const std::string& hdf5, int bootstrap, double interval_level,
                    std::uint64_t bootstrap_seed, bool phi_with_misses, double q_min_M_r, const std::string& tables) {
  sand::analysis::FitOptions o;
  o.bins_per_decade = bins_per_decade;
  o.min_bins = min_bins;
  o.q_min_M_r = q_min_M_r;
  o.split = split;
  o.misses = sand::analysis::parse_misses(misses, "misses");
  o.model = model;
  o.allow_mixed_versions = allow_mixed_versions;
  o.bootstrap = bootstrap;
  o.interval_level = interval_level;
  o.bootstrap_seed = bootstrap_seed;
  o.phi_of_hits_only = !phi_with_misses;
  o.slope_fit = sand::analysis::parse_slope_fit(slope_fit, "slope_fit");
  o.b_scheme = sand::analysis::parse_b_weights(b_weights, "b_weights");
  sand::analysis::check_fit_options(o);  // the ranges, before any file is read (the library's, as the CLI's)
  json j;
  {
    py::gil_scoped_release release;
    std::string study_name;
    const std::vector<json> records = sand::study::read_results(inputs, &study_name);
    const sand::analysis::Analysis an = sand::analysis::analyse(records, o);
    j = sand::analysis::analysis_json(an, o, inputs, study_name, sand::program_info());
    if (!hdf5.empty()) sand::analysis::write_analysis_hdf5(hdf5, j, an);
    if (!tables.empty()) {
      std::filesystem::create_directories(tables);
      j["tables"] = sand::analysis::write_tables(an, tables, sand::analysis::table_provenance(j));
    }
  }
  return to_py(j).cast<py::dict>();
}

// The same JSON as `sand growth --json` (src/sand/cli/cmd_growth.cpp).
py::dict growth_py(const std::vector<std::string>& inputs, const std::string& model, const std::string& b_weights, int bootstrap,
                   double interval_level, std::uint64_t bootstrap_seed, bool allow_mixed_versions) {
  sand::analysis::GrowthOptions o;
  o.model = model;
  o.b_scheme = sand::analysis::parse_b_weights(b_weights, "b_weights");
  o.bootstrap = bootstrap;
  o.interval_level = interval_level;
  o.bootstrap_seed = bootstrap_seed;
  o.allow_mixed_versions = allow_mixed_versions;
  sand::analysis::check_growth_options(o);
  json j;
  {
    py::gil_scoped_release release;
    const std::vector<json> records = sand::study::read_results(inputs);
    std::size_t duplicates = 0;
    j = sand::analysis::growth_json(sand::analysis::growth_curves(sand::analysis::unique_collisions(records, &duplicates), o), o);
    j["program"] = sand::program_info();
    j["inputs"] = {{"results", inputs}, {"duplicates", duplicates}};
  }
  return to_py(j).cast<py::dict>();
}

}  // namespace

void bind_study(py::module_& m) {
  m.def("sweep", &sweep_py, py::arg("study"), py::arg("out"), py::arg("jobs"), py::arg("fake"), py::arg("interval"),
        py::arg("errors"), py::arg("tty"), "run (or resume) a study; the counts (total, skipped, done, failed, ...)");
  m.def("analyse", &analyse_py, py::arg("results"), py::arg("model"), py::arg("bins_per_decade"), py::arg("min_bins"),
        py::arg("split"), py::arg("b_weights"), py::arg("misses"), py::arg("slope_fit"),
        py::arg("allow_mixed_versions"), py::arg("hdf5"), py::arg("bootstrap"), py::arg("interval"),
        py::arg("bootstrap_seed"), py::arg("phi_with_misses"), py::arg("q_min_M_r"), py::arg("tables"),
        "the JSON of `sand analyse --json`; writes the recipe tables into `tables` if given");
  m.def("growth", &growth_py, py::arg("results"), py::arg("model"), py::arg("b_weights"), py::arg("bootstrap"),
        py::arg("interval"), py::arg("bootstrap_seed"), py::arg("allow_mixed_versions"),
        "the JSON of `sand growth --json`");
  m.def("have_hdf5", &sand::analysis::have_hdf5, "whether this build writes HDF5 (analyse(..., hdf5=FILE))");
}
