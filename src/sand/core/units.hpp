#pragma once
/// \file units.hpp
/// Quantities on the command line and in input files: a bare number is cgs, a number may carry a
/// unit ("1m/s", "0.6um", "25 mJ/m^2"). Everything is converted to cgs on entry; the engine
/// never sees another unit system.
#include <string>
#include <optional>
#include <string_view>

namespace sand::units {

enum class Dimension { dimensionless, length, velocity, mass, time, energy, pressure, surface_energy, density };

/// Name of the cgs unit of a dimension, e.g. "cm/s".
[[nodiscard]] std::string_view cgs_unit(Dimension d);

/// Parses "<number>[unit]" to a cgs value. Throws sand::Error naming `what` when the number is
/// not finite, the unit is unknown or of another dimension.
[[nodiscard]] double parse(std::string_view text, Dimension d, std::string_view what = "value");

/// The cgs factor of a unit name of dimension d ("um" -> 1e-4 for a length), from the one unit
/// table of the program; empty when the name is unknown or of another dimension.
[[nodiscard]] std::optional<double> unit_to_cgs(std::string_view unit, Dimension d);

// cgs constants
inline constexpr double micrometre = 1e-4;  // cm
inline constexpr double angstrom = 1e-8;    // cm
inline constexpr double metre_per_second = 100.0;  // cm/s

}  // namespace sand::units
