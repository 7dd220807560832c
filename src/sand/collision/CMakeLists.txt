sand_add_stage(collision sand::physics sand::aggregate sand::render sand::record Eigen3::Eigen)
# The settling test's body-frame phi runs its directions over OpenMP threads (the engine's thread
# count; summed in a fixed order, so the outcome does not depend on it).
if(SAND_ENABLE_OPENMP)
  target_link_libraries(sand_collision PRIVATE OpenMP::OpenMP_CXX)
endif()
