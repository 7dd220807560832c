// sand._sand, core: program_info, parse_quantity and Material (its inputs and derived constants
// from core's two tables, so a new input or constant needs no edit here).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "sand/core/error.hpp"
#include "sand/core/material.hpp"
#include "sand/core/provenance.hpp"
#include "sand/core/units.hpp"

namespace py = pybind11;
using sand_py::to_py;

namespace {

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
  throw sand::Error("dimension: unknown dimension '" + d + "'");
}

// Every derived constant under its name and its legacy key (core's table, as `sand material
// --json` and the records name them).
py::dict derived_dict(const sand::Material& m) {
  m.validate();
  return to_py(sand::derived_json(sand::derive(m))).cast<py::dict>();
}

}  // namespace

void bind_core(py::module_& m) {
  m.def("program_info", [] { return to_py(sand::program_info()); }, "program name, version, git revision, build");
  m.def(
      "parse_quantity",
      [](const std::string& text, const std::string& dimension, const std::string& what) {
        return sand::units::parse(text, dimension_of(dimension), what);
      },
      py::arg("text"), py::arg("dimension"), py::arg("what") = "value",
      "a value with an optional unit ('1m/s', '0.6um') in cgs; dimension: length, velocity, mass, time, energy, "
      "pressure, surface_energy, density or dimensionless");

  auto mat = py::class_<sand::Material>(m, "Material", R"(A monomer material (cgs) and its derived contact constants.

Material() is the seed's quartz; Material.quartz(), Material.ice(), Material.by_name(name) and
Material.from_toml(path) give the presets and files (`sand material --file F`). The inputs are
read-write attributes; the derived constants (m0, a0, delta_c, F_c, E_roll, E_br, ...) are
read-only properties, and `derived` returns them all as a dict. validate() raises sand.Error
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
      .def("validate", &sand::Material::validate, "raises sand.Error naming the first invalid input")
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
    mat.def_readwrite(std::string(f.key).c_str(), f.member, sand_py::with_unit(f.description, f.unit).c_str());
  for (const auto& f : sand::derived_fields()) {
    auto member = f.member;
    auto get = [member](const sand::Material& x) {
      x.validate();
      return sand::derive(x).*member;
    };
    const bool input = std::any_of(sand::material_fields().begin(), sand::material_fields().end(),
                                   [&](const sand::MaterialField& i) { return i.key == f.name; });
    const std::string doc = sand_py::with_unit(f.description, f.unit);
    mat.def_property_readonly((std::string(f.name) + (input ? "_resolved" : "")).c_str(), get, doc.c_str());
    if (!f.legacy_key.empty())
      mat.def_property_readonly(std::string(f.legacy_key).c_str(), get,
                                (doc + "; older name of " + std::string(f.name)).c_str());
  }
}
