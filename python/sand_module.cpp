// Python module sand._sand: the pipeline (materials, contact models, aggregates, collisions,
// studies, analysis) on numpy arrays. The package python/sand/ wraps it; users import `sand`.
// Every sand::Error becomes sand.Error (a ValueError); bad arrays raise ValueError naming the
// argument. Units are cgs (cm, g, s, erg, cm/s) throughout.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Python.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "sand/aggregate/aggregate.hpp"
#include "sand/aggregate/generate.hpp"
#include "sand/aggregate/structure.hpp"
#include "sand/analysis/analysis.hpp"
#include "sand/analysis/growth.hpp"
#include "sand/analysis/hdf5_out.hpp"
#include "sand/analysis/study_names.hpp"  // sand::study:: names for the analysis (transitional)
#include "sand/collision/collision.hpp"
#include "sand/collision/source_spec.hpp"
#include "sand/core/error.hpp"
#include "sand/core/material.hpp"
#include "sand/core/provenance.hpp"
#include "sand/core/units.hpp"
#include "sand/physics/contact_model.hpp"
#include "sand/physics/engine_options.hpp"
#include "sand/study/results.hpp"
#include "sand/study/study.hpp"
#include "sand/study/sweep.hpp"

namespace py = pybind11;
using nlohmann::json;

namespace {

using darray = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::object to_py(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return py::none();
    case json::value_t::boolean: return py::bool_(j.get<bool>());
    case json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case json::value_t::number_float: return py::float_(j.get<double>());
    case json::value_t::string: return py::str(j.get<std::string>());
    case json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(to_py(e));
      return py::object(std::move(l));
    }
    case json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = to_py(v);
      return py::object(std::move(d));
    }
    default: return py::none();
  }
}

json from_py(const py::handle& obj) {
  if (obj.is_none()) return json::object();
  const std::string text = py::str(py::module_::import("json").attr("dumps")(obj, py::arg("default") = py::module_::import("builtins").attr("str")));
  return json::parse(text);
}

std::vector<sand::Vec3> positions_from(const darray& a, const std::string& what) {
  if (a.ndim() != 2 || a.shape(1) != 3) {
    std::string shape;
    for (py::ssize_t k = 0; k < a.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(a.shape(k));
    throw py::value_error(fmt::format("{}: positions must be an (N, 3) array of monomer centres [cm], got shape ({})",
                                      what, shape));
  }
  if (a.shape(0) == 0) throw py::value_error(what + ": the aggregate has no monomers (shape (0, 3))");
  std::vector<sand::Vec3> x(static_cast<std::size_t>(a.shape(0)));
  const double* d = a.data();
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(d[3 * i + c]))
        throw py::value_error(fmt::format("{}: position [{}, {}] is not finite ({})", what, i, c, d[3 * i + c]));
    x[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
  }
  return x;
}

void check_radius(double r, const std::string& what) {
  if (!std::isfinite(r) || r <= 0) throw py::value_error(fmt::format("{}: monomer radius must be positive and finite, got {} cm", what, r));
}

py::array_t<double> array_of(const std::vector<sand::Vec3>& x) {
  py::array_t<double> out({static_cast<py::ssize_t>(x.size()), py::ssize_t{3}});
  auto m = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < x.size(); ++i) {
    m(i, 0) = x[i].x;
    m(i, 1) = x[i].y;
    m(i, 2) = x[i].z;
  }
  return out;
}

py::tuple aggregate_tuple(const sand::aggregate::Aggregate& a) {
  return py::make_tuple(array_of(a.positions), a.monomer_radius, to_py(a.info));
}

sand::aggregate::Aggregate aggregate_of(const darray& positions, double radius, const py::object& info,
                                        const std::string& what) {
  sand::aggregate::Aggregate a;
  a.positions = positions_from(positions, what);
  check_radius(radius, what);
  a.monomer_radius = radius;
  a.info = from_py(info);
  if (!a.info.is_object()) a.info = json::object();
  return a;
}

