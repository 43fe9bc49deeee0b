# `hndp train --data`: a dataset folder in, a model of the dataset's robot out.
if(TARGET hndp)
  hndp_add_gtest(NAME train_cli_test SOURCES train_cli_test.cpp
    LIBS hndp::runtime nlohmann_json::nlohmann_json hndp_test_command LABELS cli)
  target_compile_definitions(train_cli_test PRIVATE HNDP_EXE="$<TARGET_FILE:hndp>")
  add_dependencies(train_cli_test hndp)
endif()
