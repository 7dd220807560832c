#pragma once
/// \file hdf5_out.hpp
/// HDF5 output of an analysis (`sand analyse --hdf5 FILE`) and of a collision trajectory
/// (`sand collide -o DIR --frames --hdf5`). Built on the HDF5 C library (Debian libhdf5-dev);
/// without it (SAND_HAVE_HDF5 unset) every writer throws sand::Error saying so.
///
/// Analysis file layout (docs/study.md, "HDF5"):
///   /                 attributes program, inputs (JSON text), study, units, format = "sand-analysis 1"
///   /points           one dataset per scalar key of the b-averaged points (the --json keys), each
///                     of length P, with a `units` attribute; `class` as strings; b_frac NaN
///                     ("averaged"); the list keys (F_m_over_m0, F, b_values) as P x B arrays
///                     padded with NaN (B = the longest list), and <key>_len (P) each list's length
///   /per_b            the same for the per-impact-parameter points
///   /tables/<path>    each recipe table the analysis writes (write_tables; <path> as under
///                     DIR/tables, without .csv): dataset `values` (rows x cols), `rows`, `cols`,
///                     attributes quantity, unit, row_axis, col_axis, row_scale, col_scale and every
///                     metadata line of the table
/// Trajectory file layout:
///   /                 attributes units, radius [cm], format = "sand-trajectory 1", source
///   time (F) [s], positions (F x N x 3) [cm], fragment (F x N), origin (N) (0 projectile, 1 target)
#include <string>

#include <nlohmann/json.hpp>

#include "sand/analysis/analysis.hpp"

namespace sand::analysis {

/// Whether this build can write HDF5.
[[nodiscard]] bool have_hdf5();

/// Writes the analysis `j` (the JSON of `sand analyse --json`) and the recipe tables of `a`
/// (written through write_tables into a temporary folder, then copied in) to `path`.
/// Throws sand::Error.
void write_analysis_hdf5(const std::string& path, const nlohmann::json& j, const Analysis& a);

/// Converts a trajectory written by a collision (extended XYZ frames with
/// Properties=species:S:1:pos:R:3:radius:R:1:origin:I:1:fragment:I:1 and Time=) to HDF5.
/// Returns the number of frames. Throws sand::Error.
std::size_t write_frames_hdf5(const std::string& xyz_frames, const std::string& path);

}  // namespace sand::analysis
