# `hndp model init | inspect | infer` end to end, bad model files, unsafe model.
if(TARGET hndp)
  hndp_add_gtest(NAME model_cli_test SOURCES model_cli_test.cpp
    LIBS hndp::runtime ${OpenCV_LIBS} hndp_test_command hndp_test_scratch_dir LABELS cli)
  target_compile_definitions(model_cli_test PRIVATE HNDP_EXE="$<TARGET_FILE:hndp>")
  add_dependencies(model_cli_test hndp)
endif()
