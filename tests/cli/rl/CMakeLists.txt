# `hndp rl train|eval` and `hndp bench rl` end to end at tiny budgets: files,
# progress, resume, the evaluation's interval, frames, and the one-line
# errors (exit 2) for sizes past their ceilings and bad names.
if(TARGET hndp)
  hndp_add_gtest(NAME rl_cli_test SOURCES rl_cli_test.cpp
    LIBS hndp::runtime hndp_test_command hndp_test_scratch_dir LABELS cli rl)
  target_compile_definitions(rl_cli_test PRIVATE HNDP_EXE="$<TARGET_FILE:hndp>")
  add_dependencies(rl_cli_test hndp)
endif()
