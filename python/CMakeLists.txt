# The Python package `sand` (python/sand/*.py around the pybind11 module sand._sand) and the
# compatibility module `sand_recipe` (the same recipe bindings as sand.recipe).
# Built into ${CMAKE_BINARY_DIR}/python: use it with PYTHONPATH=<build>/python /usr/bin/python3,
# or install it into an interpreter's site-packages (a venv, say) with
#   cmake --install <build> --component python --prefix <venv>
# or `pip install --no-build-isolation .` (pyproject.toml: its backend installs this component).
# (SAND_PYTHON_INSTALL_DIR, relative to the prefix, is where the package goes).
set(SAND_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "site-packages folder, relative to CMAKE_INSTALL_PREFIX, for the Python package")

pybind11_add_module(sand_recipe_python MODULE sand_recipe.cpp bind_recipe.cpp)
set_target_properties(sand_recipe_python PROPERTIES
  OUTPUT_NAME sand_recipe
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_include_directories(sand_recipe_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sand_recipe_python PRIVATE sand::recipe sand::core)

# One binding file per stage (bindings.hpp), the conversions they share in convert.cpp.
pybind11_add_module(sand_python MODULE sand_module.cpp convert.cpp bind_core.cpp bind_physics.cpp bind_aggregate.cpp
                    bind_render.cpp bind_collision.cpp bind_study.cpp bind_recipe.cpp)
set_target_properties(sand_python PROPERTIES
  OUTPUT_NAME _sand
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/sand)
target_include_directories(sand_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sand_python PRIVATE sand::analysis sand::study sand::collision sand::render sand::aggregate sand::physics
                                          sand::recipe sand::core)

# The pure-Python part, the module's stubs and the py.typed marker (PEP 561), copied next to the
# module (configure_file re-copies an edited file).
file(GLOB _sand_py CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sand/*.py ${CMAKE_CURRENT_SOURCE_DIR}/sand/*.pyi
     ${CMAKE_CURRENT_SOURCE_DIR}/sand/py.typed)
foreach(f ${_sand_py})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${CMAKE_BINARY_DIR}/python/sand/${name} COPYONLY)
endforeach()

install(TARGETS sand_python LIBRARY DESTINATION ${SAND_PYTHON_INSTALL_DIR}/sand COMPONENT python)
install(TARGETS sand_recipe_python LIBRARY DESTINATION ${SAND_PYTHON_INSTALL_DIR} COMPONENT python)
install(FILES ${_sand_py} DESTINATION ${SAND_PYTHON_INSTALL_DIR}/sand COMPONENT python)
# The shipped recipe tables, so that an installed package does not need the source tree.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/recipe/ DESTINATION ${SAND_PYTHON_INSTALL_DIR}/sand/data/recipe
        COMPONENT python)
