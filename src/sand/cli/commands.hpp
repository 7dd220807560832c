#pragma once
/// \file commands.hpp
/// Each subcommand lives in cmd_<name>.cpp and registers itself on the root app. A command's
/// callback throws sand::Error for bad input; main() prints it as one line and exits 1.
#include <CLI/CLI.hpp>

namespace sand::cli {

void register_material(CLI::App& app);
void register_validate(CLI::App& app);
void register_models(CLI::App& app);
void register_generate(CLI::App& app);
void register_measure(CLI::App& app);
void register_render(CLI::App& app);
void register_collide(CLI::App& app);
void register_demo(CLI::App& app);
void register_sweep(CLI::App& app);
void register_analyse(CLI::App& app);
void register_growth(CLI::App& app);
void register_recipe(CLI::App& app);

}  // namespace sand::cli
