# The option checks of the sand program (src/sand/cli/checks.cpp) are unit-tested in test_cli.
target_sources(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/src/sand/cli/checks.cpp)
target_link_libraries(test_cli PRIVATE CLI11::CLI11 fmt::fmt)
