#pragma once
// The binding files of the module sand._sand, one per stage (bind_<stage>.cpp), each adding its
// functions and classes to the module; sand_module.cpp calls them in order. bind_recipe is also
// the whole of the compatibility module `sand_recipe`. Conversions shared by all: convert.hpp.
#include <pybind11/pybind11.h>

void bind_core(pybind11::module_& m);       // program_info, parse_quantity, Material
void bind_physics(pybind11::module_& m);    // contact models, validations
void bind_aggregate(pybind11::module_& m);  // generators, XYZ, measures
void bind_render(pybind11::module_& m);     // pictures
void bind_collision(pybind11::module_& m);  // collide
void bind_study(pybind11::module_& m);      // sweep, analyse (and its tables), growth
/// The recipe classes and functions (Recipe, read_table, write_table, ...) into `m`.
void bind_recipe(pybind11::module_& m);
