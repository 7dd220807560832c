# libFuzzer targets (SAND_FUZZ=ON, clang only; scripts/fuzz builds them into build-fuzz and runs
# them). The stage libraries are instrumented by the -fsanitize=fuzzer-no-link flags set in the
# top-level CMakeLists.txt; each target adds the libFuzzer main.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SAND_FUZZ needs clang (Debian: clang-14 libclang-rt-14-dev): "
                      "CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DSAND_FUZZ=ON")
endif()
set(SAND_FUZZ_TARGETS
    xyz=sand::aggregate
    study=sand::study
    material=sand::core
    table=sand::recipe
    units=sand::core)
foreach(entry ${SAND_FUZZ_TARGETS})
  string(REPLACE "=" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 lib)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${lib})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
