hndp_add_gtest(NAME bridge_sim_drive_test SOURCES sim_drive_test.cpp
  LIBS hndp::firmware_bridge hndp_test_alloc_counter LABELS bridge)
target_include_directories(bridge_sim_drive_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
# The drive's object file, to prove it references no OS or heap functions.
target_compile_definitions(bridge_sim_drive_test PRIVATE
  HNDP_SIM_DRIVE_OBJECT="${PROJECT_BINARY_DIR}/firmware_bridge/CMakeFiles/hndp_bridge.dir/sim_drive/sim_drive.cpp.o")
