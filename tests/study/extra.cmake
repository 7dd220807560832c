# Studies: tests that drive the `sand` program (shell scripts, mpirun).
set(_study_dir ${CMAKE_CURRENT_SOURCE_DIR}/study)
add_test(NAME study.resume_after_kill
         COMMAND bash ${_study_dir}/resume_kill.sh $<TARGET_FILE:sand> ${PROJECT_SOURCE_DIR})
set_tests_properties(study.resume_after_kill PROPERTIES LABELS "study" TIMEOUT 60)

add_test(NAME study.tiny_real_sweep
         COMMAND bash ${_study_dir}/tiny_sweep.sh $<TARGET_FILE:sand> ${PROJECT_SOURCE_DIR})
set_tests_properties(study.tiny_real_sweep PROPERTIES LABELS "study" TIMEOUT 120)

if(SAND_ENABLE_MPI AND MPIEXEC_EXECUTABLE)
  add_test(NAME study.mpi_sweep
           COMMAND bash ${_study_dir}/mpi_sweep.sh $<TARGET_FILE:sand> ${PROJECT_SOURCE_DIR} ${MPIEXEC_EXECUTABLE})
  set_tests_properties(study.mpi_sweep PROPERTIES LABELS "study;mpi" TIMEOUT 120)
else()
  sand_skipped_test(study.mpi_sweep "study;mpi" "${SAND_MPI_SKIP_REASON}")
endif()
