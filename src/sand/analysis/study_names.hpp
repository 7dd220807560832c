#pragma once
/// \file study_names.hpp
/// Transitional: the analysis was part of sand::study until it became a stage of its own
/// (sand::analysis, issue 27), and python/sand_module.cpp still calls these by their old names
/// (sand::study::analyse, ...). The declarations below make those names resolve to the
/// analysis's; remove this header once python/ names sand::analysis. Nothing else includes it.
#include "sand/analysis/analysis.hpp"
#include "sand/analysis/growth.hpp"
#include "sand/analysis/hdf5_out.hpp"

namespace sand::study {

using analysis::Analysis;
using analysis::FitOptions;
using analysis::GrowthOptions;
using analysis::analyse;
using analysis::analysis_json;
using analysis::growth_curves;
using analysis::growth_json;
using analysis::have_hdf5;
using analysis::parse_b_weights;
using analysis::parse_misses;
using analysis::parse_slope_fit;
using analysis::unique_collisions;
using analysis::write_analysis_hdf5;

}  // namespace sand::study
