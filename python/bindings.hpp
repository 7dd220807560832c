#pragma once
// Pieces of the Python bindings shared by the `sand` package (module sand._sand) and the
// compatibility module `sand_recipe`.
#include <pybind11/pybind11.h>

/// The recipe classes and functions (Recipe, read_table, write_table, ...) into `m`.
void bind_recipe(pybind11::module_& m);
