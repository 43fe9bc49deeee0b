# `mpirun -np N hndp train`: the model bytes of one process for 2 and 3 ranks,
# a killed rank ends the job naming it, --resume finishes with the same bytes.
# Skipped (with the reason) when the build has no MPI or mpirun is missing.
if(TARGET hndp)
  hndp_add_gtest(NAME mpi_train_test SOURCES mpi_train_test.cpp
    LIBS nlohmann_json::nlohmann_json hndp_test_command hndp_test_scratch_dir LABELS mpi)
  target_compile_definitions(mpi_train_test PRIVATE HNDP_EXE="$<TARGET_FILE:hndp>"
                             HNDP_TEST_WITH_MPI=$<BOOL:${HNDP_WITH_MPI}>)
  add_dependencies(mpi_train_test hndp)
endif()
