# The fuzz targets in the ordinary build: each linked with replay_main.cpp instead of libFuzzer
# and run by ctest for a few seconds on its corpus plus mutants (label "fuzz"). scripts/fuzz does
# the real, coverage-guided and sanitized fuzzing with clang (CMakeLists.txt in this folder).
set(_fuzz_dir ${PROJECT_SOURCE_DIR}/tests/fuzz)
foreach(entry xyz=sand::aggregate study=sand::study material=sand::core table=sand::recipe units=sand::core)
  string(REPLACE "=" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 lib)
  add_executable(fuzz_replay_${name} ${_fuzz_dir}/fuzz_${name}.cpp ${_fuzz_dir}/replay_main.cpp)
  target_link_libraries(fuzz_replay_${name} PRIVATE ${lib})
  add_test(NAME fuzz.${name} COMMAND fuzz_replay_${name} ${_fuzz_dir}/corpus/${name} 3 1)
  set_tests_properties(fuzz.${name} PROPERTIES LABELS "fuzz" TIMEOUT 60)
endforeach()
