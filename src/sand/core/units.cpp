#include "sand/core/units.hpp"

#include <array>
#include <cmath>
#include <cstdlib>
#include <string>

#include "sand/core/error.hpp"

namespace sand::units {
namespace {

struct UnitEntry {
  std::string_view name;
  Dimension dim;
  double to_cgs;
};

constexpr std::array kUnits{
    UnitEntry{"cm", Dimension::length, 1.0},        UnitEntry{"m", Dimension::length, 100.0},
    UnitEntry{"mm", Dimension::length, 0.1},        UnitEntry{"um", Dimension::length, 1e-4},
    UnitEntry{"micron", Dimension::length, 1e-4},   UnitEntry{"\xC2\xB5m", Dimension::length, 1e-4},
    UnitEntry{"nm", Dimension::length, 1e-7},       UnitEntry{"A", Dimension::length, 1e-8},
    UnitEntry{"angstrom", Dimension::length, 1e-8}, UnitEntry{"\xC3\x85", Dimension::length, 1e-8},
    UnitEntry{"cm/s", Dimension::velocity, 1.0},    UnitEntry{"m/s", Dimension::velocity, 100.0},
    UnitEntry{"mm/s", Dimension::velocity, 0.1},    UnitEntry{"km/s", Dimension::velocity, 1e5},
    UnitEntry{"g", Dimension::mass, 1.0},           UnitEntry{"kg", Dimension::mass, 1e3},
    UnitEntry{"mg", Dimension::mass, 1e-3},         UnitEntry{"s", Dimension::time, 1.0},
    UnitEntry{"ms", Dimension::time, 1e-3},         UnitEntry{"us", Dimension::time, 1e-6},
    UnitEntry{"ns", Dimension::time, 1e-9},         UnitEntry{"erg", Dimension::energy, 1.0},
    UnitEntry{"J", Dimension::energy, 1e7},         UnitEntry{"dyn/cm^2", Dimension::pressure, 1.0},
    UnitEntry{"Pa", Dimension::pressure, 10.0},     UnitEntry{"MPa", Dimension::pressure, 1e7},
    UnitEntry{"GPa", Dimension::pressure, 1e10},    UnitEntry{"erg/cm^2", Dimension::surface_energy, 1.0},
    UnitEntry{"J/m^2", Dimension::surface_energy, 1e3}, UnitEntry{"mJ/m^2", Dimension::surface_energy, 1.0},
    UnitEntry{"g/cm^3", Dimension::density, 1.0},   UnitEntry{"kg/m^3", Dimension::density, 1e-3},
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::string_view cgs_unit(Dimension d) {
  switch (d) {
    case Dimension::dimensionless: return "";
    case Dimension::length: return "cm";
    case Dimension::velocity: return "cm/s";
    case Dimension::mass: return "g";
    case Dimension::time: return "s";
    case Dimension::energy: return "erg";
    case Dimension::pressure: return "dyn/cm^2";
    case Dimension::surface_energy: return "erg/cm^2";
    case Dimension::density: return "g/cm^3";
  }
  return "";
}

std::optional<double> unit_to_cgs(std::string_view unit, Dimension d) {
  for (const auto& u : kUnits)
    if (u.name == unit && u.dim == d) return u.to_cgs;
  return std::nullopt;
}

double parse(std::string_view text, Dimension d, std::string_view what) {
  const std::string s(trim(text));
  if (s.empty()) throw Error(std::string(what) + ": empty value");
  const char* begin = s.c_str();
  char* end = nullptr;
  const double number = std::strtod(begin, &end);
  if (end == begin) throw Error(std::string(what) + ": '" + s + "' is not a number");
  if (!std::isfinite(number)) throw Error(std::string(what) + ": '" + s + "' is not finite");
  const std::string_view unit = trim(std::string_view(end));
  if (unit.empty()) return number;
  for (const auto& u : kUnits) {
    if (u.name == unit) {
      if (u.dim != d) {
        throw Error(std::string(what) + ": unit '" + std::string(unit) + "' is not a unit of " +
                    (d == Dimension::dimensionless ? std::string("a pure number")
                                                   : "the expected kind (" + std::string(cgs_unit(d)) + ")"));
      }
      const double cgs = number * u.to_cgs;
      if (!std::isfinite(cgs) || (cgs == 0.0 && number != 0.0))
        throw Error(std::string(what) + ": '" + s + "' is out of range in cgs (" + std::string(cgs_unit(d)) + ")");
      return cgs;
    }
  }
  throw Error(std::string(what) + ": unknown unit '" + std::string(unit) + "' in '" + s + "'");
}

}  // namespace sand::units
