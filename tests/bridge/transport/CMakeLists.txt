hndp_add_gtest(NAME bridge_transport_test
  SOURCES inproc_bus_test.cpp can_error_test.cpp candump_log_test.cpp socketcan_test.cpp
  LIBS hndp::firmware_bridge LABELS bridge)
target_include_directories(bridge_transport_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(bridge_transport_test PRIVATE HNDP_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
