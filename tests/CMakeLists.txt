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
    SAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SAND_BINARY="$<TARGET_FILE:sand>")
  add_dependencies(test_${stage} sand)
  gtest_discover_tests(test_${stage} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${stage})
endfunction()

sand_add_stage_tests(core sand::core)
sand_add_stage_tests(physics sand::physics)
# PairBatch (test_kernels.cpp) compares the batched kernel with the scalar one to the bit: both
# evaluate the same templated law (contact_law.hpp). The build lets GCC contract a*b + c into
# FMAs (-ffp-contract=fast), which it does differently in vector and scalar code (then lanes
# differ from the scalar results by roundings, ~1e-12 relative); this file is compiled without.
set_source_files_properties(physics/test_kernels.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
sand_add_stage_tests(aggregate sand::aggregate)
sand_add_stage_tests(render sand::render)
sand_add_stage_tests(collision sand::collision)
sand_add_stage_tests(study sand::study)
sand_add_stage_tests(recipe sand::recipe)
sand_add_stage_tests(cli sand::core)

# Tests that are not GoogleTest programs (pytest, mpirun, shell scripts) live in
# tests/<stage>/extra.cmake, owned by that stage.
foreach(stage core physics aggregate render collision study recipe cli python)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/extra.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${stage}/extra.cmake)
  endif()
endforeach()
