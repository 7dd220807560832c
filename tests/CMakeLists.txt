# One GoogleTest program per stage: tests/<stage>/*.cpp -> test_<stage>.
# Every test is labelled with its stage (ctest -L physics); the Python ones also "python".
function(sand_add_stage_tests stage)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${stage} ${sources})
  target_link_libraries(test_${stage} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${stage} PRIVATE
    SAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SAND_BINARY="$<TARGET_FILE:sand>"
    SAND_TEST_BUILT_NATIVE=$<BOOL:${SAND_NATIVE}> SAND_TEST_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
  add_dependencies(test_${stage} sand)
  gtest_discover_tests(test_${stage} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${stage})
endfunction()

sand_add_stage_tests(core sand::core)
sand_add_stage_tests(physics sand::physics)
# The lane-by-lane check of the batched kernel (tests/physics/pair_batch_check.hpp) runs in
# test_physics as built, and here compiled without FMA contraction, where the batch and the
# scalar kernel, the same templated law (contact_law.hpp), must agree to the bit. The build
# lets GCC contract a*b + c (-ffp-contract=fast), which it does differently in vector and
# scalar code; a program of its own, so no other object's copy of the inline kernels is linked.
add_executable(test_physics_bitwise ${CMAKE_CURRENT_SOURCE_DIR}/physics/bitwise/test_pair_batch_bitwise.cpp)
target_compile_options(test_physics_bitwise PRIVATE -ffp-contract=off)
target_include_directories(test_physics_bitwise PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/physics)
target_link_libraries(test_physics_bitwise PRIVATE sand::physics GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_physics_bitwise DISCOVERY_TIMEOUT 60 PROPERTIES LABELS physics)
sand_add_stage_tests(aggregate sand::aggregate)
sand_add_stage_tests(render sand::render)
sand_add_stage_tests(collision sand::collision)
sand_add_stage_tests(study sand::study sand::analysis)
sand_add_stage_tests(analysis sand::analysis)
sand_add_stage_tests(recipe sand::recipe)
sand_add_stage_tests(cli sand::core)

# A test whose dependency was left out (MPI, Python, HDF5): registered all the same, reported by
# ctest as skipped with the reason, so a green run cannot hide that it never ran.
function(sand_skipped_test name labels reason)
  add_test(NAME ${name} COMMAND sh -c "echo 'skipped: ${reason}'; exit 77")
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" SKIP_RETURN_CODE 77)
endfunction()

# The fuzz targets, replayed briefly on their corpora (tests/fuzz/replay.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/replay.cmake)

# Tests that are not GoogleTest programs (pytest, mpirun, shell scripts) live in
# tests/<stage>/extra.cmake, owned by that stage.
foreach(stage core physics aggregate render collision study analysis recipe cli python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/extra.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${stage}/extra.cmake)
  endif()
endforeach()