sand::units::Dimension dimension_of(const std::string& d) {
  using D = sand::units::Dimension;
  if (d == "dimensionless") return D::dimensionless;
  if (d == "length") return D::length;
  if (d == "velocity") return D::velocity;
  if (d == "mass") return D::mass;
  if (d == "time") return D::time;
  if (d == "energy") return D::energy;
  if (d == "pressure") return D::pressure;
  if (d == "surface_energy") return D::surface_energy;
  if (d == "density") return D::density;
  throw py::value_error("dimension: unknown dimension '" + d + "'");
}

// Every derived constant under its name and its legacy key (core's table, as `sand material
// --json` and the records name them).
py::dict derived_dict(const sand::Material& m) {
  m.validate();
  return to_py(sand::derived_json(sand::derive(m))).cast<py::dict>();
}

/// "description [unit]" of a table row, for the docstrings.
std::string with_unit(std::string_view description, std::string_view unit) {
  return unit.empty() ? std::string(description) : fmt::format("{} [{}]", description, unit);
}

py::dict measure_py(const darray& positions, double radius, std::size_t orientations, const std::string& area,
                    double pixel_size, std::uint64_t seed) {
  sand::aggregate::Aggregate a = aggregate_of(positions, radius, py::none(), "positions");
  // orientations, area and pixel_size are checked by the library (aggregate::measure), in messages
  // that name them as this function does.
  sand::aggregate::MeasureOptions mo;
  mo.orientations = orientations;
  mo.area_method = area;
  mo.pixel_size = pixel_size;
  mo.seed = seed;
  sand::aggregate::Structure s;
  {
    py::gil_scoped_release release;
    s = sand::aggregate::measure(a, mo);
  }
  py::dict d;
  d["N"] = s.n;
  d["phi_sigma"] = s.phi_sigma;
  d["R_sigma"] = s.r_sigma;
  d["R_out"] = s.r_out;
  d["R_g"] = s.r_g;
  d["coordination"] = s.coordination;
  d["sigma"] = s.sigma;
  d["sigma_spread"] = s.sigma_spread;
  d["contacts"] = s.contacts;
  d["components"] = s.components;
  d["monomer_radius"] = radius;
  d["area_method"] = s.area_method;
  d["orientations"] = s.orientations;
  d["pixel_size"] = s.pixel_size;
  d["units"] = "cgs: lengths cm (R_sigma, R_out, R_g, monomer_radius, pixel_size), areas cm^2 (sigma, sigma_spread)";
  return d;
}

sand::collision::AggregateSource source_of(const py::object& obj, const std::string& what) {
  if (py::isinstance<py::str>(obj)) return sand::collision::parse_source(obj.cast<std::string>());
  const py::tuple t = obj.cast<py::tuple>();
  if (t.size() != 3) throw py::value_error(what + ": expected (positions, radius, info)");
  sand::collision::AggregateSource s;
  s.monomers = aggregate_of(darray::ensure(t[0]), t[1].cast<double>(), t[2], what);
  // The same checks as a file read (overlapping or duplicate monomers), with the same messages.
  (void)sand::aggregate::parse_xyz(sand::aggregate::format_xyz(*s.monomers), what);
  return s;
}

