# pytest of the sand_recipe Python module (tests/recipe/test_sand_recipe.py), with Debian's
# interpreter (numpy, pytest) and the module built into <build>/python.
if(SAND_ENABLE_PYTHON AND TARGET sand_recipe_python)
  add_test(NAME recipe.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/recipe)
  set_tests_properties(recipe.pytest PROPERTIES
    LABELS "recipe;python"
    TIMEOUT 120
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SAND_BINARY=$<TARGET_FILE:sand>;SAND_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  # the module and the sand program are both in the default build (ctest does not build)
else()
  sand_skipped_test(recipe.pytest "recipe;python" "${SAND_PYTHON_SKIP_REASON}")
endif()
