// Compatibility module sand_recipe: the same bindings as sand.recipe (python/recipe_bindings.cpp).
#include "bindings.hpp"

#include "sand/core/error.hpp"

PYBIND11_MODULE(sand_recipe, m) {
  pybind11::register_exception<sand::Error>(m, "RecipeError", PyExc_ValueError);
  bind_recipe(m);
}
