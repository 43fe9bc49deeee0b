# `hndp eval --model`: a model run through the runtime on held-out scenes.
if(TARGET hndp)
  hndp_add_gtest(NAME eval_cli_test SOURCES eval_cli_test.cpp LIBS hndp_test_command LABELS cli)
  target_compile_definitions(eval_cli_test PRIVATE HNDP_EXE="$<TARGET_FILE:hndp>")
  add_dependencies(eval_cli_test hndp)
endif()
