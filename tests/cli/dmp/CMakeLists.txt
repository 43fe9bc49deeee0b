# Runs the built `hndp` binary: exit codes, one-line errors, files written or not.
hndp_add_gtest(NAME dmp_cli_test SOURCES dmp_cli_test.cpp LIBS hndp::trainer hndp_test_scratch_dir LABELS cli)
target_compile_definitions(dmp_cli_test PRIVATE HNDP_EXE="$<TARGET_FILE:hndp>")
add_dependencies(dmp_cli_test hndp)
