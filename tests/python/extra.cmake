# The `sand` Python package: pytest on the package built into <build>/python, the installs into
# a fresh venv by CMake and by pip (imported from outside the source tree), and the tutorial at
# small size.
if(SAND_ENABLE_PYTHON AND TARGET sand_python)
  set(_py_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SAND_BINARY=$<TARGET_FILE:sand>;SAND_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  # test_hdf5.py on its own (python.hdf5), so a build without HDF5 shows it as skipped.
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
                   --ignore=${CMAKE_CURRENT_SOURCE_DIR}/python/test_hdf5.py)
  set_tests_properties(python.pytest PROPERTIES LABELS "python" TIMEOUT 120 ENVIRONMENT "${_py_env}")
  if(SAND_ENABLE_HDF5)
    add_test(NAME python.hdf5
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_hdf5.py)
    set_tests_properties(python.hdf5 PROPERTIES LABELS "python;hdf5" TIMEOUT 120 ENVIRONMENT "${_py_env}")
  else()
    sand_skipped_test(python.hdf5 "python;hdf5" "${SAND_HDF5_SKIP_REASON}")
  endif()

  add_test(NAME python.venv_install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/venv_install.sh ${Python3_EXECUTABLE} ${CMAKE_COMMAND}
                   ${CMAKE_BINARY_DIR})
  set_tests_properties(python.venv_install PROPERTIES LABELS "python" TIMEOUT 120)
  # pip install --no-build-isolation . through pyproject.toml's backend, packaging this build's
  # module (reuse-build); scripts/check-pip-install does the full build from a fresh clone.
  add_test(NAME python.pip_install
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/pip_install.sh ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_BINARY_DIR})
  set_tests_properties(python.pip_install PROPERTIES LABELS "python" TIMEOUT 300)

  if(EXISTS ${PROJECT_SOURCE_DIR}/examples/tutorial.py)
    add_test(NAME python.tutorial
             COMMAND bash -c "d=$(mktemp -d) && trap 'rm -rf \"$d\"' EXIT && ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/tutorial.py --small \"$d\" && for f in aggregates.png collision.png fragments.png recipe.png; do test -s \"$d/$f\" || { echo \"missing $f\"; exit 1; }; done")
    set_tests_properties(python.tutorial PROPERTIES LABELS "python" TIMEOUT 120
                         ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPLBACKEND=Agg")
  endif()
endif()

# sand.dustpy with DustPy itself (docs/dustpy.md): needs an interpreter that imports dustpy;
# reported as skipped, with the reason, where there is none.
if(SAND_ENABLE_PYTHON AND TARGET sand_python)
  add_test(NAME python.dustpy COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/dustpy_tests.sh ${Python3_EXECUTABLE})
  set_tests_properties(python.dustpy PROPERTIES LABELS "python;dustpy" TIMEOUT 300 SKIP_RETURN_CODE 77
                       ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;MPLBACKEND=Agg")
endif()

if(NOT (SAND_ENABLE_PYTHON AND TARGET sand_python))
  foreach(t python.pytest python.hdf5 python.venv_install python.pip_install python.tutorial python.dustpy)
    sand_skipped_test(${t} "python" "${SAND_PYTHON_SKIP_REASON}")
  endforeach()
endif()