py::dict collide_py(const py::object& a, const py::object& b, double v, double b_frac, std::uint64_t seed,
                    const sand::Material& material, const std::string& model, int threads, double dt,
                    double dt_fraction, double tvis, double max_time, double max_wall, const std::string& frames,
                    std::size_t frame_every, const std::string& pictures, const py::object& progress, bool arrays) {
  sand::collision::CollisionSpec spec;
  spec.projectile = source_of(a, "a");
  spec.target = source_of(b, "b");
  spec.velocity = v;
  spec.b_frac = b_frac;
  spec.seed = seed;
  spec.material = material;
  // The engine's ranges from its option table (physics/engine_options.hpp), named as the arguments.
  using sand::physics::engine_option;
  sand::physics::set_number(spec.engine, engine_option("threads"), threads, "threads");
  sand::physics::set_number(spec.engine, engine_option("dt"), dt, "dt");
  sand::physics::set_number(spec.engine, engine_option("dt_fraction"), dt_fraction, "dt_fraction");
  sand::physics::set_number(spec.engine, engine_option("viscoelastic_tvis"), tvis, "tvis");
  spec.engine.model = sand::physics::resolve_contact_model(model, spec.material, "model");
  spec.max_sim_time = max_time;
  spec.max_wall_seconds = max_wall;
  spec.frames_file = frames;
  spec.frame_every = frame_every;
  spec.pictures_prefix = pictures;

  std::vector<sand::Vec3> x0, x1, v1;
  std::vector<int> frag;
  sand::collision::CollideHooks hooks;
  // Called between blocks of steps on this thread: Ctrl-C stops the run, and the user's callback
  // sees the progress (and may stop it by returning False).
  hooks.progress = [&progress](double t, double t_max) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (progress.is_none()) return true;
    const py::object r = progress(t, t_max);
    return r.is_none() || r.cast<bool>();
  };
  if (arrays) {
    hooks.initial_positions = &x0;
    hooks.final_positions = &x1;
    hooks.final_velocities = &v1;
    hooks.fragment_of = &frag;
  }
  json record;
  {
    py::gil_scoped_release release;
    record = sand::collision::collide(spec, hooks);
  }
  py::dict out = to_py(record).cast<py::dict>();
  if (arrays) {
    out["initial_positions"] = array_of(x0);
    out["positions"] = array_of(x1);
    out["velocities"] = array_of(v1);
    py::array_t<std::int64_t> f(static_cast<py::ssize_t>(frag.size()));
    auto m = f.mutable_unchecked<1>();
    for (std::size_t i = 0; i < frag.size(); ++i) m(i) = frag[i];
    out["fragment"] = f;
    py::array_t<std::int64_t> origin(static_cast<py::ssize_t>(frag.size()));
    auto o = origin.mutable_unchecked<1>();
    const std::size_t n1 = record["N1"].get<std::size_t>();
    for (std::size_t i = 0; i < frag.size(); ++i) o(i) = i < n1 ? 0 : 1;
    out["origin"] = origin;
  }
  return out;
}

py::dict sweep_py(const std::string& study_path, const std::string& out, int jobs, double fake, double interval,
                  const std::string& errors) {
  if (jobs < 1) throw py::value_error(fmt::format("jobs must be at least 1, got {}", jobs));
  const sand::study::Study st = sand::study::load_study(study_path);
  const std::vector<sand::study::Task> tasks = sand::study::expand(st);
  sand::study::SweepOptions o;
  o.jobs = jobs;
  o.progress_interval = interval;
  o.errors_path = errors;
  const sand::study::Runner runner = fake >= 0 ? sand::study::fake_runner(fake)
                                               : sand::study::Runner([](const sand::collision::CollisionSpec& spec) {
                                                   return sand::collision::collide(spec);
                                                 });
  sand::study::SweepStats s;
  {
    py::gil_scoped_release release;
    sand::study::ResultsFile results(out);
    s = sand::study::run_sweep(st, tasks, runner, results, o);
  }
  py::dict d;
  d["total"] = s.total;
  d["skipped"] = s.skipped;
  d["done"] = s.done;
  d["failed"] = s.failed;
  d["seconds"] = s.seconds;
  d["results"] = out;
  return d;
}

