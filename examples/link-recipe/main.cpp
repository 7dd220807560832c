// Loads the recipe tables shipped with sand (the seed's, data/recipe, and sand's over the mass
// ratio in data/recipe/mass-ratio, whose branch the default rule takes first; pass
// sand::recipe::BranchRule::seed as a third argument for the seed's rule) and evaluates one
// collision: two quartz aggregates of 1000 monomers, phi = 0.17 each, at 1.5 m/s (between the
// tables' rows and columns, so the value is interpolated). Prints the aggregates' mass, the
// branch, whether the look-ups were inside the tables, and the power-law slope q of the
// fragment masses (17 digits).
// Usage: link_recipe [TABLE_DIR]   (default: the installed tables, SAND_RECIPE_TABLES_DIR)
#include <cstdio>
#include <string>

#include "sand/core/error.hpp"
#include "sand/core/material.hpp"
#include "sand/recipe/recipe.hpp"

int main(int argc, char** argv) {
  const std::string tables = argc > 1 ? argv[1] : TABLES_DIR;
  try {
    const sand::recipe::Recipe recipe(sand::Material::quartz(), tables);
    const double m = 1000.0 * recipe.scales().m0;  // [g]
    const sand::recipe::Outcome o = recipe.evaluate({m, m, 0.17, 0.17, 150.0});
    std::printf("m %.17g\nbranch %s\nin_domain %d\nq %.17g\n", m, std::string(sand::recipe::branch_name(o.branch)).c_str(),
                o.in_domain ? 1 : 0, o.q);
    return 0;
  } catch (const sand::Error& e) {
    std::fprintf(stderr, "link_recipe: %s\n", e.what());
    return 1;
  }
}
