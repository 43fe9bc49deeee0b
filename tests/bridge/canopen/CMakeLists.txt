hndp_add_gtest(NAME bridge_canopen_test
  SOURCES master_test.cpp canopen_frames_test.cpp bus_config_test.cpp target_limits_property_test.cpp
  LIBS hndp::firmware_bridge LABELS bridge)
target_include_directories(bridge_canopen_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
