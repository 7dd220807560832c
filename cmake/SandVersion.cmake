# Run at every build (target sand_version): writes generated/sand/core/version.hpp with the
# current git revision, plus "-dirty" when tracked files differ from it, so that the revision a
# record names is the one the binary was built from (a configure-time revision goes stale with
# each commit). configure_file leaves the header untouched when nothing changed, so nothing is
# rebuilt. Inputs: SOURCE_DIR, BINARY_DIR, PROJECT_VERSION.
execute_process(COMMAND git rev-parse --short=7 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE SAND_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                RESULT_VARIABLE git_rc)
if(NOT git_rc EQUAL 0 OR NOT SAND_GIT_REVISION)
  set(SAND_GIT_REVISION "unknown")  # not a git checkout (e.g. an unpacked tarball)
else()
  execute_process(COMMAND git diff --quiet HEAD -- WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE dirty_rc)
  if(NOT dirty_rc EQUAL 0)
    string(APPEND SAND_GIT_REVISION "-dirty")
  endif()
endif()
configure_file(${SOURCE_DIR}/src/sand/core/version.hpp.in ${BINARY_DIR}/generated/sand/core/version.hpp @ONLY)
