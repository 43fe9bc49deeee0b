hndp_add_gtest(NAME bridge_stream_test
  SOURCES streamer_test.cpp hermite_test.cpp
  LIBS hndp::firmware_bridge hndp_test_alloc_counter LABELS bridge)
target_include_directories(bridge_stream_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