// The same JSON as `sand analyse --json` (src/sand/cli/cmd_analyse.cpp).
py::dict analyse_py(const std::vector<std::string>& inputs, const std::string& model, int bins_per_decade, int min_bins,
                    double split, const std::string& b_weights, const std::string& misses, const std::string& slope_fit,
                    bool allow_mixed_versions, const std::string& hdf5, int bootstrap, double interval_level,
                    std::uint64_t bootstrap_seed, bool phi_with_misses, double q_min_M_r) {
  if (inputs.empty()) throw py::value_error("results: give at least one results file");
  if (!(q_min_M_r >= 0 && q_min_M_r <= 1e6)) throw py::value_error(fmt::format("q_min_M_r must be in [0, 1e6], got {}", q_min_M_r));
  if (bins_per_decade < 1 || bins_per_decade > 100)
    throw py::value_error(fmt::format("bins_per_decade must be in [1, 100], got {}", bins_per_decade));
  if (min_bins < 2 || min_bins > 1000) throw py::value_error(fmt::format("min_bins must be in [2, 1000], got {}", min_bins));
  if (!(split >= 0 && split <= 1)) throw py::value_error(fmt::format("split must be in [0, 1], got {}", split));
  sand::study::FitOptions o;
  o.bins_per_decade = bins_per_decade;
  o.min_bins = min_bins;
  o.q_min_M_r = q_min_M_r;
  o.split = split;
  o.misses = sand::study::parse_misses(misses, "misses");
  o.model = model;
  o.allow_mixed_versions = allow_mixed_versions;
  if (bootstrap < 0 || bootstrap > 100000) throw py::value_error(fmt::format("bootstrap must be in [0, 100000], got {}", bootstrap));
  if (!(interval_level >= 0.01 && interval_level <= 0.999))
    throw py::value_error(fmt::format("interval must be in [0.01, 0.999], got {}", interval_level));
  o.bootstrap = bootstrap;
  o.interval_level = interval_level;
  o.bootstrap_seed = bootstrap_seed;
  o.phi_of_hits_only = !phi_with_misses;
  o.slope_fit = sand::study::parse_slope_fit(slope_fit, "slope_fit");
  o.b_scheme = sand::study::parse_b_weights(b_weights, "b_weights");
  json j;
  {
    py::gil_scoped_release release;
    std::vector<json> records;
    std::string study_name;
    for (const auto& in : inputs)
      for (auto& r : sand::study::read_results(in)) {
        if (study_name.empty() && r.contains("task")) study_name = r["task"].value("study", std::string());
        records.push_back(std::move(r));
      }
    if (records.empty()) throw sand::Error(fmt::format("'{}': no results yet", inputs.front()));
    const sand::study::Analysis an = sand::study::analyse(records, o);
    j = sand::study::analysis_json(an, o, inputs, study_name, sand::program_info());
    if (!hdf5.empty()) sand::study::write_analysis_hdf5(hdf5, j, an);
  }
  return to_py(j).cast<py::dict>();
}

// The same JSON as `sand growth --json` (src/sand/cli/cmd_growth.cpp).
py::dict growth_py(const std::vector<std::string>& inputs, const std::string& model, const std::string& b_weights, int bootstrap,
                   double interval_level, std::uint64_t bootstrap_seed, bool allow_mixed_versions) {
  if (inputs.empty()) throw py::value_error("results: give at least one results file");
  if (bootstrap < 0 || bootstrap > 100000) throw py::value_error(fmt::format("bootstrap must be in [0, 100000], got {}", bootstrap));
  if (!(interval_level >= 0.01 && interval_level <= 0.999))
    throw py::value_error(fmt::format("interval must be in [0.01, 0.999], got {}", interval_level));
  sand::study::GrowthOptions o;
  o.model = model;
  o.b_scheme = sand::study::parse_b_weights(b_weights, "b_weights");
  o.bootstrap = bootstrap;
  o.interval_level = interval_level;
  o.bootstrap_seed = bootstrap_seed;
  o.allow_mixed_versions = allow_mixed_versions;
  json j;
  {
    py::gil_scoped_release release;
    std::vector<json> records;
    for (const auto& in : inputs)
      for (auto& r : sand::study::read_results(in)) records.push_back(std::move(r));
    if (records.empty()) throw sand::Error(fmt::format("'{}': no results yet", inputs.front()));
    std::size_t duplicates = 0;
    j = sand::study::growth_json(sand::study::growth_curves(sand::study::unique_collisions(records, &duplicates), o), o);
    j["program"] = sand::program_info();
    j["inputs"] = {{"results", inputs}, {"duplicates", duplicates}};
  }
  return to_py(j).cast<py::dict>();
}

}  // namespace

