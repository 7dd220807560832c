#pragma once
/// \file measured_scene.hpp
/// What an aggregate's measured structure adds to its picture and to its entry of the JSON of
/// `sand render --json` (the CLI, src/sand/cli/cmd_render.cpp, and Python's sand.render,
/// python/bind_render.cpp, both call this).
#include <nlohmann/json.hpp>

#include "sand/aggregate/structure.hpp"
#include "sand/render/render.hpp"

namespace sand::render {

/// Sets the scene's R_out and R_sigma (their circles drawn when `circles`), appends
/// "\phi_\sigma = ..." to its caption when `annotate` (after ", " if it has one), and writes
/// r_out, r_sigma, phi_sigma and area_method into `entry`.
void add_measures(Scene& scene, nlohmann::json& entry, const aggregate::Structure& structure, bool circles,
                  bool annotate);

}  // namespace sand::render
