# Analysis writes and reads recipe tables in the recipe library's format.
sand_add_stage(study sand::collision sand::recipe)
if(SAND_ENABLE_HDF5)
  # hdf5_out.cpp: HDF5 output of analyses and trajectories (a stub that says so without it)
  target_link_libraries(sand_study PRIVATE HDF5::HDF5)
  target_compile_definitions(sand_study PRIVATE SAND_HAVE_HDF5=1)
endif()
