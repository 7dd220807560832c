#pragma once
/// \file tables.hpp
/// An analysis as recipe tables (the recipe library's format, recipe/table.hpp), with the
/// provenance each one carries.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sand/analysis/analysis.hpp"

namespace sand::analysis {

/// The provenance each written table carries (program, study, model, material, the versions that
/// wrote the records, results files, collisions, seeds, fit options, bootstrap), from an
/// analysis_json().
[[nodiscard]] nlohmann::json table_provenance(const nlohmann::json& analysis);

/// Writes recipe tables ("sand-recipe-table 1", via sand::recipe::write_table) to dir:
/// ratio_<r>/<quantity>.csv for every mass ratio, ratio_<r>/b_<b>/<quantity>.csv per impact
/// parameter, and global_<quantity>.csv (mass ratio 1) and local_ejected_mass.csv /
/// local_phi_ratio.csv (the smallest mass ratio below 0.1), named as the shipped tables in
/// data/recipe/ so that a study's output can replace them, and, for a class swept over several
/// mass ratios, class_<name>/<quantity>_vs_mass_ratio.csv (rows: velocity [cm/s], columns:
/// m_p/m_t). Returns the files written.
std::vector<std::string> write_tables(const Analysis& a, const std::string& dir, const nlohmann::json& provenance);

}  // namespace sand::analysis
