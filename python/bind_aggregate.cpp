// sand._sand, aggregates: the generators, extended XYZ, the structure measures.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <string>

#include "bindings.hpp"
#include "convert.hpp"
#include "sand/aggregate/aggregate.hpp"
#include "sand/aggregate/generate.hpp"
#include "sand/aggregate/structure.hpp"

namespace py = pybind11;
using sand_py::aggregate_of;
using sand_py::aggregate_tuple;

namespace {

// The keys of `sand measure --json` (src/sand/cli/cmd_measure.cpp) for what the measures give.
py::dict measure_py(const py::object& positions, double radius, std::size_t orientations, const std::string& area,
                    double pixel_size, std::uint64_t seed) {
  const sand::aggregate::Aggregate a = aggregate_of(positions, radius, py::none(), "positions");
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
  d["n"] = s.n;
  d["monomer_radius"] = radius;
  d["sigma"] = s.sigma;
  d["sigma_spread"] = s.sigma_spread;
  d["r_sigma"] = s.r_sigma;
  d["phi_sigma"] = s.phi_sigma;
  d["r_out"] = s.r_out;
  d["r_g"] = s.r_g;
  d["coordination"] = s.coordination;
  d["contacts"] = s.contacts;
  d["components"] = s.components;
  d["area_method"] = s.area_method;
  d["orientations"] = s.orientations;
  d["pixel_size"] = s.pixel_size;
  d["units"] = "cgs: lengths cm (r_sigma, r_out, r_g, monomer_radius, pixel_size), areas cm^2 (sigma, sigma_spread)";
  return d;
}

}  // namespace

void bind_aggregate(py::module_& m) {
  m.def("generator_methods", &sand::aggregate::generator_methods, "the generator names (sand generate --method)");
  m.def(
      "generate",
      [](const std::string& method, std::size_t n, std::uint64_t seed, double df, double kf, double radius,
         double target_phi, const std::string& rg) {
        sand_py::check_radius(radius, "radius");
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
      py::arg("target_phi"), py::arg("rg_convention"), "(positions, radius, info) of a generated aggregate");
  m.def(
      "read_xyz", [](const std::string& path) { return aggregate_tuple(sand::aggregate::read_xyz(path)); },
      py::arg("path"), "(positions, radius, info) of an extended-XYZ file");
  m.def(
      "write_xyz",
      [](const std::string& path, const py::object& positions, double radius, const py::object& info) {
        sand::aggregate::write_xyz(path, aggregate_of(positions, radius, info, "positions"));
      },
      py::arg("path"), py::arg("positions"), py::arg("radius"), py::arg("info"), "write an extended-XYZ file");
  m.def(
      "positions", [](const py::object& x, const std::string& what) { return sand_py::positions_array(x, what); },
      py::arg("x"), py::arg("what"),
      "x as a C-contiguous (N, 3) float64 array of monomer centres [cm], checked (N >= 1, finite); the one "
      "check of every binding, its message naming `what`");
  m.def("measure", &measure_py, py::arg("positions"), py::arg("radius"), py::arg("orientations"), py::arg("area"),
        py::arg("pixel_size"), py::arg("seed"), "the structure measures, under the keys of `sand measure --json`");
  m.def(
      "touching_components",
      [](const py::object& positions, double radius) {
        return sand::aggregate::touching_components(aggregate_of(positions, radius, py::none(), "positions"));
      },
      py::arg("positions"), py::arg("radius"), "per monomer, the index of its group of touching monomers");
}
