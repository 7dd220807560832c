#pragma once
// Conversions between Python and the library, written once for every binding file: JSON <->
// Python objects, the (N, 3) array of monomer centres (the one shape check), aggregates and
// per-monomer arrays. Bad input throws sand::Error naming the argument (Python: sand.Error).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "sand/aggregate/aggregate.hpp"
#include "sand/core/vec3.hpp"

namespace sand_py {

namespace py = pybind11;
using darray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A JSON value as the Python object json.loads would give.
py::object to_py(const nlohmann::json& j);
/// A Python object (dicts, lists, numbers, strings; anything else as str()) as JSON; None -> {}.
nlohmann::json from_py(const py::handle& obj);

/// The (N, 3) float64 array of monomer centres [cm] in `obj` (anything numpy converts), checked:
/// two dimensions, three columns, at least one row, every value finite. `what` names the
/// argument in the message.
darray positions_array(const py::handle& obj, std::string_view what);
/// The same check, as the library's vectors.
std::vector<sand::Vec3> positions_from(const py::handle& obj, std::string_view what);
/// A monomer radius [cm]: positive and finite.
void check_radius(double r, std::string_view what);

/// (N, 3) float64 array of the vectors.
py::array_t<double> array_of(const std::vector<sand::Vec3>& x);
/// (N,) int64 array of the integers.
py::array_t<std::int64_t> int_array(const std::vector<int>& x);

/// An aggregate from positions, radius and an info dict (checked as above).
sand::aggregate::Aggregate aggregate_of(const py::handle& positions, double radius, const py::handle& info,
                                        std::string_view what);
/// (positions, radius, info) of an aggregate, as the package's Aggregate takes them.
py::tuple aggregate_tuple(const sand::aggregate::Aggregate& a);

/// "description [unit]" of a table row, for the docstrings.
std::string with_unit(std::string_view description, std::string_view unit);

}  // namespace sand_py
