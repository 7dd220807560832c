cmake_minimum_required(VERSION 3.25)
project(sand VERSION 0.1.0 DESCRIPTION "Grain-by-grain collisions of dust aggregates and the collision recipe" LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)   # the Python module links the recipe library
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# build/sand is the path scripts and users rely on.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

option(SAND_ENABLE_TESTING "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(SAND_ENABLE_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)
option(SAND_ENABLE_OPENMP "Use OpenMP threads in the engine" ON)
option(SAND_ENABLE_MPI "Build the MPI sweep runner" ON)
option(SAND_ENABLE_PYTHON "Build the Python module (pybind11)" ON)
# Off by default: a -march=native binary can die with SIGILL on another CPU (a cluster's compute
# nodes after a build on its login node), and its last digits differ between CPUs. Benchmarks
# build with it on (bench/): the engine was 2.2x faster with it here (docs/performance-engine.md).
option(SAND_NATIVE "Optimise for this CPU only (-march=native; for benchmarks, docs/performance-engine.md)" OFF)
option(SAND_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(SAND_TSAN "Build with the thread sanitizer (clang with libomp; scripts/sanitize --tsan)" OFF)
option(SAND_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; scripts/fuzz, build-fuzz)" OFF)

include(FeatureSummary)
include(cmake/SandDependencies.cmake)
include(cmake/SandStage.cmake)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
endif()
if(SAND_NATIVE)
  add_compile_options(-march=native)
endif()
if(SAND_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SAND_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=thread)
endif()
if(SAND_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# The git revision is read at build time, not configure time (cmake/SandVersion.cmake).
add_custom_target(sand_version ALL
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DBINARY_DIR=${CMAKE_BINARY_DIR}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/SandVersion.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/sand/core/version.hpp
  COMMENT "git revision for sand --version and the records")
include(cmake/SandBuildInfo.cmake)

if(SAND_ENABLE_TESTING)
  enable_testing()
endif()

# One static library per pipeline stage (see ARCHITECTURE.md); each folder globs its sources.
set(SAND_STAGES core record physics aggregate render collision study analysis recipe)
foreach(stage ${SAND_STAGES})
  add_subdirectory(src/sand/${stage})
endforeach()
add_subdirectory(src/sand/cli)
# cmake --install: the program, the libraries and headers, the recipe tables, find_package(sand).
include(cmake/SandInstall.cmake)

if(SAND_ENABLE_PYTHON AND EXISTS ${CMAKE_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()

if(SAND_ENABLE_TESTING)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(SAND_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SAND_ENABLE_BENCHMARKS AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

feature_summary(WHAT ENABLED_FEATURES DISABLED_FEATURES)
