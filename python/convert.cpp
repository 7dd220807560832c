// Conversions between Python and the library (convert.hpp).
#include "convert.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "sand/core/error.hpp"

namespace sand_py {

using nlohmann::json;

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
  const py::object dumps = py::module_::import("json").attr("dumps");
  const std::string text = py::str(dumps(obj, py::arg("default") = py::module_::import("builtins").attr("str")));
  return json::parse(text);
}

darray positions_array(const py::handle& obj, std::string_view what) {
  darray a = darray::ensure(obj);
  if (!a)
    throw sand::Error(fmt::format("{}: positions must be an (N, 3) array of monomer centres [cm], got {}", what,
                                  std::string(py::str(py::type::of(obj).attr("__name__")))));
  if (a.ndim() != 2 || a.shape(1) != 3) {
    std::string shape;
    for (py::ssize_t k = 0; k < a.ndim(); ++k) shape += fmt::format("{}{}", k ? ", " : "", a.shape(k));
    throw sand::Error(fmt::format("{}: positions must be an (N, 3) array of monomer centres [cm], got shape ({}{})",
                                  what, shape, a.ndim() == 1 ? "," : ""));
  }
  if (a.shape(0) == 0) throw sand::Error(fmt::format("{}: the aggregate has no monomers (shape (0, 3))", what));
  const double* d = a.data();
  for (py::ssize_t i = 0; i < 3 * a.shape(0); ++i)
    if (!std::isfinite(d[i]))
      throw sand::Error(fmt::format("{}: position [{}, {}] is not finite ({})", what, i / 3, i % 3, d[i]));
  return a;
}

std::vector<sand::Vec3> positions_from(const py::handle& obj, std::string_view what) {
  const darray a = positions_array(obj, what);
  std::vector<sand::Vec3> x(static_cast<std::size_t>(a.shape(0)));
  const double* d = a.data();
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
  return x;
}

void check_radius(double r, std::string_view what) {
  if (!std::isfinite(r) || r <= 0)
    throw sand::Error(fmt::format("{}: monomer radius must be positive and finite, got {} cm", what, r));
}

py::array_t<double> array_of(const std::vector<sand::Vec3>& x) {
  py::array_t<double> out({static_cast<py::ssize_t>(x.size()), py::ssize_t{3}});
  auto m = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    m(k, 0) = x[i].x;
    m(k, 1) = x[i].y;
    m(k, 2) = x[i].z;
  }
  return out;
}

py::array_t<std::int64_t> int_array(const std::vector<int>& x) {
  py::array_t<std::int64_t> out(static_cast<py::ssize_t>(x.size()));
  auto m = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < x.size(); ++i) m(static_cast<py::ssize_t>(i)) = x[i];
  return out;
}

sand::aggregate::Aggregate aggregate_of(const py::handle& positions, double radius, const py::handle& info,
                                        std::string_view what) {
  sand::aggregate::Aggregate a;
  a.positions = positions_from(positions, what);
  check_radius(radius, what);
  a.monomer_radius = radius;
  a.info = from_py(info);
  if (!a.info.is_object()) a.info = json::object();
  return a;
}

py::tuple aggregate_tuple(const sand::aggregate::Aggregate& a) {
  return py::make_tuple(array_of(a.positions), a.monomer_radius, to_py(a.info));
}

std::string with_unit(std::string_view description, std::string_view unit) {
  return unit.empty() ? std::string(description) : fmt::format("{} [{}]", description, unit);
}

}  // namespace sand_py
