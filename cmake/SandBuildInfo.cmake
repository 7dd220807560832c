# Configure time: generated/sand/core/build_info.hpp names how this binary was compiled, for
# sand --version and every record's "program" block. The build changes the round-off: a
# -march=native binary and a portable one of the same revision give different (equally valid)
# chaotic collisions, so reproducing a record bit for bit needs its build as well as its
# revision (docs/collision.md, "Reproducibility").
set(SAND_BUILD_COMPILER "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
set(SAND_BUILD_TYPE "${CMAKE_BUILD_TYPE}")
if(NOT SAND_BUILD_TYPE)
  set(SAND_BUILD_TYPE "none")
endif()
set(SAND_BUILD_CXX_FLAGS "${CMAKE_CXX_FLAGS}")
string(STRIP "${SAND_BUILD_CXX_FLAGS}" SAND_BUILD_CXX_FLAGS)
string(REPLACE "\"" "'" SAND_BUILD_CXX_FLAGS "${SAND_BUILD_CXX_FLAGS}")
if(SAND_NATIVE)
  set(SAND_BUILD_NATIVE "true")
  # What -march=native resolves to here (gcc and clang print it), so a record names the CPU
  # family its binary was tuned for, not just "native".
  set(SAND_BUILD_MARCH "native")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -march=native -Q --help=target
                  OUTPUT_VARIABLE march_help ERROR_QUIET RESULT_VARIABLE march_rc)
  if(march_rc EQUAL 0 AND march_help MATCHES "-march=[ \t]+([A-Za-z0-9_.-]+)")
    set(SAND_BUILD_MARCH "native (${CMAKE_MATCH_1})")
  endif()
else()
  set(SAND_BUILD_NATIVE "false")
  set(SAND_BUILD_MARCH "compiler default")
  if(SAND_BUILD_CXX_FLAGS MATCHES "-march=([A-Za-z0-9_.-]+)")
    set(SAND_BUILD_MARCH "${CMAKE_MATCH_1}")
  endif()
endif()
configure_file(${CMAKE_SOURCE_DIR}/src/sand/core/build_info.hpp.in
               ${CMAKE_BINARY_DIR}/generated/sand/core/build_info.hpp @ONLY)
