"""sand.recipe: the collision recipe of Paszun & Dominik 2009 on numpy arrays (cgs: g, cm/s).

Recipe(material='quartz', tables='') evaluates the recipe (evaluate, bin_masses, kernel,
sample); read_table / write_table read and write 'sand-recipe-table 1' files; log_grid_edges
gives the bin edges of a log mass grid. The same bindings as the older module `sand_recipe`.
See docs/recipe.md."""
from ._sand import recipe as _r

Recipe = _r.Recipe
read_table = _r.read_table
write_table = _r.write_table
log_grid_edges = _r.log_grid_edges
BRANCHES = _r.BRANCHES
TABLE_NAMES = _r.TABLE_NAMES
RecipeError = _r.RecipeError

__all__ = ["Recipe", "read_table", "write_table", "log_grid_edges", "BRANCHES", "TABLE_NAMES", "RecipeError"]
