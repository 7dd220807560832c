// sand._sand, physics: the contact-model presets and the engine's physics validations (the
// same code as `sand validate`, src/sand/physics/validation.hpp).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "sand/core/error.hpp"
#include "sand/core/material.hpp"
#include "sand/core/provenance.hpp"
#include "sand/physics/contact_model.hpp"
#include "sand/physics/engine_options.hpp"
#include "sand/physics/validation.hpp"

namespace py = pybind11;
using sand_py::to_py;

namespace {

// The JSON of `sand validate NAMES --json` (src/sand/cli/cmd_validate.cpp), always a list.
py::list validate_py(const std::vector<std::string>& requested, const std::string& model, double break_cost,
                     const std::string& first_contact, const sand::Material& material, double dt_fraction, int threads,
                     std::uint64_t seed, std::uint64_t energy_steps) {
  namespace ph = sand::physics;
  const auto& all = ph::validation_names();
  if (requested.empty()) throw sand::Error("names: name a validation (sand.validation_names()) or 'all'");
  std::vector<std::string> names;
  for (const auto& n : requested) {
    if (n == "all") names.insert(names.end(), all.begin(), all.end());
    else if (std::find(all.begin(), all.end(), n) != all.end()) names.push_back(n);
    else throw sand::Error(fmt::format("names: unknown validation '{}' (sand.validation_names())", n));
  }
  ph::ValidationOptions opt;
  opt.material = material;
  opt.material.validate();
  {
    ph::EngineOptions checked;  // the range of the engine's table (physics/engine_options.hpp)
    ph::set_number(checked, ph::engine_option("dt_fraction"), dt_fraction, "dt_fraction");
  }
  if (threads < 1) throw sand::Error(fmt::format("threads: must be at least 1, got {}", threads));
  if (energy_steps < 1) throw sand::Error("energy_steps: must be at least 1, got 0");
  opt.dt_fraction = dt_fraction;
  opt.model = ph::parse_contact_model(model, "model");
  // break-cost's parameters, as break_cost_from_options checks them, named as the arguments.
  const bool family = opt.model == ph::ContactModel::break_cost;
  if (!first_contact.empty() && first_contact != "every" && first_contact != "once")
    throw sand::Error(fmt::format("first_contact: expected 'every' or 'once', got '{}'", first_contact));
  if (!family && (break_cost >= 0 || !first_contact.empty()))
    throw sand::Error("break_cost and first_contact go with model='break-cost'");
  if (family) {
    if (break_cost < 0) throw sand::Error("break_cost: model 'break-cost' needs break_cost=BETA (in [0, 1])");
    opt.break_cost = ph::BreakCost{break_cost, first_contact != "once"};
    ph::check_break_cost(opt.break_cost, "break_cost");
  }
  opt.threads = threads;
  opt.seed = seed;
  opt.energy_steps = energy_steps;
  std::vector<ph::ValidationResult> results;
  {
    py::gil_scoped_release release;
    for (const auto& n : names) {
      auto r = ph::run_validation(n, opt);
      results.insert(results.end(), r.begin(), r.end());
    }
  }
  py::list out;
  for (const auto& r : results) {
    nlohmann::json j = ph::to_json(r);
    j["program"] = sand::program_info();
    j["material"] = sand::material_json(opt.material);
    j["inputs"] = {{"dt_fraction", opt.dt_fraction}, {"model", ph::describe(opt.model, opt.break_cost)},
                   {"threads", opt.threads}, {"seed", opt.seed}};
    out.append(to_py(j));
  }
  return out;
}

}  // namespace

void bind_physics(py::module_& m) {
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
      py::arg("name"), "the canonical preset name for a name or the alias 'pd09'; sand.Error for anything else");
  m.def(
      "model_energies",
      [](const std::string& n, const sand::Material& x) {
        x.validate();
        const auto e = sand::physics::model_energies(sand::physics::parse_contact_model(n, "model"), sand::derive(x));
        py::dict d;
        // the keys of a collision record's "model" (collision.cpp)
        d["first_contact_energy"] = e.first_contact;
        d["every_contact"] = e.every_contact;
        d["break_extra_energy"] = e.break_extra;
        d["units"] = "erg";
        return d;
      },
      py::arg("model"), py::arg("material"),
      "the energies a preset charges for one material [erg], under the keys of a record's 'model'");
  m.def("validation_names", [] { return sand::physics::validation_names(); },
        "the physics validations, in the order 'all' runs them (sand validate --list)");
  m.def("validate", &validate_py, py::arg("names"), py::arg("model"), py::arg("break_cost"), py::arg("first_contact"),
        py::arg("material"), py::arg("dt_fraction"), py::arg("threads"), py::arg("seed"), py::arg("energy_steps"),
        "run physics validations: one dict per checked quantity, as `sand validate NAMES --json`");
}
