# `hndp stream` end to end on simulated drives; the candump log it writes is parsed back.
if(TARGET hndp)
  hndp_add_gtest(NAME stream_cli_test SOURCES stream_cli_test.cpp
    LIBS hndp::firmware_bridge ${OpenCV_LIBS} hndp_test_command LABELS cli)
  target_compile_definitions(stream_cli_test PRIVATE HNDP_EXE="$<TARGET_FILE:hndp>"
    HNDP_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}")
  add_dependencies(stream_cli_test hndp)
endif()
