# The analysis reads a sweep's records (JSON) and writes tables in the recipe library's format;
# it needs neither the engine nor the sweep: the record's reader is the record stage, core only.
sand_add_stage(analysis sand::recipe sand::record)
if(SAND_ENABLE_HDF5)
  # hdf5_out.cpp: HDF5 output of analyses and trajectories (a stub that says so without it)
  target_link_libraries(sand_analysis PRIVATE HDF5::HDF5)
  target_compile_definitions(sand_analysis PRIVATE SAND_HAVE_HDF5=1)
endif()
