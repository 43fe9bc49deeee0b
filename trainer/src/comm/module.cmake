# trainer/comm: the communicator training distributes over (comm.h). One
# process always; MPI ranks when built with MPI and launched by mpirun/srun.
target_sources(hndp_trainer PRIVATE ${CMAKE_CURRENT_LIST_DIR}/comm.cpp)
if(HNDP_WITH_MPI)
  target_sources(hndp_trainer PRIVATE ${CMAKE_CURRENT_LIST_DIR}/comm_mpi.cpp)
  set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/comm.cpp PROPERTIES
                              COMPILE_DEFINITIONS HNDP_WITH_MPI=1)
  target_link_libraries(hndp_trainer PRIVATE MPI::MPI_C)
endif()
