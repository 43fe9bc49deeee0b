# Hostile input across the CLI (issue 33): every bad input is one line naming
# the file, field or flag, exit 2, before any work; nothing leaves its folder.
if(TARGET hndp-run AND TARGET hndp)
  hndp_add_gtest(NAME hostile_input_test SOURCES hostile_input_test.cpp
    LIBS hndp::runtime ${OpenCV_LIBS} nlohmann_json::nlohmann_json hndp_test_command
         hndp_test_scratch_dir LABELS cli)
  target_include_directories(hostile_input_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(hostile_input_test PRIVATE
    HNDP_EXE="$<TARGET_FILE:hndp>" HNDP_RUN_EXE="$<TARGET_FILE:hndp-run>"
    HNDP_BRIDGE_CONFIG="${PROJECT_SOURCE_DIR}/firmware_bridge/config/panda_bus.json")
  add_dependencies(hostile_input_test hndp hndp-run)
endif()
