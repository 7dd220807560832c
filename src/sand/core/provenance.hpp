#pragma once
/// \file provenance.hpp
/// What every output records about the program that wrote it.
#include <nlohmann/json.hpp>
#include <string>

#include "sand/core/material.hpp"

namespace sand {

/// {"program": "sand", "version": ..., "git": ..., "build": build_info()}
[[nodiscard]] nlohmann::json program_info();
/// How the binary was compiled: {"compiler", "type", "march", "native", "cxx_flags"}. The same
/// revision built natively and portably gives different round-off (docs/collision.md).
[[nodiscard]] nlohmann::json build_info();
/// build_info() in one line, for sand --version: "GNU 12.2.0, Release, -march native (znver3)".
[[nodiscard]] std::string build_line();
/// The material as every record carries it, cgs, with a "units" note: name, the inputs
/// (material_fields(); `model` when the material names one) and the derived constants marked
/// `recorded` in derived_fields(), each under its name and its legacy key. first_contact_energy
/// is the value in effect (the derived one when the input is negative).
[[nodiscard]] nlohmann::json material_json(const Material& m);
/// Every derived constant (derived_fields()) under its name and its legacy key.
[[nodiscard]] nlohmann::json derived_json(const DerivedConstants& d);

}  // namespace sand
