# trainer/nn: layers with forward + backward, losses, Adam, the network.
file(GLOB _hndp_nn_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp)
target_sources(hndp_trainer PRIVATE ${_hndp_nn_sources})
# The float GEMM is built per instruction set and chosen at run time
# (gemm.cpp), so the trainer binary still runs on any x86-64.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/sgemm_avx2.cpp PROPERTIES
                              COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/sgemm_avx512.cpp PROPERTIES
                              COMPILE_OPTIONS "-mavx512f;-mfma")
  target_compile_definitions(hndp_trainer PRIVATE HNDP_TRAINER_SGEMM_X86=1)
endif()
