// Python module sand._sand: the pipeline (materials, contact models, validations, aggregates,
// pictures, collisions, studies, analysis, the recipe) on numpy arrays. The package python/sand/
// wraps it; users import `sand`. Every error the library or a binding reports is a sand::Error
// and becomes sand.Error (a ValueError) with its one-line message naming the argument. Units are
// cgs (cm, g, s, erg, cm/s) throughout. The bindings are one file per stage (bindings.hpp).
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "sand/core/error.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_sand, m) {
  m.doc() = "sand's C++ core (the package `sand` wraps it; import sand).";
  static py::exception<sand::Error> error(m, "Error", PyExc_ValueError);
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const sand::Error& e) {
      error(e.what());
    }
  });
  bind_core(m);
  bind_physics(m);
  bind_aggregate(m);
  bind_render(m);
  bind_collision(m);
  bind_study(m);
  auto recipe = m.def_submodule("recipe", "the collision recipe (also importable as sand.recipe)");
  bind_recipe(recipe);
  recipe.attr("RecipeError") = error;
}