PYBIND11_MODULE(_sand, m) {
  m.doc() = "sand's C++ core (the package `sand` wraps it; import sand).";
  static py::exception<sand::Error> error(m, "Error", PyExc_ValueError);
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const sand::Error& e) {
      error(e.what());
    }
  });

  m.def("program_info", [] { return to_py(sand::program_info()); }, "program name, version, git revision, build");
  m.def(
      "parse_quantity",
      [](const std::string& text, const std::string& dimension, const std::string& what) {
        return sand::units::parse(text, dimension_of(dimension), what);
      },
      py::arg("text"), py::arg("dimension"), py::arg("what") = "value",
      "a value with an optional unit ('1m/s', '0.6um') in cgs; dimension: length, velocity, mass, time, energy, "
      "pressure, surface_energy, density or dimensionless");

  // --- materials and contact models ------------------------------------------------------------
  auto mat = py::class_<sand::Material>(m, "Material", R"(A monomer material (cgs) and its derived contact constants.

Material() is the seed's quartz; Material.quartz(), Material.ice(), Material.by_name(name) and
Material.from_toml(path) give the presets and files (`sand material --file F`). The inputs are
read-write attributes; the derived constants (m0, a0, delta_c, F_c, E_roll, E_br, ...) are
read-only properties, and `derived` returns them all as a dict. validate() raises ValueError
naming the first invalid input.)");
  mat.def(py::init<>())
      .def_static("quartz", &sand::Material::quartz, "the seed's quartz (r0 = 0.6 um)")
      .def_static("ice", &sand::Material::ice, "water ice")
      .def_static("by_name", [](const std::string& n) { return sand::Material::by_name(n); }, py::arg("name"),
                  "'quartz' or 'ice'")
      .def_static("resolve", [](const std::string& spec) { return sand::Material::resolve(spec); }, py::arg("spec"),
                  "a preset name or a material TOML file, read as every command reads --material")
      .def_static(
          "presets",
          [] {
            std::vector<std::string> out;
            for (const auto p : sand::Material::preset_names()) out.emplace_back(p);
            return out;
          },
          "the preset names")
      .def_static("from_toml", &sand::Material::from_toml_file, py::arg("path"),
                  "a material TOML file (keys name, radius, density, surface_energy, youngs_modulus, "
                  "poisson_ratio, xi_crit [, first_contact_energy, model]; values may carry units)")
      .def_readwrite("name", &sand::Material::name)
      .def_readwrite("contact_model", &sand::Material::contact_model,
                     "the contact-model preset the material is meant for ('' = the default, pd09)")
      .def("validate", &sand::Material::validate, "raises ValueError naming the first invalid input")
      .def_property_readonly("derived", &derived_dict, "every derived constant as a dict (cgs)")
      .def("to_dict", [](const sand::Material& x) { return to_py(sand::material_json(x)); },
           "the material as recorded in every output (inputs and derived constants)")
      .def("__repr__", [](const sand::Material& x) {
        return fmt::format("sand.Material(name='{}', radius={:g} cm, density={:g} g/cm^3, surface_energy={:g} erg/cm^2, "
                           "youngs_modulus={:g} dyn/cm^2, poisson_ratio={:g}, xi_crit={:g} cm)",
                           x.name, x.radius, x.density, x.surface_energy, x.youngs_modulus, x.poisson_ratio, x.xi_crit);
      });
  // The inputs (read-write) and the derived constants (read-only) from core's two tables; a
  // derived constant whose name is an input's (first_contact_energy) is `NAME_resolved`.
  for (const auto& f : sand::material_fields())
    mat.def_readwrite(std::string(f.key).c_str(), f.member, with_unit(f.description, f.unit).c_str());
  for (const auto& f : sand::derived_fields()) {
    auto member = f.member;
    auto get = [member](const sand::Material& x) {
      x.validate();
      return sand::derive(x).*member;
    };
    const bool input = std::any_of(sand::material_fields().begin(), sand::material_fields().end(),
                                   [&](const sand::MaterialField& i) { return i.key == f.name; });
    const std::string doc = with_unit(f.description, f.unit);
    mat.def_property_readonly((std::string(f.name) + (input ? "_resolved" : "")).c_str(), get, doc.c_str());
    if (!f.legacy_key.empty())
      mat.def_property_readonly(std::string(f.legacy_key).c_str(), get, (doc + "; older name of " + std::string(f.name)).c_str());
  }

  m.def(
      "contact_models",
      [] {
        py::list l;
        for (const auto& info : sand::physics::contact_models()) {
          py::dict d;
          d["name"] = std::string(info.name);
          d["summary"] = std::string(info.summary);
          d["default"] = info.model == sand::physics::default_contact_model();
          l.append(d);
        }
        return l;
      },
      "the contact-model presets: a list of dicts (name, summary, default); 'pd09' names the default");
  m.def(
      "parse_contact_model",
      [](const std::string& n) { return std::string(sand::physics::name(sand::physics::parse_contact_model(n, "model"))); },
      py::arg("name"), "the canonical preset name for a name or the alias 'pd09'; ValueError for anything else");
  m.def(
      "model_energies",
      [](const std::string& n, const sand::Material& x) {
        x.validate();
        const auto e = sand::physics::model_energies(sand::physics::parse_contact_model(n, "model"), sand::derive(x));
        py::dict d;
        d["first_contact"] = e.first_contact;
        d["every_contact"] = e.every_contact;
        d["break_extra"] = e.break_extra;
        d["units"] = "erg";
        return d;
      },
      py::arg("model"), py::arg("material"), "the energies a preset charges for one material [erg]");

  // --- aggregates ------------------------------------------------------------------------------
  m.def("generator_methods", &sand::aggregate::generator_methods);
  m.def(
      "generate",
      [](const std::string& method, std::size_t n, std::uint64_t seed, double df, double kf, double radius,
         double target_phi, const std::string& rg) {
        check_radius(radius, "radius");
        sand::aggregate::GeneratorSpec g;
        g.method = method;
        g.n = n;
        g.seed = seed;
        g.df = df;
        g.kf = kf;
        g.monomer_radius = radius;
        g.target_phi = target_phi;
        g.rg_convention = rg;
        sand::aggregate::Aggregate a;
        {
          py::gil_scoped_release release;
          a = sand::aggregate::generate(g);
        }
        return aggregate_tuple(a);
      },
      py::arg("method"), py::arg("n"), py::arg("seed"), py::arg("df"), py::arg("kf"), py::arg("radius"),
      py::arg("target_phi"), py::arg("rg_convention"));
  m.def(
      "read_xyz", [](const std::string& path) { return aggregate_tuple(sand::aggregate::read_xyz(path)); },
      py::arg("path"));
  m.def(
      "write_xyz",
      [](const std::string& path, const darray& positions, double radius, const py::object& info) {
        sand::aggregate::write_xyz(path, aggregate_of(positions, radius, info, "positions"));
      },
      py::arg("path"), py::arg("positions"), py::arg("radius"), py::arg("info"));
  m.def("measure", &measure_py, py::arg("positions"), py::arg("radius"), py::arg("orientations"), py::arg("area"),
        py::arg("pixel_size"), py::arg("seed"));
  m.def(
      "touching_components",
      [](const darray& positions, double radius) {
        const auto a = aggregate_of(positions, radius, py::none(), "positions");
        return sand::aggregate::touching_components(a);
      },
      py::arg("positions"), py::arg("radius"));

  // --- collisions, studies ---------------------------------------------------------------------
  m.def("collide", &collide_py, py::arg("a"), py::arg("b"), py::arg("v"), py::arg("b_frac"), py::arg("seed"),
        py::arg("material"), py::arg("model"), py::arg("threads"), py::arg("dt"), py::arg("dt_fraction"),
        py::arg("tvis"), py::arg("max_time"), py::arg("max_wall"), py::arg("frames"), py::arg("frame_every"),
        py::arg("pictures"), py::arg("progress"), py::arg("arrays"));
  m.def("sweep", &sweep_py, py::arg("study"), py::arg("out"), py::arg("jobs"), py::arg("fake"), py::arg("interval"),
        py::arg("errors"));
  m.def("analyse", &analyse_py, py::arg("results"), py::arg("model"), py::arg("bins_per_decade"), py::arg("min_bins"),
        py::arg("split"), py::arg("b_weights"), py::arg("misses"), py::arg("slope_fit"),
        py::arg("allow_mixed_versions"), py::arg("hdf5"), py::arg("bootstrap"), py::arg("interval"),
        py::arg("bootstrap_seed"), py::arg("phi_with_misses"), py::arg("q_min_M_r"));
  m.def("growth", &growth_py, py::arg("results"), py::arg("model"), py::arg("b_weights"), py::arg("bootstrap"),
        py::arg("interval"), py::arg("bootstrap_seed"), py::arg("allow_mixed_versions"));
  m.def("have_hdf5", &sand::study::have_hdf5, "whether this build writes HDF5 (analyse(..., hdf5=FILE))");

  auto recipe = m.def_submodule("recipe", "the collision recipe (also importable as sand.recipe)");
  bind_recipe(recipe);
  recipe.attr("RecipeError") = error;
}
